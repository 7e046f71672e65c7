// Places a mug to the left of a plate from constraints in JSON, with the solver component only.
#include <cstdio>

#include <placewise/constraints/constraint.h>
#include <placewise/scene/scene_io.h>
#include <placewise/solver/placement_solver.h>

int main() {
  using namespace placewise;
  const scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]}], "held": null})");
  const constraints::ConstraintSet request = constraints::ParseConstraintSet(
      R"({"object": "025_mug", "constraints": [{"relation": "left_of", "reference": "029_plate"}]})",
      &scene);
  const solver::PlacementResult result = solver::PlacementSolver().Solve(scene, request);
  if (!result.placed()) {
    std::printf("infeasible: %s\n", result.message.c_str());
    return 1;
  }
  std::printf("025_mug at (%.3f, %.3f), yaw %.3f\n", result.pose.x, result.pose.y, result.pose.yaw);
  return result.pose.y > 0.05 ? 0 : 1;  // left of the plate is +y
}
