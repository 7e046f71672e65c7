#include <placewise/agent/agent.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>

#include <placewise/agent/deadline.h>
#include <placewise/agent/react_parser.h>
#include <placewise/constraints/placement_problem.h>
#include <placewise/language/command.h>
#include <placewise/language/tasks.h>
#include <placewise/scene/error.h>
#include <placewise/scene/limits.h>
#include <placewise/scene/names.h>

namespace placewise::agent {
namespace {

std::string Replace(std::string text, const std::string& key, const std::string& value) {
  for (std::size_t at = text.find(key); at != std::string::npos;
       at = text.find(key, at + value.size())) {
    text.replace(at, key.size(), value);
  }
  return text;
}

bool IsRefusal(const std::string& answer) {
  return scene::Lowercase(answer).find("not able to perform this action") != std::string::npos;
}

// The reason code a model wrote after its refusal: "... this action. [missing_object] There is
// no knife on the table." ("" when it wrote none, or none of the codes).
std::string ReasonIn(const std::string& answer) {
  static const char* const kCodes[] = {"missing_object", "off_table", "not_movable",
                                       "unsupported_action", "unsafe", "infeasible",
                                       "not_understood"};
  const std::string lower = scene::Lowercase(answer);
  for (const char* code : kCodes) {
    if (lower.find(std::string("[") + code + "]") != std::string::npos) return code;
  }
  return "";
}

std::string Seconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", s);
  return buffer;
}

// Whether the goals of `goal` hold for its object where it stands now (a looser place counts).
bool GoalHolds(const scene::Scene& now, const language::GoalItem& goal) {
  try {
    if (constraints::HoldsInScene(now,
                                  constraints::ConstraintSet::For(goal.object, goal.constraints)))
      return true;
    return !goal.otherwise.empty() &&
           constraints::HoldsInScene(now,
                                     constraints::ConstraintSet::For(goal.object, goal.otherwise));
  } catch (const scene::InputError&) {
    return false;  // the object (or a reference) is not on the table
  }
}

// Why a final answer that claims success is not what the world shows ("" when it is):
//  - an object left in the hand, unless the command's last frame picks it up; or the object a
//    last "pick up" frame names not in the hand;
//  - a place_object that failed while something was held, with no successful one after it;
//  - a goal the command grammar reads in the command (on the scene before) that does not hold
//    in the scene after (a looser place the words also mean counts).
// An answer to an earlier question (`answered`: the command that asked it) is not read on its
// own: only the hand and the tools' record judge it.
std::string UnfinishedReason(const std::string& command, const std::string& answered,
                             const scene::Scene& before, const language::Discourse& said,
                             const scene::Scene& after, const std::vector<Step>& steps) {
  // (an answer is not parsed at all: its reading would not be used)
  const language::CommandParse parse =
      answered.empty() ? language::ParseCommand(command, before, said) : language::CommandParse{};
  const bool read = answered.empty() && parse.ok() && !parse.frames.empty();
  const language::Frame* last = read ? &parse.frames.back() : nullptr;
  const bool picks = last && last->action == language::Action::kPick;
  if (after.held && answered.empty()) {
    const bool asked =
        picks && std::count(last->objects.begin(), last->objects.end(), after.held->id) > 0;
    if (!asked) return after.held->id + " is still in the hand";
  }
  if (picks && !last->objects.empty() && (!after.held || after.held->id != last->objects.back()))
    return last->objects.back() + " is not in the hand";
  bool holding = before.held.has_value();
  std::optional<std::size_t> failed_place;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& step = steps[i];
    if (step.action == "pick_object" && step.ok) holding = true;
    if (step.action == "release_object" && step.ok) holding = false;
    if (step.action != "place_object") continue;
    if (step.ok) {
      holding = false;
      failed_place.reset();
    } else if (holding) {
      failed_place = i;
    }
  }
  if (failed_place) {
    return "its place_object at step " + std::to_string(*failed_place + 1) +
           " failed and nothing was placed after it";
  }
  if (!read) return "";
  for (const language::Frame& frame : parse.frames) {
    // A fill is done when the container holds no more, which only a placement check can tell.
    if (frame.action == language::Action::kFill) continue;
    std::vector<language::GoalItem> goals = frame.goals;
    if (!frame.task.empty()) {
      const language::TaskGoals task =
          language::TaskLibrary::Builtin().Goals(frame.task, frame.objects, frame.side, after);
      if (!task.refusal.empty()) continue;
      goals = task.items;
    }
    for (const language::GoalItem& goal : goals) {
      if (!goal.transient && !GoalHolds(after, goal))
        return goal.object + " is not where the command asks";
    }
  }
  return "";
}

}  // namespace

