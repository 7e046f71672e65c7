#include <placewise/eval/runner.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include <placewise/agent/transcript.h>
#include <placewise/eval/plots.h>
#include <placewise/render/render.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>
#include "scene/json_util.h"

namespace placewise::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;
using scene::InputError;

constexpr Category kOrder[] = {Category::kSimple, Category::kHighLevel, Category::kInfeasible,
                               Category::kClarification};

std::string RunName(const std::string& id, int repeat) {
  return id + "_r" + std::to_string(repeat);
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError("out", "cannot write '" + path.string() + "'");
  out << text;
}

std::string FirstFailure(const RunRecord& r, const agent::PlanOutcome* outcome) {
  if (r.success) return "";
  if (!outcome) return "nothing was planned";
  if (outcome->status == agent::PlanOutcome::Status::kModelFailed)
    return "model server failed: " + outcome->error;
  if (outcome->status == agent::PlanOutcome::Status::kStepLimit) return "the step budget ran out";
  if (outcome->status == agent::PlanOutcome::Status::kDeadline) return "the deadline ran out";
  if (outcome->status == agent::PlanOutcome::Status::kInterrupted) return "interrupted";
  return r.goal_failures.empty() ? "goal not met" : r.goal_failures.front();
}

// How a plan ended, for the judge. A run that stopped at the step budget counts as a refusal
// (it gave up), with no reason.
PlanEnding EndingOf(const agent::PlanOutcome* outcome) {
  PlanEnding ending;
  if (!outcome) return ending;
  ending.answer = outcome->final_answer;
  switch (outcome->status) {
    case agent::PlanOutcome::Status::kDone:
      ending.kind = Expect::kSuccess;
      break;
    case agent::PlanOutcome::Status::kNeedsClarification:
      ending.kind = Expect::kClarification;
      ending.answer = outcome->question;
      ending.candidates = outcome->candidates;
      break;
    default:
      ending.kind = Expect::kRefusal;
      ending.reason = outcome->reason;
      break;
  }
  return ending;
}

RunRecord RunOne(const Suite& suite, const Scenario& scenario, int repeat, const Planner& planner,
                 const RunOptions& options) {
  RunRecord r;
  r.suite = suite.name;
  r.id = scenario.id;
  r.category = CategoryName(scenario.category);
  r.term = scenario.term;
  r.command = scenario.CommandText();
  r.repeat = repeat;
  r.seed = RunSeed(options.seed, scenario.id, repeat);
  r.expect = ExpectName(scenario.expect);
  r.tags = scenario.tags;
  r.planner = options.planner_name;

  const std::string name = RunName(scenario.id, repeat);
  const fs::path out(options.out_dir);
  agent::TranscriptWriter transcript(
      options.out_dir.empty() ? "" : (out / "transcripts" / (name + ".jsonl")).string());
  const scene::Scene perceived =
      options.perceive ? options.perceive(scenario.scene, r.seed) : scenario.scene;

  agent::AgentOptions agent_options;
  if (scenario.max_steps > 0) agent_options.max_steps = scenario.max_steps;
  agent_options.on_step = [&](const agent::Step& step) { transcript.Step(step); };
  transcript.Start(scenario.CommandText(), options.planner_name, options.placer_name);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<agent::PlanOutcome> outcomes = planner(scenario, perceived, agent_options);
  r.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const agent::PlanOutcome* last = outcomes.empty() ? nullptr : &outcomes.back();
  if (last) transcript.End(*last);

  std::string answers;
  for (const agent::PlanOutcome& outcome : outcomes) {
    const std::string said = outcome.status == agent::PlanOutcome::Status::kNeedsClarification
                                 ? outcome.question
                                 : outcome.final_answer;
    answers += (answers.empty() ? "" : " | ") + said;
    for (const agent::Step& step : outcome.steps) {
      if (!step.action.empty()) ++r.steps;
      r.prompt_tokens += step.prompt_tokens;
      r.completion_tokens += step.completion_tokens;
      r.model_ms += step.model_ms;
      for (const agent::ModelCall& call : step.tool_calls) {
        r.prompt_tokens += call.prompt_tokens;
        r.completion_tokens += call.completion_tokens;
        r.model_ms += call.latency_ms;
      }
    }
  }
  r.final_answer = answers;
  const PlanEnding ending = EndingOf(last);
  if (last) {
    r.status = agent::PlanStatusName(last->status);
    r.refused = last->refused();
    r.reason = last->reason;
    r.candidates = last->candidates;
  }
  const scene::Scene& planned = last ? last->scene : perceived;
  const scene::Scene final_scene =
      options.perceive ? TrueFinalScene(scenario.scene, perceived, planned) : planned;
  const bool failed = !last || last->status == agent::PlanOutcome::Status::kModelFailed ||
                      last->status == agent::PlanOutcome::Status::kDeadline ||
                      last->status == agent::PlanOutcome::Status::kInterrupted ||
                      outcomes.size() < scenario.commands.size();
  const GoalCheck check = CheckGoal(scenario, final_scene, ending);
  r.goal_failures = check.failures;
  r.success = check.met && !failed;
  r.failure = FirstFailure(r, last);

  if (!options.out_dir.empty()) {
    WriteText(out / "records" / (name + ".json"), RecordJson(r) + "\n");
    if (options.renders && repeat == 0) {
      render::RenderOptions before;
      before.title = "before: " + scenario.CommandText();
      render::WritePng(render::RenderScene(scenario.scene, std::nullopt, before),
                       (out / "renders" / (scenario.id + "_before.png")).string());
      render::RenderOptions after;
      after.title = std::string(r.success ? "success" : "FAILED") + ": " + scenario.CommandText();
      render::WritePng(render::RenderScene(final_scene, std::nullopt, after),
                       (out / "renders" / (scenario.id + "_after.png")).string());
    }
  }
  return r;
}

