// Runs a suite: every scenario (× repeats) through a planner, each judged by its goal, one record
// per run; reports laid out like the paper's Table I; shards that merge into the same table.
//
//   RunOptions options;  options.repeat = 3;  options.jobs = 2;  options.out_dir = "out";
//   std::vector<RunRecord> records = RunSuite(suite, planner, options);
//   Summary summary = Summarize(records);
//   WriteRunReport("out", summary, records);       // summary.md / .csv / .json / .png
//
// `out_dir` holds records/<id>_r<k>.json, transcripts/<id>_r<k>.jsonl and renders/<id>_before.png
// / _after.png (first repeat). MergeRecords reads the records of several such folders.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <placewise/agent/agent.h>
#include <placewise/eval/scenario.h>

namespace placewise::eval {

// Plans one run: the scenario's commands in order, as one session, on `scene` (the scenario's
// scene, or what a simulated detector saw of it): each command acts on the scene the one before
// left, and a question is answered by the next command. Returns one outcome per command planned
// (it may stop early: a model failure); the last one's scene is the final scene. Called from
// `jobs` threads at once: each call makes its own planner. Throws only on bad input (a server
// failure is an outcome).
using Planner = std::function<std::vector<agent::PlanOutcome>(
    const Scenario& scenario, const scene::Scene& scene, const agent::AgentOptions& options)>;

// A perceived scene for a seed (a simulated detector over the truth). Unset: the truth.
using Perceive = std::function<scene::Scene(const scene::Scene& truth, std::uint64_t seed)>;

struct RunRecord {
  std::string suite;
  std::string id;
  std::string category;
  std::string term;
  std::string command;
  int repeat = 0;
  std::uint64_t seed = 0;
  std::string expect;  // success, refusal, clarification
  std::vector<std::string> tags;
  bool success = false;
  bool refused = false;
  // PlanStatusName of the last command: done, refused, step limit, model failed,
  // needs_clarification
  std::string status;
  std::string reason;                   // the refusal's reason code
  std::vector<std::string> candidates;  // the question's candidates
  int steps = 0;        // tool calls (the final answer is not counted)
  std::string failure;  // the first reason it failed; "" on success
  std::vector<std::string> goal_failures;
  std::string final_answer;
  std::string planner;
  int prompt_tokens = 0;
  int completion_tokens = 0;
  double model_ms = 0.0;  // model latency, planner and placer
  double wall_ms = 0.0;
};

struct RunOptions {
  int repeat = 1;
  int jobs = 1;
  // Shard i of n (1-based): runs the scenarios whose index % n == i - 1.
  int shard_index = 1;
  int shard_count = 1;
  std::uint64_t seed = 1;  // with the scenario id and the repeat, the seed of each run
  Perceive perceive;
  std::string planner_name;  // recorded
  std::string placer_name;   // recorded in the transcripts' start lines
  std::string out_dir;       // "" writes nothing
  bool renders = true;
  // After every run, from the thread that ran it (calls are serialised).
  std::function<void(int done, int total, const RunRecord& record)> progress;

  // Throws scene::InputError naming the field (repeat ≥ 1, jobs ≥ 1, 1 ≤ shard_index ≤ n).
  void Validate() const;
};

// The seed of one run: the same whatever the sharding or the number of jobs.
std::uint64_t RunSeed(std::uint64_t seed, const std::string& scenario_id, int repeat);

// The final scene of the real world: what the plan moved lands where it was put, everything else
// stays where it truly was (the planner saw `perceived` instead of `truth`).
scene::Scene TrueFinalScene(const scene::Scene& truth, const scene::Scene& perceived,
                            const scene::Scene& perceived_final);

std::vector<RunRecord> RunSuite(const Suite& suite, const Planner& planner,
                                const RunOptions& options);

struct CategoryRow {
  std::string category;  // simple, high_level, infeasible, or "total"
  int scenarios = 0;
  int runs = 0;
  int successes = 0;
  double success_rate = 0.0;  // successes / runs
  double mean_steps = 0.0;
};

struct TermRow {
  std::string term;
  int runs = 0;
  int successes = 0;
  double success_rate = 0.0;
};

struct Summary {
  std::string suite;
  std::vector<CategoryRow> categories;  // in the paper's order, then "total"
  std::vector<TermRow> terms;           // simple scenarios by spatial term
  std::vector<TermRow> tags;            // every scenario by tag (TermRow::term is the tag)
  std::vector<std::string> failures;    // "<id> r<k>: <reason>"
};

Summary Summarize(const std::vector<RunRecord>& records);

std::string RecordJson(const RunRecord& record);
// Throws scene::InputError naming the field.
RunRecord ParseRecord(std::string_view json_text, const std::string& what = "record");

std::string SummaryMarkdown(const Summary& summary);
std::string RecordsCsv(const std::vector<RunRecord>& records);
std::string SummaryJson(const Summary& summary, const std::vector<RunRecord>& records);
// summary.md, summary.csv, summary.json and summary.png (success by category and by term).
void WriteRunReport(const std::string& dir, const Summary& summary,
                    const std::vector<RunRecord>& records);

// The records of each folder's records/; the same run (id and repeat) twice is an InputError.
std::vector<RunRecord> MergeRecords(const std::vector<std::string>& dirs);

}  // namespace placewise::eval
