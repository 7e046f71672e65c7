// Arm planning time per pick and per place in 20-object scenes, p50 and p95, and the success
// rate over random reachable requests. A request: an object of the scene the arm can grasp from
// where it stands (its grasp has an IK solution) and a free pose for it (the placement solver's
// answer to "anywhere free" or a relation to another object, accepted by CanPlace). A request
// counts when the object can be grasped where it stands (CanPick: a collision-free arm
// configuration at a grasp and at its pre-grasp); success means both motions were planned and
// carried out. Targets:
// p50 ≤ 50 ms, success ≥ 99 %.
//
//   build/bench/arm_bench [--requests 100] [--planner rrtconnect]
//   build/bench/arm_bench --reach          (where an apple can be picked from: on-table mount
//                                           beside a base standing off the table)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <placewise/arm/executor.h>
#include <placewise/arm/grasps.h>
#include <placewise/constraints/constraint.h>
#include <placewise/scene/scene_io.h>
#include <placewise/solver/placement_solver.h>
#include "tests/support/random_scenes.h"
#include "tests/support/stats.h"

namespace {

using placewise::testing::Percentile;

using namespace placewise;

}  // namespace

int main(int argc, char** argv) {
  int requests = 100;
  std::string planner = "rrtconnect";
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--requests") requests = std::max(1, std::atoi(argv[i + 1]));
    if (std::string(argv[i]) == "--planner") planner = argv[i + 1];
  }
  if (argc > 1 && std::string(argv[1]) == "--reach") {
    // Where an apple can be picked from on an empty 0.9 x 0.6 m table, on a 5 cm grid, from the
    // default mount (on the table's -x edge) and, side by side, from a base standing just off
    // the table (0.1 m beyond the edge).
    const scene::Scene empty = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
        "objects": []})");
    arm::RobotModel on_table = arm::RobotModel::Panda();
    on_table.set_base_pose(arm::RobotModel::DefaultBasePose(0.9));
    arm::RobotModel off_table = on_table;
    Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
    off.translation() = Eigen::Vector3d(-0.45 - 0.1, 0.0, 0.0);
    off_table.set_base_pose(off);
    const arm::MotionExecutor mounted(on_table, {}), beside(off_table, {});
    const scene::Polygon2 base = on_table.BaseFootprint();
    int reachable[2] = {0, 0}, cells = 0, under_base = 0;
    std::printf(
        "apple graspable where it stands ('#'), robot at the bottom, +y to the left;\n"
        "'o' where the mounted base stands\n\n");
    std::printf("         %-13s %s\n", "on the table", "0.1 m off it");
    for (double x = 0.4; x >= -0.4 - 1e-9; x -= 0.05) {
      std::string rows[2];
      for (double y = 0.25; y >= -0.25 - 1e-9; y -= 0.05) {
        scene::Scene s = empty;
        scene::Object apple = s.NewObject("013_apple", "013_apple");
        apple.position = {x, y, 0.0};
        s.objects.push_back(apple);
        const bool blocked = scene::SignedDistance(apple.Footprint(), base) < 0.01;
        under_base += blocked;
        ++cells;
        const bool ok[2] = {!blocked && mounted.CanPick(s, "013_apple"),
                            beside.CanPick(s, "013_apple")};
        for (int m = 0; m < 2; ++m) {
          reachable[m] += ok[m];
          rows[m] += ok[m] ? '#' : (m == 0 && blocked ? 'o' : '.');
        }
      }
      std::printf("x %+.2f  %-13s %s\n", x, rows[0].c_str(), rows[1].c_str());
    }
    std::printf("\non the table: %d of %d cells (%.0f %%), %d of the %d cells free of the base\n",
                reachable[0], cells, 100.0 * reachable[0] / cells, reachable[0],
                cells - under_base);
    std::printf("0.1 m off it: %d of %d cells (%.0f %%)\n", reachable[1], cells,
                100.0 * reachable[1] / cells);
    return 0;
  }
  testing::RandomScenes random(2026);
  testing::RandomSceneOptions scene_options;
  scene_options.min_objects = 20;
  scene_options.max_objects = 20;
  scene_options.min_table = {0.9, 0.6};
  scene_options.max_table = {0.9, 0.6};
  scene_options.area_per_object = 0.0;
  scene_options.custom_fraction = 0.1;
  scene_options.stack_fraction = 0.0;
  scene_options.min_gap = 0.02;
  scene_options.robot_base = [](const scene::Table& table) {
    arm::RobotModel robot = arm::RobotModel::Panda();
    robot.set_base_pose(arm::RobotModel::DefaultBasePose(table.size.x()));
    return robot.BaseFootprint();
  };

  std::vector<double> pick_ms, place_ms;
  int attempted = 0, succeeded = 0, skipped = 0, unplaceable = 0;
  std::vector<std::string> failures;
  constexpr int kPerScene = 10;
  while (attempted < requests) {
    scene::Scene scene = random.Scene(scene_options);
    arm::RobotModel robot = arm::RobotModel::Panda();
    robot.set_base_pose(arm::RobotModel::DefaultBasePose(scene.table.size.x()));
    arm::ExecutorOptions options;
    options.planner.planner = planner;
    arm::MotionExecutor executor(robot, options);
    for (int k = 0; k < kPerScene && attempted < requests; ++k) {
      // A graspable object with nothing on it, chosen at random.
      std::vector<std::string> candidates;
      for (const scene::Object& o : scene.objects) {
        if (o.graspable && scene.ObjectsOn(o.id).empty() &&
            !arm::GraspsFor(o, robot.max_opening()).empty()) {
          candidates.push_back(o.id);
        }
      }
      if (candidates.empty()) break;
      const std::string id = candidates[random.Integer(0, static_cast<int>(candidates.size()) - 1)];
      scene::Scene trial = scene;
      if (!executor.CanPick(trial, id)) {
        ++skipped;  // out of reach, or every grasp collides with a neighbour: draw another
        continue;
      }
      const execution::Outcome pick = executor.Pick(trial, id);
      ++attempted;
      pick_ms.push_back(pick.planning_ms);
      if (!pick.ok()) {
        failures.push_back("pick " + id + ": " + pick.reason);
        continue;
      }
      // Where to: anywhere free, or next to / left of another object, among reachable poses.
      constraints::ConstraintSet set;
      set.object = id;
      const int kind = random.Integer(0, 2);
      if (kind == 0 || trial.objects.empty()) {
        set.constraints.push_back(
            constraints::Constraint::InRegion(constraints::Region::kAnywhere));
      } else {
        const std::string& other =
            trial.objects[random.Integer(0, static_cast<int>(trial.objects.size()) - 1)].id;
        set.constraints.push_back(constraints::Constraint::Relative(
            kind == 1 ? constraints::Relation::kNextTo : constraints::Relation::kLeftOf, {other}));
      }
      solver::PlacementSolver::Options solver_options;
      solver_options.accept = [&](const Eigen::Vector3d& position, double yaw) {
        return executor.CanPlace(trial, position, yaw);
      };
      const solver::PlacementResult where =
          solver::PlacementSolver(solver_options).Solve(trial, set);
      if (!where.placed()) {
        // No reachable free pose for this relation: put it back where it came from instead.
        set.constraints = {constraints::Constraint::InRegion(constraints::Region::kAnywhere)};
      }
      const solver::PlacementResult target =
          where.placed() ? where : solver::PlacementSolver(solver_options).Solve(trial, set);
      if (!target.placed()) {
        // Nowhere the arm can put it down: not a reachable request after all.
        --attempted;
        ++unplaceable;
        break;
      }
      const execution::Outcome place = executor.Place(trial, target.position(), target.pose.yaw);
      place_ms.push_back(place.planning_ms);
      if (!place.ok()) {
        failures.push_back("place " + id + ": " + place.reason);
        break;  // the arm still holds it: go on with a fresh scene
      }
      ++succeeded;
      scene = trial;
    }
  }
  const double rate = 100.0 * succeeded / std::max(1, attempted);
  std::printf("arm_bench: %d requests in 20-object scenes on a 0.90 x 0.60 m table, planner %s\n",
              attempted, planner.c_str());
  std::printf(
      "(%d drawn objects could not be grasped where they stood — out of reach, or every\n"
      " grasp collides with a neighbour — and were not counted; %d picked objects had no\n"
      " reachable free pose to go to and were not counted either)\n\n",
      skipped, unplaceable);
  std::printf("%-22s %10s %10s %10s %6s\n", "", "p50", "p95", "target", "met");
  std::printf("%-22s %7.1f ms %7.1f ms %7s %6s\n", "planning per pick", Percentile(pick_ms, 0.5),
              Percentile(pick_ms, 0.95), "50 ms", Percentile(pick_ms, 0.5) <= 50.0 ? "yes" : "NO");
  std::printf("%-22s %7.1f ms %7.1f ms %7s %6s\n", "planning per place", Percentile(place_ms, 0.5),
              Percentile(place_ms, 0.95), "50 ms",
              Percentile(place_ms, 0.5) <= 50.0 ? "yes" : "NO");
  std::printf("%-22s %9.1f %%  %19s %6s\n", "success", rate, "99 %", rate >= 99.0 ? "yes" : "NO");
  for (const std::string& f : failures) std::printf("  failed: %s\n", f.c_str());
  return 0;
}
