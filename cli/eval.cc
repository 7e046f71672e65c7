// `placewise eval run | check | merge | spatial`: scenario suites judged by the constraint predicates.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <map>
#include <set>
#include <thread>

#include <placewise/agent/prompts.h>
#include <placewise/eval/runner.h>
#include <placewise/eval/scenario.h>
#include <placewise/eval/spatial.h>
#include <placewise/perception/simulated_detector.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>
#include "cli/commands.h"
#include "cli/common.h"

namespace placewise::cli {
namespace {

using nlohmann::ordered_json;

// The simulated detector of --perception sim, seeded per run; its warnings stay out of the
// progress output (the transcripts show what the planner saw).
eval::Perceive PerceiveFor(const PerceptionArgs& args) {
  if (args.mode == "none") return {};
  const perception::SimulatedDetectorOptions options = DetectorOptionsOf(args);
  std::string error;
  if (!options.IsValid(&error)) throw scene::InputError("noise", error);
  return [options](const scene::Scene& truth, std::uint64_t seed) {
    perception::SimulatedDetectorOptions seeded = options;
    seeded.seed = seed;
    return perception::SimulatedSource(truth, seeded).Load().scene;
  };
}

eval::Planner PlannerFor(const ModelChoice& choice, const ArmChoice& arm,
                         const agent::Prompts& prompts) {
  return [choice, arm, &prompts](const eval::Scenario& scenario, const scene::Scene& scene,
                                 const agent::AgentOptions& options) {
    agent::AgentOptions timed = options;
    if (timed.deadline_s <= 0.0) timed.deadline_s = choice.deadline_s;
    return PlanCommands(choice, arm, prompts, scenario.commands, scene, timed);
  };
}

void ParseShard(const std::string& text, eval::RunOptions* options) {
  if (text.empty()) return;
  int i = 0, n = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &rest) != 2)
    throw scene::InputError("shard", "expected i/n (e.g. 2/4), got '" + text + "'");
  options->shard_index = i;
  options->shard_count = n;
}

// A bar on a terminal, a line per run otherwise (logs of a cluster job).
class Progress {
 public:
  explicit Progress(std::string what) : what_(std::move(what)), tty_(isatty(STDERR_FILENO) != 0) {}
  void Update(int done, int total, const eval::RunRecord& r) {
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = total ? kWidth * done / total : kWidth;
      std::fprintf(stderr, "\r%s [%s%s] %d/%d %-28.28s %s", what_.c_str(),
                   std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(),
                   done, total, r.id.c_str(), r.success ? "ok  " : "FAIL");
      if (done == total) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "%s [%d/%d] %s r%d: %s%s\n", what_.c_str(), done, total, r.id.c_str(),
                   r.repeat, r.success ? "ok" : "FAIL: ", r.success ? "" : r.failure.c_str());
    }
    std::fflush(stderr);
  }

 private:
  std::string what_;
  bool tty_;
};

void Report(const eval::Summary& summary, const std::vector<eval::RunRecord>& records,
            const std::string& out, bool json) {
  if (!out.empty()) eval::WriteRunReport(out, summary, records);
  if (json) {
    std::cout << eval::SummaryJson(summary, records) << "\n";
  } else {
    std::cout << eval::SummaryMarkdown(summary);
    if (!out.empty()) std::cout << "\nWrote " << out << "/summary.{md,csv,json,png}\n";
  }
}

}  // namespace

