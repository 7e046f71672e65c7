// The agent's world and its five tools: get_object_list, get_object_pose, pick_object,
// place_object, release_object. A tool checks its preconditions, calls the placing reasoner,
// the solver and the executor, and answers with an Observation: a short sentence that says what
// happened or why not ("You have picked up 011_banana", "no free space to the left of 029_plate
// on the table"). Names resolve like the phrase grammar ("banana" → 011_banana).
//
//   World world(scene, executor, reasoner);
//   ToolBox tools;
//   ToolResult r = tools.Run(world, "pick_object", "banana");
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "agent/executor.h"
#include "agent/placing_reasoner.h"
#include "scene/scene.h"
#include "solver/placement_solver.h"

namespace placewise::agent {

// What the agent acts on: the evolving scene (with the held object), and the parts that act.
class World {
 public:
  World(scene::Scene scene, Executor& executor, PlacementReasoner& reasoner,
        solver::PlacementSolver::Options solver_options = {});

  const scene::Scene& scene() const { return scene_; }
  scene::Scene& scene() { return scene_; }
  Executor& executor() { return executor_; }
  PlacementReasoner& reasoner() { return reasoner_; }
  const solver::PlacementSolver& solver() const { return solver_; }

 private:
  scene::Scene scene_;
  Executor& executor_;
  PlacementReasoner& reasoner_;
  solver::PlacementSolver solver_;
};

struct [[nodiscard]] ToolResult {
  std::string observation;
  bool ok = true;                // false: the tool refused or failed (the observation says why)
  std::vector<ModelCall> calls;  // model calls the tool made (the placing reasoner's)
};

struct ToolSpec {
  std::string name;
  std::string description;  // for the prompt
};

class ToolBox {
 public:
  ToolBox();

  const std::vector<ToolSpec>& specs() const { return specs_; }
  std::vector<std::string> names() const;
  // "name: description", one per line, for the planner prompt.
  std::string Describe() const;

  // Runs a tool. An unknown name gives UnknownToolObservation and ok = false. Throws only
  // ModelError (a model server failed during the placing reasoner's call).
  ToolResult Run(World& world, std::string_view name, std::string_view input) const;

 private:
  std::vector<ToolSpec> specs_;
};

}  // namespace placewise::agent