std::string Csv(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string Percent(double rate) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", 100.0 * rate);
  return buffer;
}

}  // namespace

void RunOptions::Validate() const {
  if (repeat < 1) throw InputError("repeat", "must be at least 1");
  if (jobs < 1) throw InputError("jobs", "must be at least 1");
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) {
    throw InputError("shard", "expected i/n with 1 ≤ i ≤ n, got " + std::to_string(shard_index) +
                                  "/" + std::to_string(shard_count));
  }
}

std::uint64_t RunSeed(std::uint64_t seed, const std::string& scenario_id, int repeat) {
  // FNV-1a over the id, mixed with the seed and the repeat (splitmix64 finaliser).
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : scenario_id) h = (h ^ c) * 1099511628211ull;
  std::uint64_t z = h ^ (seed * 0x9E3779B97F4A7C15ull) ^ (static_cast<std::uint64_t>(repeat) << 32);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

scene::Scene TrueFinalScene(const scene::Scene& truth, const scene::Scene& perceived,
                            const scene::Scene& perceived_final) {
  scene::Scene out = truth;
  out.objects.clear();
  out.held = perceived_final.held;
  std::set<std::string> placed;
  for (const scene::Object& o : perceived_final.objects) {
    const scene::Object* seen = perceived.Find(o.id);
    const bool moved =
        !seen || (seen->position - o.position).norm() > 1e-6 || std::abs(seen->yaw - o.yaw) > 1e-9;
    if (moved && truth.Find(o.id)) {
      out.objects.push_back(o);
      placed.insert(o.id);
    }
  }
  for (const scene::Object& o : truth.objects) {
    if (placed.count(o.id)) continue;
    const bool taken = perceived.Find(o.id) && !perceived_final.Find(o.id);
    if (!taken) out.objects.push_back(o);  // unseen or untouched: where it truly is
  }
  return out;
}