const char* PlanStatusName(PlanOutcome::Status status) {
  switch (status) {
    case PlanOutcome::Status::kDone:
      return "done";
    case PlanOutcome::Status::kRefused:
      return "refused";
    case PlanOutcome::Status::kStepLimit:
      return "step_limit";
    case PlanOutcome::Status::kModelFailed:
      return "model_failed";
    case PlanOutcome::Status::kNeedsClarification:
      return "needs_clarification";
    case PlanOutcome::Status::kNotDone:
      return "not_done";
    case PlanOutcome::Status::kDeadline:
      return "deadline";
    case PlanOutcome::Status::kInterrupted:
      return "interrupted";
  }
  return "?";
}

ModelPolicy::ModelPolicy(LanguageModel& model, std::string prompt)
    : model_(model), prompt_(std::move(prompt)) {}

std::string ModelPolicy::Render(const Episode& episode) const {
  std::string scratchpad;
  for (const Step& step : episode.steps) {
    // What the model wrote (up to its own Observation), then what the tool said.
    const ReActReply parsed = ParseReActReply(step.reply);
    std::string written = " " + parsed.thought;
    if (parsed.action)
      written += "\nAction: " + *parsed.action + "\nAction Input: " + parsed.action_input;
    scratchpad += written + "\nObservation: " + step.observation + "\nThought:";
  }
  std::string prompt = Replace(prompt_, "{tools}", episode.tools.Describe());
  prompt = Replace(prompt, "{tool_names}", scene::JoinList(episode.tools.names()));
  // An answer to the question asked before: the model sees the exchange.
  std::string input = episode.command;
  if (episode.discourse && episode.discourse->pending) {
    const language::Discourse::Pending& pending = *episode.discourse->pending;
    input = pending.command + "\n(You asked the user: " + pending.question.text +
            " They answered: " + episode.command + ")";
  }
  prompt = Replace(prompt, "{input}", input);
  return Replace(prompt, "{agent_scratchpad}", scratchpad);
}

PolicyReply ModelPolicy::Next(const Episode& episode) {
  ChatRequest request;
  request.messages = {{"user", Render(episode)}};
  request.stop = {"\nObservation"};
  request.max_tokens = 400;
  const ChatResult result = model_.Complete(request);
  return {result.text, result.latency_ms, result.prompt_tokens, result.completion_tokens, ""};
}

