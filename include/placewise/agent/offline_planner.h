// The offline planner: a deterministic ReAct policy that writes the same Thought / Action /
// Action Input text a model would, so placewise plans with no model server. It reads the command
// with the language module (language/command.h) into frames, and acts as a small state machine
// over their goals, knowing the table only from its tools' results, as a model does:
//
//   get_object_list → the table; the command → frames (or a question, or a refusal)
//   for each goal (an object and where it should be; a task's goals asked for again each step):
//     satisfied already → next;  the hand holds another object → release_object
//     check_placement → never: refuse with the reason;  no room, one object in the way → move it
//                       away first (not when the user said "don't touch anything else")
//     pick_object → place_object (the goal's constraints as JSON) → next
//   a failure with an object in the hand → release_object, then the refusal
//
//   OfflinePolicy policy;
//   PlanOutcome outcome = RunAgent("first put the banana on the plate, then give me the apple",
//                                  world, policy);
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include <placewise/agent/agent.h>
#include <placewise/language/command.h>
#include <placewise/language/tasks.h>
#include <placewise/scene/scene.h>

namespace placewise::agent {

class OfflinePolicy : public ReActPolicy {
 public:
  PolicyReply Next(const Episode& episode) override;
  std::string name() const override { return "offline"; }
  // "put it back" places at the point the object was taken from.
  bool gives_points() const override { return true; }

 private:
  // What the last reply asked the tools for.
  struct Asked {
    enum class What { kNone, kList, kCheck, kPick, kPlace, kRelease, kAsk } what = What::kNone;
    std::string object;
    language::GoalItem goal;
    bool detour = false;  // a move that makes room, not one of the command's goals
  };

  PolicyReply Act(const Episode& episode);
  PolicyReply Reply(const std::string& thought, const std::string& action,
                    const std::string& input, Asked asked);
  PolicyReply Finish(const std::string& thought, const std::string& answer);
  PolicyReply Refuse(const std::string& thought, const std::string& reason,
                     const std::string& code);
  // The refusal once the hand is empty: put down what it holds first.
  PolicyReply RefuseEmptyHanded(const std::string& reason, const std::string& code);
  // Learns from the last tool result: the table, a check, what moved.
  void Observe(const Step& step);
  // The goals of frame `index` on the table as believed now.
  std::vector<language::GoalItem> GoalsOf(std::size_t index) const;
  bool Satisfied(const language::GoalItem& goal) const;
  // Whether a goal needs no action: it holds, and either this command put its object there or,
  // for a direction or a distance, it holds with room to spare (kConfidentMargin).
  bool Done(const language::GoalItem& goal) const;
  // Replaces `goal` among the current frame's goals by its looser place (GoalItem::otherwise);
  // false when it is not one of them.
  bool Loosen(const language::GoalItem& goal);
  // A fill whose container has no room for `goal` after some went in: drops it, with a note.
  bool Full(const language::GoalItem& goal);
  std::string Summary() const;
  std::string NotesText() const;

  scene::Scene belief_;
  language::CommandParse parse_;
  std::size_t frame_ = 0;
  std::size_t goal_ = 0;              // the next goal of a frame computed at parse time
  std::set<std::string> checked_;     // goals check_placement found to fit ("id|constraints")
  std::vector<std::string> done_;     // what succeeded, for the final answer
  std::vector<std::string> settled_;  // objects put where a goal wants them: never moved away
  std::vector<language::GoalItem> detour_;  // moves that make room, done first
  int room_tries_ = 0;
  std::string failure_;       // the refusal to give once the hand is empty
  std::string failure_code_;
  Asked asked_;
  std::map<std::string, int> attempts_;  // actions started per goal
};

}  // namespace placewise::agent
