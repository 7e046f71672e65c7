// The ReAct loop: a policy writes Thought / Action / Action Input (or a Final Answer), the
// loop parses it, runs the tool, feeds the Observation back, until a final answer or the step
// budget. Policies: a model behind the planner prompt, or the offline rule-based planner.
//
//   World world(scene, executor, reasoner);
//   OfflinePolicy policy;                                 // offline_planner.h
//   PlanOutcome outcome = RunAgent("make a bowl of fruits", world, policy, {});
//   outcome.final_answer, outcome.refused, outcome.steps, outcome.scene
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "agent/language_model.h"
#include "agent/placing_reasoner.h"
#include "agent/tools.h"
#include "scene/scene.h"

namespace placewise::agent {

// The sentence that starts every refusal (the paper's).
inline constexpr const char* kRefusal = "I am not able to perform this action.";

struct Step {
  std::string thought;
  std::string action;  // empty for the final step
  std::string action_input;
  std::string observation;
  bool ok = true;         // the tool did what was asked
  std::string reply;      // the policy's text, as written
  double model_ms = 0.0;  // the policy's model time (0 offline)
  int prompt_tokens = 0;
  int completion_tokens = 0;
  std::vector<ModelCall> tool_calls;  // model calls inside the tool (the placing reasoner)
  double tool_ms = 0.0;
};

struct [[nodiscard]] PlanOutcome {
  enum class Status {
    kDone,         // a final answer that is not a refusal
    kRefused,      // a final answer that starts with kRefusal
    kStepLimit,    // the step budget ran out
    kModelFailed,  // a model server failed; the steps so far are kept
    kNeedsClarification,  // the planner asked a question (`question`, `candidates`)
  };
  Status status = Status::kDone;
  std::string command;
  std::string final_answer;
  std::vector<Step> steps;
  scene::Scene scene;  // the final scene
  std::string error;   // kModelFailed: the server's message
  // kRefused: why, as a code (missing_object, off_table, not_movable, unsupported_action,
  // unsafe, infeasible, not_understood), "" when the planner gave none.
  std::string reason;
  // kNeedsClarification: the question asked and the objects it offers (ids).
  std::string question;
  std::vector<std::string> candidates;

  bool refused() const { return status != Status::kDone && status != Status::kNeedsClarification; }
};

const char* PlanStatusName(PlanOutcome::Status status);

// What a policy sees before writing its next reply.
struct Episode {
  const std::string& command;
  const std::vector<Step>& steps;
  const World& world;
  const ToolBox& tools;
};

struct PolicyReply {
  std::string text;
  double latency_ms = 0.0;
  int prompt_tokens = 0;
  int completion_tokens = 0;
};

class ReActPolicy {
 public:
  virtual ~ReActPolicy() = default;
  // The next reply, in the ReAct text format. Throws ModelError when a model server fails.
  virtual PolicyReply Next(const Episode& episode) = 0;
  virtual std::string name() const = 0;
};

// A model behind prompts/planner.txt ({tools}, {tool_names}, {input}, {agent_scratchpad}),
// stopping at "\nObservation".
class ModelPolicy : public ReActPolicy {
 public:
  ModelPolicy(LanguageModel& model, std::string prompt);
  PolicyReply Next(const Episode& episode) override;
  std::string name() const override { return model_.name(); }
  // The prompt for the next reply (for tests and the transcript).
  std::string Render(const Episode& episode) const;

 private:
  LanguageModel& model_;
  std::string prompt_;
};

struct AgentOptions {
  int max_steps = 15;
  // Called after every step, for live output.
  std::function<void(const Step&)> on_step;
};

PlanOutcome RunAgent(const std::string& command, World& world, ReActPolicy& policy,
                     const AgentOptions& options = {});

}  // namespace placewise::agent