std::vector<RunRecord> RunSuite(const Suite& suite, const Planner& planner,
                                const RunOptions& options) {
  options.Validate();
  if (!options.out_dir.empty()) {
    for (const char* sub : {"records", "transcripts"})
      fs::create_directories(fs::path(options.out_dir) / sub);
    if (options.renders) fs::create_directories(fs::path(options.out_dir) / "renders");
  }
  struct Job {
    const Scenario* scenario;
    int repeat;
  };
  std::vector<Job> jobs;
  for (std::size_t i = 0; i < suite.scenarios.size(); ++i) {
    if (static_cast<int>(i % options.shard_count) != options.shard_index - 1) continue;
    for (int k = 0; k < options.repeat; ++k) jobs.push_back({&suite.scenarios[i], k});
  }
  std::vector<RunRecord> records(jobs.size());
  std::vector<std::exception_ptr> errors(jobs.size());
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  int done = 0;
  const auto work = [&]() {
    for (std::size_t j = next++; j < jobs.size(); j = next++) {
      try {
        records[j] = RunOne(suite, *jobs[j].scenario, jobs[j].repeat, planner, options);
      } catch (...) {
        errors[j] = std::current_exception();
        next = jobs.size();  // stop handing out work
        continue;
      }
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(++done, static_cast<int>(jobs.size()), records[j]);
      }
    }
  };
  const int threads = std::min<int>(options.jobs, std::max<int>(1, jobs.size()));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (!errors[j]) continue;
    try {
      std::rethrow_exception(errors[j]);
    } catch (const InputError& e) {
      throw InputError(e.field(), "scenario " + jobs[j].scenario->id + ": " + e.message());
    }
  }
  return records;
}

Summary Summarize(const std::vector<RunRecord>& records) {
  Summary summary;
  if (!records.empty()) summary.suite = records.front().suite;
  CategoryRow total{"total"};
  std::set<std::string> all_ids;
  for (const Category c : kOrder) {
    CategoryRow row{CategoryName(c)};
    std::set<std::string> ids;
    double steps = 0.0;
    for (const RunRecord& r : records) {
      if (r.category != row.category) continue;
      ids.insert(r.id);
      ++row.runs;
      row.successes += r.success;
      steps += r.steps;
    }
    row.scenarios = static_cast<int>(ids.size());
    row.success_rate = row.runs ? static_cast<double>(row.successes) / row.runs : 0.0;
    row.mean_steps = row.runs ? steps / row.runs : 0.0;
    total.runs += row.runs;
    total.successes += row.successes;
    total.scenarios += row.scenarios;
    total.mean_steps += steps;
    summary.categories.push_back(row);
  }
  total.success_rate = total.runs ? static_cast<double>(total.successes) / total.runs : 0.0;
  total.mean_steps = total.runs ? total.mean_steps / total.runs : 0.0;
  summary.categories.push_back(total);

  std::map<std::string, TermRow> terms;
  for (const RunRecord& r : records) {
    if (r.term.empty()) continue;
    TermRow& row = terms[r.term];
    row.term = r.term;
    ++row.runs;
    row.successes += r.success;
  }
  for (auto& [name, row] : terms) {
    row.success_rate = static_cast<double>(row.successes) / row.runs;
    summary.terms.push_back(row);
  }
  std::map<std::string, TermRow> tags;
  for (const RunRecord& r : records) {
    for (const std::string& tag : r.tags) {
      TermRow& row = tags[tag];
      row.term = tag;
      ++row.runs;
      row.successes += r.success;
    }
  }
  for (auto& [name, row] : tags) {
    row.success_rate = static_cast<double>(row.successes) / row.runs;
    summary.tags.push_back(row);
  }
  std::vector<const RunRecord*> sorted;
  for (const RunRecord& r : records) sorted.push_back(&r);
  std::sort(sorted.begin(), sorted.end(), [](const RunRecord* a, const RunRecord* b) {
    return std::tie(a->id, a->repeat) < std::tie(b->id, b->repeat);
  });
  for (const RunRecord* r : sorted) {
    if (!r->success)
      summary.failures.push_back(r->id + " r" + std::to_string(r->repeat) + ": " + r->failure);
  }
  return summary;
}

