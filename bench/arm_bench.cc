// The robot at the table, side by side: the mobile robot (RobotModel::MobilePanda, driving to
// a stand that reaches, the default) and the fixed mount (the Panda on the table's -x edge,
// DefaultBasePose).
//
//   build/bench/arm_bench --reach      where an apple can be picked, on a 5 cm grid of the table
//                                      top at least 5 cm from its edges, on tables from 0.6 x 0.4
//                                      to 1.6 x 0.9 m (target: 100 % for the mobile robot)
//   build/bench/arm_bench [--requests 100] [--planner rrtconnect]
//                                      planning time per pick and per place in 20-object scenes,
//                                      p50 and p95, base placement included, the success rate over
//                                      reachable requests and the base's moves (targets: p50 <=
//                                      50 ms, success >= 99 %)
//
// A request: an object of the scene the robot can grasp (CanPick: a collision-free arm
// configuration at a grasp and at its pre-grasp, from some stand for the mobile robot) and a
// free pose for it (the placement solver's answer to "anywhere free" or a relation to another
// object, accepted by CanPlace); success means both were planned and carried out.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <placewise/arm/executor.h>
#include <placewise/arm/grasps.h>
#include <placewise/arm/stands.h>
#include <placewise/constraints/constraint.h>
#include <placewise/scene/scene_io.h>
#include <placewise/solver/placement_solver.h>
#include "tests/support/random_scenes.h"
#include "tests/support/stats.h"

namespace {

using placewise::testing::Percentile;

using namespace placewise;

arm::RobotModel Fixed(const scene::Scene& scene) {
  arm::RobotModel robot = arm::RobotModel::Panda();
  robot.set_base_pose(arm::RobotModel::DefaultBasePose(scene.table.size.x()));
  return robot;
}

arm::RobotModel Mobile(const scene::Scene& scene) {
  arm::RobotModel robot = arm::RobotModel::MobilePanda();
  const arm::StandOptions options;
  robot.set_mount(arm::DefaultStand(scene.table.size, options).Mount(), arm::FloorPose(options));
  return robot;
}

int Reach() {
  std::printf("arm_bench --reach: an apple graspable where it stands, 5 cm grid, >= 5 cm from "
              "the edges\n\n%-14s %6s   %-24s %-24s\n",
              "table (m)", "cells", "mobile (drives)", "fixed mount");
  bool met = true;
  for (const Eigen::Vector2d& size : {Eigen::Vector2d(0.6, 0.4), Eigen::Vector2d(0.9, 0.6),
                                     Eigen::Vector2d(1.2, 0.8), Eigen::Vector2d(1.6, 0.9)}) {
    char table[64];
    std::snprintf(table, sizeof table,
                  R"({"version": 1, "table": {"size": [%.2f, %.2f]}, "objects": []})", size.x(),
                  size.y());
    const scene::Scene empty = scene::ParseScene(table);
    const arm::MotionExecutor mobile(Mobile(empty), {});
    const arm::MotionExecutor fixed(Fixed(empty), {});
    const scene::Polygon2 base = fixed.robot().BaseFootprint();
    int cells = 0, reach_mobile = 0, reach_fixed = 0, under_base = 0;
    std::vector<std::string> missed;
    const double hx = 0.5 * size.x() - 0.05, hy = 0.5 * size.y() - 0.05;
    for (double x = -hx; x <= hx + 1e-9; x += 0.05) {
      for (double y = -hy; y <= hy + 1e-9; y += 0.05) {
        scene::Scene s = empty;
        scene::Object apple = s.NewObject("013_apple", "013_apple");
        apple.position = {x, y, 0.0};
        s.objects.push_back(apple);
        ++cells;
        if (mobile.CanPick(s, "013_apple")) {
          ++reach_mobile;
        } else {
          char where[48];
          std::snprintf(where, sizeof where, "(%+.2f, %+.2f)", x, y);
          missed.push_back(where);
        }
        const bool blocked = scene::SignedDistance(apple.Footprint(), base) < 0.01;
        under_base += blocked;
        reach_fixed += !blocked && fixed.CanPick(s, "013_apple");
      }
    }
    met = met && reach_mobile == cells;
    char label[32];
    std::snprintf(label, sizeof label, "%.1f x %.1f", size.x(), size.y());
    std::printf("%-14s %6d   %4d (%5.1f %%)            %4d (%5.1f %%, %d under its base)\n", label,
                cells, reach_mobile, 100.0 * reach_mobile / cells, reach_fixed,
                100.0 * reach_fixed / cells, under_base);
    for (std::size_t i = 0; i < missed.size() && i < 8; ++i)
      std::printf("    mobile misses %s\n", missed[i].c_str());
  }
  std::printf("\ntarget (mobile reaches every cell): %s\n", met ? "met" : "NOT met");
  return 0;
}

struct RequestStats {
  std::vector<double> pick_ms, place_ms;
  int attempted = 0, succeeded = 0, skipped = 0, unplaceable = 0, base_moves = 0;
  double driven = 0.0;
  std::vector<std::string> failures;
};

RequestStats Requests(bool mobile, int requests, const std::string& planner) {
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
  // The same scenes for both robots: clear of the fixed mount's base.
  scene_options.robot_base = [](const scene::Table& table) {
    arm::RobotModel robot = arm::RobotModel::Panda();
    robot.set_base_pose(arm::RobotModel::DefaultBasePose(table.size.x()));
    return robot.BaseFootprint();
  };
  RequestStats st;
  constexpr int kPerScene = 10;
  while (st.attempted < requests) {
    scene::Scene scene = random.Scene(scene_options);
    arm::ExecutorOptions options;
    options.planner.planner = planner;
    arm::MotionExecutor executor(mobile ? Mobile(scene) : Fixed(scene), options);
    const arm::RobotModel& robot = executor.robot();
    for (int k = 0; k < kPerScene && st.attempted < requests; ++k) {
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
        ++st.skipped;  // out of reach, or every grasp collides with a neighbour: draw another
        continue;
      }
      const execution::Outcome pick = executor.Pick(trial, id);
      ++st.attempted;
      st.pick_ms.push_back(pick.planning_ms);
      if (!pick.ok()) {
        st.failures.push_back("pick " + id + ": " + pick.reason);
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
        --st.attempted;
        ++st.unplaceable;
        break;
      }
      const execution::Outcome place = executor.Place(trial, target.position(), target.pose.yaw);
      st.place_ms.push_back(place.planning_ms);
      if (!place.ok()) {
        st.failures.push_back("place " + id + ": " + place.reason);
        break;  // the arm still holds it: go on with a fresh scene
      }
      ++st.succeeded;
      scene = trial;
    }
    st.base_moves += executor.base_moves();
    st.driven += executor.driven();
  }
  return st;
}

}  // namespace