int RunEvalRun(const EvalRunArgs& args) {
  return Guard(args.json, [&]() -> int {
    const eval::Suite suite = eval::ReadSuiteFile(ShippedPath(args.suite));
    const agent::Prompts prompts = agent::LoadPrompts(args.choice.prompt_dir);
    eval::RunOptions options;
    options.repeat = args.repeat;
    options.jobs = args.jobs > 0
                       ? args.jobs
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const bool recording = !args.choice.record.empty() || !args.choice.record_missing.empty();
    if (recording && options.jobs > 1) {
      std::cerr << "placewise: note: recording a model's exchanges runs one job at a time\n";
      options.jobs = 1;
    }
    ParseShard(args.shard, &options);
    options.seed = args.seed;
    options.perceive = PerceiveFor(args.perception);
    options.planner_name = PlannerName(args.choice);
    options.placer_name = PlacerName(args.choice);
    options.out_dir = args.out;
    options.renders = !args.no_renders;
    Progress progress("eval " + suite.name);
    options.progress = [&](int done, int total, const eval::RunRecord& r) {
      progress.Update(done, total, r);
    };
    const auto start = std::chrono::steady_clock::now();
    const std::vector<eval::RunRecord> records =
        eval::RunSuite(suite, PlannerFor(args.choice, args.arm, prompts), options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    Report(eval::Summarize(records), records, args.out, args.json);
    std::fprintf(stderr, "placewise: %zu runs of %s in %.1f s (%d jobs)\n", records.size(),
                 suite.name.c_str(), seconds, options.jobs);
    return kDone;
  });
}

int RunEvalMerge(const EvalMergeArgs& args) {
  return Guard(args.json, [&]() -> int {
    const std::vector<eval::RunRecord> records = eval::MergeRecords(args.dirs);
    if (records.empty()) throw scene::InputError("merge", "no run records in the given folders");
    Report(eval::Summarize(records), records, args.out, args.json);
    return kDone;
  });
}

int RunEvalCheck(const EvalCheckArgs& args) {
  return Guard(args.json, [&]() -> int {
    const eval::Suite suite = eval::ReadSuiteFile(ShippedPath(args.suite));
    std::map<std::string, int> categories, expects, tags, reasons;
    std::set<std::string> scenes;
    int commands = 0, sessions = 0;
    for (const eval::Scenario& s : suite.scenarios) {
      ++categories[eval::CategoryName(s.category)];
      ++expects[eval::ExpectName(s.expect)];
      for (const std::string& tag : s.tags) ++tags[tag];
      if (!s.reason.empty()) ++reasons[s.reason];
      scenes.insert(scene::WriteScene(s.scene));
      commands += static_cast<int>(s.commands.size());
      sessions += s.commands.size() > 1;
    }
    if (args.json) {
      ordered_json out;
      out["suite"] = suite.name;
      out["scenarios"] = suite.scenarios.size();
      out["commands"] = commands;
      out["sessions"] = sessions;
      out["distinct_scenes"] = scenes.size();
      out["categories"] = categories;
      out["expect"] = expects;
      out["reasons"] = reasons;
      out["tags"] = tags;
      std::cout << JsonText(out) << "\n";
      return kDone;
    }
    std::cout << suite.name << ": " << suite.scenarios.size() << " scenarios, " << commands
              << " commands (" << sessions << " sessions of several), " << scenes.size()
              << " distinct scenes\n";
    const auto print = [](const char* what, const std::map<std::string, int>& counts) {
      if (counts.empty()) return;
      std::cout << "  " << what << ":";
      for (const auto& [name, n] : counts) std::cout << " " << name << " " << n;
      std::cout << "\n";
    };
    print("categories", categories);
    print("expect", expects);
    print("refusal reasons", reasons);
    print("tags", tags);
    return kDone;
  });
}

int RunEvalSpatial(const EvalSpatialArgs& args) {
  return Guard(args.json, [&]() -> int {
    const eval::Suite suite = eval::ReadSuiteFile(ShippedPath(args.suite));
    const agent::Prompts prompts = agent::LoadPrompts(args.choice.prompt_dir);
    PerceptionArgs perception;
    perception.mode = args.noise > 0.0 || args.yaw_noise > 0.0 ? "sim" : "none";
    perception.noise = args.noise;
    perception.yaw_noise = args.yaw_noise;
    eval::SpatialOptions options;
    options.repeat = args.repeat;
    options.seed = args.seed;
    options.noise = args.noise;
    options.perceive = PerceiveFor(perception);
    const auto start = std::chrono::steady_clock::now();
    const eval::SpatialReport report =
        eval::RunSpatial(suite, PlannerFor(args.choice, args.arm, prompts), options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!args.out.empty()) eval::WriteSpatialReport(args.out, report);
    if (args.json) {
      std::cout << eval::SpatialJson(report) << "\n";
    } else {
      std::cout << eval::SpatialMarkdown(report);
      if (!args.out.empty())
        std::cout << "\nWrote " << args.out << "/spatial.{md,csv,json} and spatial_<term>.png\n";
    }
    std::fprintf(stderr, "placewise: %zu placements in %.1f s\n", report.samples.size(), seconds);
    return kDone;
  });
}

}  // namespace placewise::cli
