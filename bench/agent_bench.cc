// Planning costs, side by side in one process:
//  1. offline "make a bowl of fruits" with five fruits, wall time end to end (scene parse, the
//     ReAct loop, every solve) — target ≤ 0.5 s — in process and as the CLI (without the arm,
//     and with every motion planned for the arm, for comparison);
//  2. the same episode through the model policy with a replayed model (ModelPolicy → recorder
//     in replay mode → parser → tools): the planner's overhead per step, i.e. everything but the
//     time spent inside the model call — target ≤ 5 ms.
// The recording is made first, in this process, from a scripted model that answers with the
// replies the offline policy wrote; the replay then runs from the JSONL file alone.
//
//   build/bench/agent_bench [--runs 20]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <placewise/agent/agent.h>
#include <placewise/agent/offline_planner.h>
#include <placewise/agent/placing_reasoner.h>
#include <placewise/agent/prompts.h>
#include <placewise/agent/recorded_model.h>
#include <placewise/execution/executor.h>
#include <placewise/scene/scene_io.h>
#include "tests/support/stats.h"

namespace {

using placewise::testing::Percentile;

using namespace placewise;
using Clock = std::chrono::steady_clock;

constexpr const char* kScene = R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [
  {"id": "024_bowl", "position": [0.1, 0.0, 0.0]},
  {"id": "011_banana", "position": [-0.25, 0.2, 0.0]},
  {"id": "013_apple", "position": [0.0, -0.2, 0.0]},
  {"id": "017_orange", "position": [0.22, -0.2, 0.0]},
  {"id": "014_lemon", "position": [0.18, 0.22, 0.0]},
  {"id": "018_plum", "position": [0.02, 0.2, 0.0]},
  {"id": "029_plate", "position": [-0.2, -0.14, 0.0]},
  {"id": "025_mug", "position": [0.32, -0.12, 0.0]}]})";
constexpr const char* kCommand = "make a bowl of fruits";

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// Answers with a fixed list of replies, in order: what the offline policy wrote.
class ScriptedModel : public agent::LanguageModel {
 public:
  explicit ScriptedModel(std::vector<std::string> replies) : replies_(std::move(replies)) {}
  std::string name() const override { return "scripted:offline-replies"; }

 protected:
  agent::ChatResult DoComplete(const agent::ChatRequest&) override {
    agent::ChatResult r;
    r.text = next_ < replies_.size() ? replies_[next_++] : "Final Answer: done";
    r.finish_reason = "stop";
    r.latency_ms = 500.0;  // what a served model would take; replay returns it as recorded
    return r;
  }

 private:
  std::vector<std::string> replies_;
  std::size_t next_ = 0;
};

// Measures the wall time spent inside the wrapped model's Complete.
class TimedModel : public agent::LanguageModel {
 public:
  explicit TimedModel(agent::LanguageModel& inner) : inner_(inner) {}
  std::string name() const override { return inner_.name(); }
  double inside_ms = 0.0;

 protected:
  agent::ChatResult DoComplete(const agent::ChatRequest& request) override {
    const auto start = Clock::now();
    agent::ChatResult r = inner_.Complete(request);
    inside_ms += Ms(Clock::now() - start);
    return r;
  }

 private:
  agent::LanguageModel& inner_;
};

struct Episode {
  agent::PlanOutcome outcome;
  double wall_ms = 0.0;
};

