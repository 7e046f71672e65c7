// The planner the evaluation tests run: the offline policy with immediate moves, a fresh one per
// run (as the CLI makes them).
#pragma once

#include <vector>

#include <placewise/agent/agent.h>
#include <placewise/execution/executor.h>
#include <placewise/agent/offline_planner.h>
#include <placewise/agent/placing_reasoner.h>
#include <placewise/eval/scenario.h>

namespace placewise::eval::testing {

inline std::vector<agent::PlanOutcome> PlanOffline(const Scenario& scenario,
                                                   const scene::Scene& scene,
                                                   const agent::AgentOptions& options) {
  execution::ImmediateExecutor executor;
  agent::PhraseReasoner reasoner;
  std::vector<agent::PlanOutcome> outcomes;
  scene::Scene now = scene;
  for (const std::string& command : scenario.commands) {
    agent::OfflinePolicy policy;
    agent::World world(now, executor, reasoner);
    outcomes.push_back(agent::RunAgent(command, world, policy, options));
    now = outcomes.back().scene;
  }
  return outcomes;
}

}  // namespace placewise::eval::testing
