// Parses one reply of a ReAct agent, in the single-input format LangChain's ReAct agent writes:
//
//   Thought: I need the banana first.
//   Action: pick_object
//   Action Input: 011_banana
//
// or
//
//   Thought: The banana is on the plate.
//   Final Answer: I placed the banana on the plate.
//
// Hardened for what real models write: markdown (`**Action:**`, `### Thought`), quoted or
// back-ticked inputs, `Action Input:` on the next line, `tool(input)` in the Action line, a
// hallucinated `Observation:` (everything from it on is dropped), an action and a final answer
// in one reply (the action wins). A reply with neither is a format error whose text is the
// corrective Observation to feed back. Never throws on model text.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace placewise::agent {

struct ReActReply {
  std::string thought;
  std::optional<std::string> action;        // tool name, trimmed
  std::string action_input;                 // trimmed, quotes removed
  std::optional<std::string> final_answer;  // set only when there is no action
  // Non-empty when the reply has neither an action nor a final answer: the corrective
  // Observation, "Invalid Format: Missing 'Action:' after 'Thought:'" and the like.
  std::string format_error;
  bool truncated_observation = false;  // a hallucinated Observation was cut off

  bool is_action() const { return action.has_value(); }
  bool is_final() const { return final_answer.has_value(); }
};

// The corrective Observations of ReActReply::format_error, as LangChain words them: the first
// for a reply with no action (or only text), the second for an "Action:" line naming nothing.
inline constexpr std::string_view kMissingActionObservation =
    "Invalid Format: Missing 'Action:' after 'Thought:'";
inline constexpr std::string_view kMissingActionInputObservation =
    "Invalid Format: Missing 'Action Input:' after 'Action:'";

// The exact rules are listed at the top of react_parser.cc.
ReActReply ParseReActReply(std::string_view text);

// The Observation for an action naming no tool of `tools`:
// "`pick` is not a valid tool, try one of [get_object_list, pick_object, ...]."
std::string UnknownToolObservation(std::string_view action, const std::vector<std::string>& tools);

}  // namespace placewise::agent
