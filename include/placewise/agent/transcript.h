// The JSON of a planning run's steps, as `plan --json` prints them and transcripts store them
// (one JSON object per line: a "start" line, a "step" line per step, an "end" line).
//
//   TranscriptWriter transcript("run.jsonl");   // appends; "" writes nothing
//   transcript.Start(command, "offline", "phrase grammar");
//   options.on_step = [&](const Step& s) { transcript.Step(s); };   // flushed at once
//   transcript.End(outcome);
#pragma once

#include <fstream>
#include <string>

#include <placewise/agent/agent.h>

namespace placewise::agent {

// One step as a JSON object: thought, action, action_input, observation, ok, model_ms, tokens,
// tool_ms; `full` adds the policy's reply as written and the tool's model calls.
std::string StepJson(const Step& step, bool full);

class TranscriptWriter {
 public:
  // Throws scene::InputError ("transcript") when `path` cannot be written.
  explicit TranscriptWriter(const std::string& path);

  void Start(const std::string& command, const std::string& planner, const std::string& placer);
  void Step(const agent::Step& step);
  void End(const PlanOutcome& outcome);

 private:
  void Write(const std::string& line);

  std::ofstream out_;
  int step_ = 0;
};

}  // namespace placewise::agent
