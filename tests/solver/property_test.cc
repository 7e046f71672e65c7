// 1 000 random scenes and requests: every answer satisfies all its constraints and hard rules as
// the predicates (and an independent collision check) judge them, and every refusal found by
// search is confirmed by an exhaustive 5 mm grid search finding nothing either.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include <placewise/constraints/placement_problem.h>
#include <placewise/scene/scene_io.h>
#include <placewise/solver/placement_solver.h>
#include "tests/solver/solver_test_util.h"
#include "tests/support/random_scenes.h"

namespace placewise::solver {
namespace {

using constraints::ConstraintSet;

void RunShard(unsigned seed, int count) {
  placewise::testing::RandomScenes generator(seed);
  const PlacementSolver solver;
  int placed = 0;
  int refused_by_search = 0;
  int refused_statically = 0;
  for (int i = 0; i < count; ++i) {
    const scene::Scene scene = generator.Scene();
    ASSERT_NO_THROW(scene::ValidateScene(scene));
    const ConstraintSet set = generator.Request(scene);
    SCOPED_TRACE("case " + std::to_string(i) + " of seed " + std::to_string(seed) + "\n" +
                 scene::WriteScene(scene) + constraints::WriteConstraintSet(set));
    const constraints::PlacementProblem problem(scene, set);
    const PlacementResult result = solver.Solve(problem);
    if (result.placed()) {
      ++placed;
      placewise::testing::ExpectValidPlacement(scene, set, result);
    } else if (problem.infeasibility()) {
      ++refused_statically;
      EXPECT_FALSE(result.message.empty());
    } else {
      ++refused_by_search;
      EXPECT_FALSE(result.message.empty());
      const PlacementResult grid = GridSearch(problem, {0.005, 8});
      EXPECT_FALSE(grid.placed()) << "the solver refused (" << result.message
                                  << ") but the grid found (" << grid.pose.x << ", " << grid.pose.y
                                  << ", " << grid.pose.yaw << ")";
    }
  }
  // The generator exercises both outcomes.
  EXPECT_GT(placed, count / 3);
  EXPECT_GT(refused_by_search + refused_statically, count / 50);
  std::printf(
      "seed %u: %d placed, %d refused by search (confirmed by grid), %d refused before search\n",
      seed, placed, refused_by_search, refused_statically);
}

TEST(PlacementProperty, RandomScenesShard1) { RunShard(1, 250); }
TEST(PlacementProperty, RandomScenesShard2) { RunShard(2, 250); }
TEST(PlacementProperty, RandomScenesShard3) { RunShard(3, 250); }
TEST(PlacementProperty, RandomScenesShard4) { RunShard(4, 250); }

}  // namespace
}  // namespace placewise::solver