std::string RecordJson(const RunRecord& r) {
  ordered_json j;
  j["suite"] = r.suite;
  j["id"] = r.id;
  j["category"] = r.category;
  j["term"] = r.term;
  j["command"] = r.command;
  j["repeat"] = r.repeat;
  j["seed"] = r.seed;
  j["expect"] = r.expect;
  j["tags"] = r.tags;
  j["success"] = r.success;
  j["refused"] = r.refused;
  j["status"] = r.status;
  j["reason"] = r.reason;
  j["candidates"] = r.candidates;
  j["steps"] = r.steps;
  j["failure"] = r.failure;
  j["goal_failures"] = r.goal_failures;
  j["final_answer"] = r.final_answer;
  j["planner"] = r.planner;
  j["prompt_tokens"] = r.prompt_tokens;
  j["completion_tokens"] = r.completion_tokens;
  j["model_ms"] = r.model_ms;
  j["wall_ms"] = r.wall_ms;
  return j.dump(2);
}

RunRecord ParseRecord(std::string_view json_text, const std::string& what) {
  const json j = scene::ParseJsonDocument(json_text, what);
  RunRecord r;
  try {
    r.suite = j.at("suite").get<std::string>();
    r.id = j.at("id").get<std::string>();
    r.category = j.at("category").get<std::string>();
    r.term = j.at("term").get<std::string>();
    r.command = j.at("command").get<std::string>();
    r.repeat = j.at("repeat").get<int>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.expect = j.at("expect").get<std::string>();
    r.tags = j.at("tags").get<std::vector<std::string>>();
    r.success = j.at("success").get<bool>();
    r.refused = j.at("refused").get<bool>();
    r.status = j.at("status").get<std::string>();
    r.reason = j.at("reason").get<std::string>();
    r.candidates = j.at("candidates").get<std::vector<std::string>>();
    r.steps = j.at("steps").get<int>();
    r.failure = j.at("failure").get<std::string>();
    r.goal_failures = j.at("goal_failures").get<std::vector<std::string>>();
    r.final_answer = j.at("final_answer").get<std::string>();
    r.planner = j.at("planner").get<std::string>();
    r.prompt_tokens = j.at("prompt_tokens").get<int>();
    r.completion_tokens = j.at("completion_tokens").get<int>();
    r.model_ms = j.at("model_ms").get<double>();
    r.wall_ms = j.at("wall_ms").get<double>();
  } catch (const json::exception& e) {
    throw InputError(what, std::string("not a run record: ") + e.what());
  }
  return r;
}

std::string SummaryMarkdown(const Summary& s) {
  std::ostringstream out;
  out << "# " << (s.suite.empty() ? "evaluation" : s.suite) << "\n\n";
  out << "| Category | Scenarios | Runs | Success rate | Average steps |\n";
  out << "|---|---:|---:|---:|---:|\n";
  for (const CategoryRow& row : s.categories) {
    if (row.runs == 0 && row.category != "total") continue;
    char steps[16];
    std::snprintf(steps, sizeof steps, "%.1f", row.mean_steps);
    const bool total = row.category == "total";
    out << "| " << (total ? "**total**" : row.category) << " | " << row.scenarios << " | "
        << row.runs << " | " << Percent(row.success_rate) << " (" << row.successes << "/"
        << row.runs << ") | " << steps << " |\n";
  }
  if (!s.terms.empty()) {
    out << "\n| Spatial term (simple) | Runs | Success rate |\n|---|---:|---:|\n";
    for (const TermRow& row : s.terms)
      out << "| " << row.term << " | " << row.runs << " | " << Percent(row.success_rate) << " |\n";
  }
  if (!s.tags.empty()) {
    out << "\n| Tag | Runs | Success rate |\n|---|---:|---:|\n";
    for (const TermRow& row : s.tags) {
      out << "| " << row.term << " | " << row.runs << " | " << Percent(row.success_rate) << " ("
          << row.successes << "/" << row.runs << ") |\n";
    }
  }
  if (!s.failures.empty()) {
    out << "\nFailures:\n";
    for (const std::string& f : s.failures) out << "- " << f << "\n";
  }
  return out.str();
}