int main(int argc, char** argv) {
  int requests = 100;
  std::string planner = "rrtconnect";
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--requests") requests = std::max(1, std::atoi(argv[i + 1]));
    if (std::string(argv[i]) == "--planner") planner = argv[i + 1];
  }
  if (argc > 1 && std::string(argv[1]) == "--reach") return Reach();
  const RequestStats runs[2] = {Requests(true, requests, planner),
                                Requests(false, requests, planner)};
  std::printf("arm_bench: %d requests in 20-object scenes on a 0.90 x 0.60 m table, planner %s\n\n",
              requests, planner.c_str());
  std::printf("%-24s %-26s %-26s %s\n", "", "mobile (drives)", "fixed mount", "target");
  const auto row = [&](const char* name, const std::vector<double> RequestStats::*ms) {
    std::printf("%-24s p50 %6.1f  p95 %6.1f ms   p50 %6.1f  p95 %6.1f ms   p50 <= 50 ms: %s\n",
                name, Percentile(runs[0].*ms, 0.5), Percentile(runs[0].*ms, 0.95),
                Percentile(runs[1].*ms, 0.5), Percentile(runs[1].*ms, 0.95),
                Percentile(runs[0].*ms, 0.5) <= 50.0 ? "met" : "NOT met");
  };
  row("planning per pick", &RequestStats::pick_ms);
  row("planning per place", &RequestStats::place_ms);
  double rate[2];
  for (int r = 0; r < 2; ++r) rate[r] = 100.0 * runs[r].succeeded / std::max(1, runs[r].attempted);
  std::printf("%-24s %5.1f %% of %-3d             %5.1f %% of %-3d             >= 99 %%: %s\n",
              "success", rate[0], runs[0].attempted, rate[1], runs[1].attempted,
              rate[0] >= 99.0 ? "met" : "NOT met");
  std::printf("%-24s %-26d %-26d\n", "not graspable, skipped", runs[0].skipped, runs[1].skipped);
  char moves[64];
  std::snprintf(moves, sizeof moves, "%d (%.1f m)", runs[0].base_moves, runs[0].driven);
  std::printf("%-24s %-26s %-26s\n", "base moves", moves, "0 (fixed)");
  for (int r = 0; r < 2; ++r) {
    for (const std::string& f : runs[r].failures)
      std::printf("  %s failed: %s\n", r == 0 ? "mobile" : "fixed", f.c_str());
  }
  return 0;
}
