// Placement latency for scenes of 5, 20, 100 and 500 objects, side by side in one run with the
// baseline exhaustive grid search (1 cm over (x, y), 8 yaws) on the same problems, with the same
// objective and checks. Prints p50 / p95 for both, the speed-up, how often our answer's
// objective is equal or lower than the grid's, and the share of answers verified independently.
// "speed-up" is the grid's p50 over ours; "median x" the median of the per-request ratios (the
// two run one after the other on each request, so drifts of the machine's speed cancel).
//
//   build/bench/placement_bench [--requests N] [--grid-requests M] [--sizes 5,20,100,500]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <placewise/constraints/placement_problem.h>
#include <placewise/scene/polygon.h>
#include <placewise/solver/placement_solver.h>
#include "tests/support/random_scenes.h"
#include "tests/support/stats.h"

namespace {

using placewise::testing::Percentile;

using placewise::constraints::ConstraintSet;
using placewise::constraints::PlacementProblem;
using placewise::solver::GridSearch;
using placewise::solver::PlacementResult;
using placewise::solver::PlacementSolver;

// The answer checked against the scene directly: every required constraint by a fresh problem,
// the table, and 1 cm from every object in its height band.
bool IndependentlyVerified(const placewise::scene::Scene& scene, const ConstraintSet& set,
                           const PlacementResult& r) {
  const PlacementProblem fresh(scene, set);
  if (!fresh.Verify(r.pose).feasible) return false;
  const placewise::scene::Object& object = fresh.object();
  const auto footprint =
      placewise::scene::Transformed(object.model->footprint, r.pose.x, r.pose.y, r.pose.yaw);
  if (scene.table.InsideMargin(footprint) < 0.0) return false;
  const double low = r.verification.z;
  const double high = low + object.height();
  for (const placewise::scene::Object& other : scene.objects) {
    if (other.id == object.id || other.id == fresh.support()) continue;
    if (!(other.position.z() < high - 0.002 && low < other.top() - 0.002)) continue;
    if (placewise::scene::SignedDistance(footprint, other.Footprint()) < fresh.options().clearance)
      return false;
  }
  return true;
}

std::vector<int> ParseSizes(const char* text) {
  std::vector<int> out;
  for (const char* p = text; *p;) {
    out.push_back(std::atoi(p));
    while (*p && *p != ',') ++p;
    if (*p == ',') ++p;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int requests = 200;
  int grid_requests = 40;
  bool show_worse = false;
  std::vector<int> sizes = {5, 20, 100, 500};
  PlacementSolver::Options options;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--show-worse")) show_worse = true;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--requests")) requests = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--grid-requests")) grid_requests = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--sizes")) sizes = ParseSizes(argv[i + 1]);
    // Solver settings, to see what each stage buys.
    if (!std::strcmp(argv[i], "--global")) options.global_evaluations = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--refine")) options.refine_candidates = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--iterations")) options.ceres_iterations = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--visits")) options.free_space_visits = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--cells")) options.free_space_cells = std::atoi(argv[i + 1]);
  }
  const PlacementSolver solver(options);
  std::printf(
      "solver: %d free-space visits, %d global evaluations, %d candidates refined, %d Ceres "
      "iterations\n",
      options.free_space_visits, options.global_evaluations, options.refine_candidates,
      options.ceres_iterations);
  std::printf(
      "placement latency: placewise vs exhaustive grid (1 cm x 8 yaws), same objective and "
      "checks\n");
  std::printf("%7s %7s %9s %9s %9s %9s %9s %9s %10s %9s %9s %9s %9s\n", "objects", "placed",
              "p50 ms", "p95 ms", "grid p50", "grid p95", "speed-up", "median x", "<= grid",
              "verified", "refused", "ref p50", "fallback");
  for (int size : sizes) {
    placewise::testing::RandomScenes generator(1000u + static_cast<unsigned>(size));
    placewise::testing::RandomSceneOptions scenes;
    scenes.min_objects = size;
    scenes.max_objects = size;
    // The 0.9 x 0.6 m table holds about 20 objects; larger scenes get proportionally larger tables.
    scenes.area_per_object = 0.027;
    scenes.min_table = {0.9, 0.6};
    scenes.stack_fraction = 0.1;
    std::vector<double> ours_ms;     // placed answers
    std::vector<double> refused_ms;  // refusals after search
    std::vector<double> grid_ms;
    std::vector<double> ratios;  // grid time / our time, per request both answered
    int fallbacks = 0;
    double seed_ms = 0.0;
    double global_ms = 0.0;
    double refine_ms = 0.0;
    int placed = 0;
    int verified = 0;
    int compared = 0;
    int not_worse = 0;
    int grid_only = 0;          // the grid placed what we refused
    double worst_excess = 0.0;  // largest relative excess of our objective over the grid's
    placewise::scene::Scene scene = generator.Scene(scenes);
    for (int i = 0; i < requests; ++i) {
      if (i % 20 == 0 && i > 0) scene = generator.Scene(scenes);
      const ConstraintSet set = generator.Request(scene);
      const PlacementProblem problem(scene, set);
      if (problem.infeasibility()) continue;  // refused before any search: nothing to time
      const auto start = std::chrono::steady_clock::now();
      const PlacementResult ours = solver.Solve(problem);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      (ours.placed() ? ours_ms : refused_ms).push_back(ms);
      if (ours.stats.fallback) ++fallbacks;
      if (ours.placed()) {
        ++placed;
        seed_ms += ours.stats.seed_ms;
        global_ms += ours.stats.global_ms;
        refine_ms += ours.stats.refine_ms;
        if (IndependentlyVerified(scene, set, ours)) ++verified;
      }
      if (static_cast<int>(grid_ms.size()) < grid_requests) {
        const auto grid_start = std::chrono::steady_clock::now();
        const PlacementResult grid = GridSearch(problem, {0.01, 8});
        grid_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - grid_start)
                .count());
        if (grid.placed() && ours.placed()) {
          ++compared;
          ratios.push_back(grid_ms.back() / ms);
          if (ours.verification.objective <= grid.verification.objective + 1e-12) {
            ++not_worse;
          } else {
            worst_excess = std::max(
                worst_excess, ours.verification.objective / grid.verification.objective - 1.0);
          }
          if (ours.verification.objective > grid.verification.objective + 1e-12 && show_worse) {
            std::printf(
                "worse: ours %.6g at (%.3f, %.3f, %.3f) [%s], grid %.6g at (%.3f, %.3f, %.3f)\n%s",
                ours.verification.objective, ours.pose.x, ours.pose.y, ours.pose.yaw,
                ours.stats.fallback ? "fallback" : "fast", grid.verification.objective, grid.pose.x,
                grid.pose.y, grid.pose.yaw,
                placewise::constraints::WriteConstraintSet(set).c_str());
          }
        }
        if (grid.placed() && !ours.placed()) ++grid_only;
      }
    }
    const double p50 = Percentile(ours_ms, 0.5);
    const double grid_p50 = Percentile(grid_ms, 0.5);
    std::printf("%7d %7d %9.3f %9.3f %9.1f %9.1f %8.0fx %8.0fx %5d/%-4d %8.1f%% %9zu %9.2f %9d\n",
                size, placed, p50, Percentile(ours_ms, 0.95), grid_p50, Percentile(grid_ms, 0.95),
                grid_p50 / p50, Percentile(ratios, 0.5), not_worse, compared,
                placed ? 100.0 * verified / placed : 100.0, refused_ms.size(),
                Percentile(refused_ms, 0.5), fallbacks);
    if (placed > 0) {
      std::printf(
          "        mean per placed answer: seeds and free space %.3f ms, NLopt %.3f ms, Ceres and "
          "checks %.3f ms\n",
          seed_ms / placed, global_ms / placed, refine_ms / placed);
    }
    if (not_worse < compared) {
      std::printf("        where the grid's objective is lower, ours is at most %.2f %% higher\n",
                  100.0 * worst_excess);
    }
    if (grid_only > 0)
      std::printf("        the grid placed %d request(s) that placewise refused\n", grid_only);
    std::fflush(stdout);
  }
  std::printf(
      "targets: p50 <= 1 ms at 20 objects, <= 10 ms at 500; >= 20x faster than the grid at equal "
      "or lower "
      "objective; 100%% of answers verified\n");
  return 0;
}
