// Runs the offline planner on a small scene with the library: "make a bowl of fruits".
#include <cstdio>

#include <placewise/agent/agent.h>
#include <placewise/agent/offline_planner.h>
#include <placewise/agent/placing_reasoner.h>
#include <placewise/execution/executor.h>
#include <placewise/scene/scene_io.h>

int main() {
  using namespace placewise;
  const scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "024_bowl", "position": [0.1, 0.0, 0.0]},
                  {"id": "013_apple", "position": [-0.2, 0.2, 0.0]},
                  {"id": "017_orange", "position": [-0.2, -0.2, 0.0]}]})");
  execution::ImmediateExecutor executor;
  agent::PhraseReasoner reasoner;
  agent::World world(scene, executor, reasoner);
  agent::OfflinePolicy policy;
  const agent::PlanOutcome outcome = agent::RunAgent("make a bowl of fruits", world, policy);
  for (const agent::Step& step : outcome.steps) {
    std::printf("%s -> %s\n", step.action.c_str(), step.observation.c_str());
  }
  std::printf("Final Answer: %s\n", outcome.final_answer.c_str());
  int inside = 0;
  for (const scene::Object& o : outcome.scene.objects) {
    inside += outcome.scene.RestingOn(o).id == "024_bowl";
  }
  return outcome.status == agent::PlanOutcome::Status::kDone && inside == 2 ? 0 : 1;
}