std::string RecordsCsv(const std::vector<RunRecord>& records) {
  std::ostringstream out;
  out << "suite,id,category,term,repeat,seed,expect,success,refused,status,reason,steps,"
         "prompt_tokens,completion_tokens,model_ms,wall_ms,failure,command\n";
  for (const RunRecord& r : records) {
    out << Csv(r.suite) << ',' << Csv(r.id) << ',' << r.category << ',' << r.term << ',' << r.repeat
        << ',' << r.seed << ',' << r.expect << ',' << r.success << ',' << r.refused << ','
        << Csv(r.status) << ',' << r.reason << ',' << r.steps << ',' << r.prompt_tokens << ',' << r.completion_tokens << ','
        << r.model_ms << ',' << r.wall_ms << ',' << Csv(r.failure) << ',' << Csv(r.command) << '\n';
  }
  return out.str();
}

std::string SummaryJson(const Summary& s, const std::vector<RunRecord>& records) {
  ordered_json j;
  j["suite"] = s.suite;
  j["categories"] = ordered_json::array();
  for (const CategoryRow& row : s.categories) {
    j["categories"].push_back({{"category", row.category},
                               {"scenarios", row.scenarios},
                               {"runs", row.runs},
                               {"successes", row.successes},
                               {"success_rate", row.success_rate},
                               {"mean_steps", row.mean_steps}});
  }
  j["terms"] = ordered_json::array();
  for (const TermRow& row : s.terms) {
    j["terms"].push_back({{"term", row.term},
                          {"runs", row.runs},
                          {"successes", row.successes},
                          {"success_rate", row.success_rate}});
  }
  j["tags"] = ordered_json::array();
  for (const TermRow& row : s.tags) {
    j["tags"].push_back({{"tag", row.term},
                         {"runs", row.runs},
                         {"successes", row.successes},
                         {"success_rate", row.success_rate}});
  }
  j["failures"] = s.failures;
  j["runs"] = ordered_json::array();
  for (const RunRecord& r : records) j["runs"].push_back(ordered_json::parse(RecordJson(r)));
  return j.dump(2);
}

void WriteRunReport(const std::string& dir, const Summary& summary,
                    const std::vector<RunRecord>& records) {
  fs::create_directories(dir);
  WriteText(fs::path(dir) / "summary.md", SummaryMarkdown(summary));
  WriteText(fs::path(dir) / "summary.csv", RecordsCsv(records));
  WriteText(fs::path(dir) / "summary.json", SummaryJson(summary, records) + "\n");
  std::vector<Bar> by_category, by_term;
  for (const CategoryRow& row : summary.categories) {
    if (row.runs > 0) by_category.push_back({row.category, row.success_rate});
  }
  for (const TermRow& row : summary.terms) by_term.push_back({row.term, row.success_rate});
  WriteBarCharts((fs::path(dir) / "summary.png").string(),
                 "success: " + (summary.suite.empty() ? std::string("evaluation") : summary.suite),
                 {{"by category", by_category}, {"simple, by spatial term", by_term}});
}

std::vector<RunRecord> MergeRecords(const std::vector<std::string>& dirs) {
  std::vector<RunRecord> out;
  std::map<std::pair<std::string, int>, std::string> seen;
  for (const std::string& dir : dirs) {
    const fs::path records = fs::path(dir) / "records";
    if (!fs::is_directory(records))
      throw InputError("merge", "'" + dir + "' has no records/ folder (not an eval run output)");
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(records)) {
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      RunRecord r = ParseRecord(scene::ReadTextFile(file.string(), "record"), file.string());
      const auto [it, inserted] = seen.emplace(std::make_pair(r.id, r.repeat), dir);
      if (!inserted) {
        throw InputError("merge", "run " + RunName(r.id, r.repeat) + " is in both '" + it->second +
                                      "' and '" + dir + "'");
      }
      if (!out.empty() && out.front().suite != r.suite) {
        throw InputError("merge", "'" + file.string() + "' is of suite '" + r.suite + "', not '" +
                                      out.front().suite + "'");
      }
      out.push_back(std::move(r));
    }
  }
  std::sort(out.begin(), out.end(), [](const RunRecord& a, const RunRecord& b) {
    return std::tie(a.id, a.repeat) < std::tie(b.id, b.repeat);
  });
  return out;
}

}  // namespace placewise::eval
