// The ReAct loop: a policy writes Thought / Action / Action Input (or a Final Answer), the
// loop parses it, runs the tool, feeds the Observation back, until a final answer or the step
// budget. Policies: a model behind the planner prompt, or the offline rule-based planner.
//
//   World world(scene, executor, reasoner);
//   OfflinePolicy policy;                                 // offline_planner.h
//   PlanOutcome outcome = RunAgent("make a bowl of fruits", world, policy, {});
//   outcome.final_answer, outcome.status, outcome.steps, outcome.scene
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <placewise/agent/language_model.h>
#include <placewise/agent/placing_reasoner.h>
#include <placewise/agent/tools.h>
#include <placewise/language/discourse.h>
#include <placewise/scene/scene.h>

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
  std::shared_ptr<const ToolFacts> facts;  // the tool's facts, typed (none for a final answer)
};

struct [[nodiscard]] PlanOutcome {
  enum class Status {
    kDone,         // a final answer that is not a refusal
    kRefused,      // a final answer that starts with kRefusal
    kStepLimit,    // the step budget ran out
    kModelFailed,  // a model server failed; the steps so far are kept
    kNeedsClarification,  // the planner asked a question (`question`, `candidates`)
    kNotDone,      // the planner said it was done, but the world does not show it (`claimed`)
    kDeadline,     // AgentOptions::deadline_s ran out; the steps so far are kept
    kInterrupted,  // a stop was requested (RequestStop, deadline.h: SIGINT, SIGTERM)
  };
  Status status = Status::kDone;
  std::string command;
  std::string final_answer;
  std::vector<Step> steps;
  scene::Scene scene;  // the final scene
  std::string error;   // kModelFailed: the server's message
  // kNotDone: the final answer the planner wrote; `final_answer` then says what the world shows.
  std::string claimed;
  // kRefused: why, as a code (missing_object, off_table, not_movable, unsupported_action,
  // unsafe, infeasible, not_understood), "" when the planner gave none.
  std::string reason;
  // kNeedsClarification: the question asked and the objects it offers (ids).
  std::string question;
  std::vector<std::string> candidates;

  bool refused() const { return status != Status::kDone && status != Status::kNeedsClarification; }
};

const char* PlanStatusName(PlanOutcome::Status status);

// What a policy sees before writing its next reply: the command, the steps so far (each with
// its Observation and the tool's facts), the tools, and what the session remembers. A policy
// acts on these only, as a model does; it does not look at the world.
struct Episode {
  const std::string& command;
  const std::vector<Step>& steps;
  const ToolBox& tools;
  // What was said and done before in a session (null outside one); a policy may add to it
  // what its command mentions.
  language::Discourse* discourse = nullptr;
};

struct PolicyReply {
  std::string text;
  double latency_ms = 0.0;
  int prompt_tokens = 0;
  int completion_tokens = 0;
  // A refusal's reason code (missing_object, off_table, ...), when the policy knows it; a model's
  // is read from "[code]" after the refusal sentence.
  std::string reason;
};

class ReActPolicy {
 public:
  virtual ~ReActPolicy() = default;
  // The next reply, in the ReAct text format. Throws ModelError when a model server fails.
  virtual PolicyReply Next(const Episode& episode) = 0;
  virtual std::string name() const = 0;
  // Whether the policy may give the tools raw points (the `at` relation): only one that computes
  // them from the world, never a language model.
  virtual bool gives_points() const { return false; }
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
  // The step budget; 0: DefaultStepBudget of the scene (15, and 3 per object beyond 3).
  int max_steps = 0;
  // Called after every step, for live output.
  std::function<void(const Step&)> on_step;
  // What the session remembers (null: nothing).
  language::Discourse* discourse = nullptr;
  // Seconds the whole episode may take (0: no limit); model calls end by it too (deadline.h).
  double deadline_s = 0.0;
};

// Runs the loop until a final answer, a question (ask_user: kNeedsClarification, with the
// question and the ids it names), a model failure, the budget, the deadline or a stop request.
// When it ends early with an object in the hand, a last step puts it down.
//
// A final answer is done only when the world shows it (kNotDone otherwise): nothing is left in
// the hand, no place that failed was left without a place after it, and, when nothing was
// placed at all, the goals the command grammar reads in the command already hold.
PlanOutcome RunAgent(const std::string& command, World& world, ReActPolicy& policy,
                     const AgentOptions& options = {});

}  // namespace placewise::agent
