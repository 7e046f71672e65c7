#include <placewise/agent/transcript.h>

#include <nlohmann/json.hpp>

#include <placewise/scene/error.h>

namespace placewise::agent {
namespace {

using nlohmann::ordered_json;

ordered_json StepObject(const Step& step, bool full) {
  ordered_json out;
  out["thought"] = step.thought;
  out["action"] = step.action.empty() ? ordered_json(nullptr) : ordered_json(step.action);
  out["action_input"] =
      step.action.empty() ? ordered_json(nullptr) : ordered_json(step.action_input);
  out["observation"] = step.action.empty() && step.observation.empty()
                           ? ordered_json(nullptr)
                           : ordered_json(step.observation);
  out["ok"] = step.ok;
  out["model_ms"] = step.model_ms;
  out["prompt_tokens"] = step.prompt_tokens;
  out["completion_tokens"] = step.completion_tokens;
  out["tool_ms"] = step.tool_ms;
  if (full) {
    out["reply"] = step.reply;
    ordered_json calls = ordered_json::array();
    for (const ModelCall& call : step.tool_calls) {
      calls.push_back({{"purpose", call.purpose},
                       {"reply", call.reply},
                       {"latency_ms", call.latency_ms},
                       {"prompt_tokens", call.prompt_tokens},
                       {"completion_tokens", call.completion_tokens}});
    }
    out["tool_calls"] = std::move(calls);
  }
  return out;
}

// One line of JSON; bytes that are not UTF-8 (none should come: inputs are checked) as U+FFFD.
std::string Compact(const ordered_json& value) {
  return value.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

}  // namespace

std::string StepJson(const Step& step, bool full) { return Compact(StepObject(step, full)); }

TranscriptWriter::TranscriptWriter(const std::string& path) {
  if (path.empty()) return;
  out_.open(path, std::ios::app);
  if (!out_) throw scene::InputError("transcript", "cannot write '" + path + "'");
}

void TranscriptWriter::Start(const std::string& command, const std::string& planner,
                             const std::string& placer) {
  Write(Compact(ordered_json{
      {"type", "start"}, {"command", command}, {"planner", planner}, {"placer", placer}}));
  step_ = 0;
}

void TranscriptWriter::Step(const agent::Step& step) {
  ordered_json line{{"type", "step"}, {"step", ++step_}};
  line.update(StepObject(step, true));
  Write(Compact(line));
}

void TranscriptWriter::End(const PlanOutcome& outcome) {
  Write(Compact(ordered_json{
      {"type", "end"},
      {"status", PlanStatusName(outcome.status)},
      {"refused", outcome.refused()},
      {"final_answer", outcome.final_answer},
      {"claimed", outcome.claimed.empty() ? ordered_json(nullptr) : ordered_json(outcome.claimed)},
      {"error", outcome.error.empty() ? ordered_json(nullptr) : ordered_json(outcome.error)}}));
}

void TranscriptWriter::Write(const std::string& line) {
  if (!out_.is_open()) return;
  out_ << line << "\n";
  out_.flush();
}

}  // namespace placewise::agent