Episode Offline() {
  const auto start = Clock::now();
  const scene::Scene scene = scene::ParseScene(kScene);
  execution::ImmediateExecutor executor;
  agent::PhraseReasoner reasoner;
  agent::World world(scene, executor, reasoner);
  agent::OfflinePolicy policy;
  Episode e{agent::RunAgent(kCommand, world, policy), 0.0};
  e.wall_ms = Ms(Clock::now() - start);
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 20;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
  }
  // 1. Offline, end to end.
  std::vector<double> offline_ms;
  Episode reference;
  for (int i = 0; i < runs; ++i) {
    Episode e = Offline();
    offline_ms.push_back(e.wall_ms);
    if (i == 0) reference = std::move(e);
  }
  int fruits_inside = 0;
  for (const scene::Object& o : reference.outcome.scene.objects) {
    if (o.HasCategory("fruit") && reference.outcome.scene.RestingOn(o).id == "024_bowl") {
      ++fruits_inside;
    }
  }

  // The same through the command line, as a user runs it (process start, PCL/OpenCV loading).
  std::vector<double> cli_ms;
  const std::string scene_path = (std::filesystem::temp_directory_path() /
                                  ("placewise_agent_bench_" + std::to_string(::getpid()) + ".json"))
                                     .string();
  {
    std::FILE* f = std::fopen(scene_path.c_str(), "w");
    std::fputs(kScene, f);
    std::fclose(f);
  }
  // The planner on its own (--arm none), and with every motion planned for the arm.
  std::vector<double> arm_ms;
  for (const std::string arm : {"none", "panda"}) {
    const std::string cli = std::string("'") + PLACEWISE_BINARY + "' plan --arm " + arm +
                            " --scene '" + scene_path + "' '" + kCommand +
                            "' --json >/dev/null 2>&1";
    for (int i = 0; i < std::max(3, runs / 4); ++i) {
      const auto start = Clock::now();
      const int rc = std::system(cli.c_str());
      (arm == "none" ? cli_ms : arm_ms).push_back(Ms(Clock::now() - start));
      if (rc != 0) {
        std::fprintf(stderr, "agent_bench: `%s` failed (%d)\n", cli.c_str(), rc);
        return 1;
      }
    }
  }
  std::filesystem::remove(scene_path);

  // 2. Record the offline replies through the model policy, then replay them.
  std::vector<std::string> replies;
  for (const agent::Step& s : reference.outcome.steps) replies.push_back(s.reply);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("placewise_agent_bench_" + std::to_string(::getpid()) + ".jsonl"))
                               .string();
  std::filesystem::remove(path);
  const agent::Prompts prompts = agent::LoadPrompts("");
  const scene::Scene scene = scene::ParseScene(kScene);
  {
    agent::RecordedModel recorder(std::make_unique<ScriptedModel>(replies), "scripted",
                                  agent::RecordedModel::Mode::kRecord, path);
    execution::ImmediateExecutor executor;
    agent::PhraseReasoner reasoner;
    agent::World world(scene, executor, reasoner);
    agent::ModelPolicy policy(recorder, prompts.planner);
    (void)agent::RunAgent(kCommand, world, policy);
  }
  std::vector<double> per_step_ms, model_ms;
  bool identical = true;
  std::size_t steps = 0;
  for (int i = 0; i < runs; ++i) {
    agent::RecordedModel replay(nullptr, "scripted", agent::RecordedModel::Mode::kReplay, path);
    TimedModel timed(replay);
    execution::ImmediateExecutor executor;
    agent::PhraseReasoner reasoner;
    const auto start = Clock::now();
    agent::World world(scene, executor, reasoner);
    agent::ModelPolicy policy(timed, prompts.planner);
    const agent::PlanOutcome outcome = agent::RunAgent(kCommand, world, policy);
    const double wall = Ms(Clock::now() - start);
    steps = outcome.steps.size();
    identical = identical && outcome.final_answer == reference.outcome.final_answer &&
                scene::WriteScene(outcome.scene) == scene::WriteScene(reference.outcome.scene);
    per_step_ms.push_back((wall - timed.inside_ms) / static_cast<double>(steps));
    model_ms.push_back(timed.inside_ms / static_cast<double>(steps));
  }
  std::filesystem::remove(path);

  std::printf("agent_bench: \"%s\", 5 fruits, %d runs each\n\n", kCommand, runs);
  std::printf("%-44s %10s %10s %10s %8s\n", "", "p50", "p95", "target", "met");
  std::printf("%-44s %8.1f ms %7.1f ms %7s %8s\n", "offline episode, wall end to end",
              Percentile(offline_ms, 0.5), Percentile(offline_ms, 0.95), "500 ms",
              Percentile(offline_ms, 0.5) <= 500.0 ? "yes" : "NO");
  std::printf("%-44s %8.1f ms %7.1f ms %7s %8s\n", "`placewise plan --arm none`, process wall",
              Percentile(cli_ms, 0.5), Percentile(cli_ms, 0.95), "500 ms",
              Percentile(cli_ms, 0.5) <= 500.0 ? "yes" : "NO");
  std::printf("%-44s %8.1f ms %7.1f ms\n", "`placewise plan` with the arm, process wall",
              Percentile(arm_ms, 0.5), Percentile(arm_ms, 0.95));
  std::printf("%-44s %8.2f ms %7.2f ms %7s %8s\n", "replayed model: planner overhead per step",
              Percentile(per_step_ms, 0.5), Percentile(per_step_ms, 0.95), "5 ms",
              Percentile(per_step_ms, 0.5) <= 5.0 ? "yes" : "NO");
  std::printf("%-44s %8.3f ms %7.3f ms\n", "replayed model: time inside the model per step",
              Percentile(model_ms, 0.5), Percentile(model_ms, 0.95));
  std::printf(
      "\nsteps per episode: %zu offline, %zu replayed; fruits inside 024_bowl: %d/5; "
      "replay identical to the offline run: %s\n",
      reference.outcome.steps.size(), steps, fruits_inside, identical ? "yes" : "NO");
  return fruits_inside == 5 && identical ? 0 : 1;
}