PlanOutcome RunAgent(const std::string& command, World& world, ReActPolicy& policy,
                     const AgentOptions& options) {
  const ToolBox tools(policy.gives_points());
  PlanOutcome outcome;
  outcome.command = command;
  const scene::Scene before = world.scene();
  // An answer to a question asked before: the command that asked it.
  const std::string answered = options.discourse && options.discourse->pending
                                   ? options.discourse->pending->command
                                   : std::string();
  // What was said before this command ("the rest", "it"), as the policy found it.
  const language::Discourse said = options.discourse ? *options.discourse : language::Discourse{};
  const int budget = options.max_steps > 0 ? options.max_steps : DefaultStepBudget(world.scene());
  std::optional<Clock::time_point> deadline;
  std::optional<DeadlineScope> scope;
  if (options.deadline_s > 0.0) {
    deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(options.deadline_s));
    scope.emplace(*deadline);
  }
  auto past_deadline = [&] { return deadline && Clock::now() >= *deadline; };
  // The episode ends early: a stop request, the deadline, or the model server.
  auto end_early = [&](const std::string& why) {
    if (StopRequested()) {
      outcome.status = PlanOutcome::Status::kInterrupted;
      outcome.final_answer =
          std::string(kRefusal) + " I was interrupted (stop requested) before finishing.";
    } else if (past_deadline()) {
      outcome.status = PlanOutcome::Status::kDeadline;
      outcome.final_answer = std::string(kRefusal) + " The deadline of " +
                             Seconds(options.deadline_s) +
                             " s ran out before I finished.";
    } else {
      outcome.status = PlanOutcome::Status::kModelFailed;
      outcome.final_answer = std::string(kRefusal) + " The model server failed: " + why;
    }
    outcome.error = why;
  };
  bool finished = false;
  auto run_tool = [&](Step& step) {
    const auto start = std::chrono::steady_clock::now();
    try {
      ToolResult result = tools.Run(world, step.action, step.action_input);
      step.observation = std::move(result.observation);
      step.ok = result.ok;
      step.tool_calls = std::move(result.calls);
      step.facts = std::move(result.facts);
    } catch (const ModelError& e) {
      step.observation = std::string("The placing model failed: ") + e.what();
      step.ok = false;
      end_early(e.what());
      finished = true;
    }
    step.tool_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  };
  for (int i = 0; i < budget && !finished; ++i) {
    if (StopRequested() || past_deadline()) {
      end_early(StopRequested() ? "stop requested" : "deadline reached");
      outcome.error.clear();
      finished = true;
      break;
    }
    const Episode episode{command, outcome.steps, tools, options.discourse};
    Step step;
    PolicyReply reply;
    try {
      reply = policy.Next(episode);
    } catch (const ModelError& e) {
      end_early(e.what());
      finished = true;
      break;
    }
    step.reply = reply.text;
    step.model_ms = reply.latency_ms;
    step.prompt_tokens = reply.prompt_tokens;
    step.completion_tokens = reply.completion_tokens;
    const ReActReply parsed = ParseReActReply(reply.text);
    step.thought = parsed.thought;
    if (parsed.is_action()) {
      step.action = *parsed.action;
      step.action_input = parsed.action_input;
      run_tool(step);
      // A question ends the episode: nothing moves until the user answers.
      if (step.action == kAskUser && step.ok && step.facts && step.facts->question) {
        outcome.status = PlanOutcome::Status::kNeedsClarification;
        outcome.question = *step.facts->question;
        outcome.candidates = step.facts->candidates;
        outcome.final_answer = outcome.question;
        finished = true;
      }
    } else if (parsed.is_final() &&
               parsed.final_answer->find_first_not_of(" \t\r\n") == std::string::npos) {
      // An empty answer says nothing was done or refused: the model is asked again.
      step.observation = "Your Final Answer is empty: say what you did, or refuse with \"" +
                         std::string(kRefusal) + "\" and the reason.";
      step.ok = false;
    } else if (parsed.is_final()) {
      // Kept short, and without the NULs a model may write (text, not bytes, goes on).
      std::string answer = *parsed.final_answer;
      std::erase(answer, '\0');
      outcome.final_answer = scene::Truncated(answer, scene::limits::kFinalAnswerBytes);
      outcome.status = IsRefusal(outcome.final_answer) ? PlanOutcome::Status::kRefused
                                                       : PlanOutcome::Status::kDone;
      if (outcome.status == PlanOutcome::Status::kRefused)
        outcome.reason = reply.reason.empty() ? ReasonIn(outcome.final_answer) : reply.reason;
      finished = true;
    } else {
      step.observation = parsed.format_error;
      step.ok = false;
    }
    outcome.steps.push_back(step);
    if (options.on_step) options.on_step(outcome.steps.back());
  }
  if (!finished) {
    outcome.status = PlanOutcome::Status::kStepLimit;
    outcome.final_answer = std::string(kRefusal) + " I reached the limit of " +
                           std::to_string(budget) + " steps before finishing.";
  }
  // The hand is never left holding something when the budget or the deadline ends the episode
  // (a stop request ends it at once).
  const bool put_down = !finished || outcome.status == PlanOutcome::Status::kDeadline;
  if (put_down && world.scene().held) {
    Step step;
    step.thought = finished ? "The deadline ran out; I put down what I hold."
                            : "The step budget ran out; I put down what I hold.";
    step.action = "release_object";
    run_tool(step);
    outcome.steps.push_back(step);
    if (options.on_step) options.on_step(outcome.steps.back());
  }
  // "Done" is what the world shows, never only what the planner says.
  if (outcome.status == PlanOutcome::Status::kDone) {
    const std::string why =
        UnfinishedReason(command, answered, before, said, world.scene(), outcome.steps);
    if (!why.empty()) {
      outcome.status = PlanOutcome::Status::kNotDone;
      outcome.claimed = outcome.final_answer;
      outcome.reason = "not_done";
      outcome.final_answer = std::string(kRefusal) + " The planner said it was done, but " + why +
                             ".";
    }
  }
  outcome.scene = world.scene();
  return outcome;
}

}  // namespace placewise::agent
