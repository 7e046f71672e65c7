#include <placewise/agent/agent.h>

#include <chrono>

#include <placewise/agent/react_parser.h>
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
  const ToolBox tools;
  PlanOutcome outcome;
  outcome.command = command;
  const int budget = options.max_steps > 0 ? options.max_steps : DefaultStepBudget(world.scene());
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
      outcome.status = PlanOutcome::Status::kModelFailed;
      outcome.error = e.what();
      outcome.final_answer = std::string(kRefusal) + " The model server failed: " + e.what();
      finished = true;
    }
    step.tool_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  };
  for (int i = 0; i < budget && !finished; ++i) {
    const Episode episode{command, outcome.steps, tools, options.discourse};
    Step step;
    PolicyReply reply;
    try {
      reply = policy.Next(episode);
    } catch (const ModelError& e) {
      outcome.status = PlanOutcome::Status::kModelFailed;
      outcome.error = e.what();
      outcome.final_answer = std::string(kRefusal) + " The model server failed: " + e.what();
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
    } else if (parsed.is_final()) {
      outcome.final_answer = *parsed.final_answer;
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
    // The hand is never left holding something.
    if (world.scene().held) {
      Step step;
      step.thought = "The step budget ran out; I put down what I hold.";
      step.action = "release_object";
      run_tool(step);
      outcome.steps.push_back(step);
      if (options.on_step) options.on_step(outcome.steps.back());
    }
  }
  outcome.scene = world.scene();
  return outcome;
}

}  // namespace placewise::agent
