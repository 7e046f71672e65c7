// The planner the evaluation tests run: the offline policy with immediate moves, a fresh one per
// run (as the CLI makes them).
#pragma once

#include "agent/agent.h"
#include "agent/executor.h"
#include "agent/offline_planner.h"
#include "agent/placing_reasoner.h"
#include "eval/scenario.h"

namespace placewise::eval::testing {

inline agent::PlanOutcome PlanOffline(const Scenario& scenario, const scene::Scene& scene,
                                      const agent::AgentOptions& options) {
  agent::ImmediateExecutor executor;
  agent::PhraseReasoner reasoner;
  agent::OfflinePolicy policy;
  agent::World world(scene, executor, reasoner);
  return agent::RunAgent(scenario.command, world, policy, options);
}

}  // namespace placewise::eval::testing
