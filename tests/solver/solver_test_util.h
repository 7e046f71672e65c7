// Independent checks of a placement, written against the scene's geometry directly (not the
// solver's own verification) so a solver bug cannot hide behind itself.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include <placewise/constraints/placement_problem.h>
#include <placewise/scene/polygon.h>
#include <placewise/scene/scene.h>
#include <placewise/solver/placement_solver.h>

namespace placewise::testing {

// Least gap from the object at the result's pose to every object of the scene it could touch
// (same height band, not itself, not its support). +inf when there is none.
inline double IndependentClearance(const scene::Scene& scene,
                                   const constraints::PlacementProblem& problem,
                                   const solver::PlacementResult& result,
                                   std::string* nearest = nullptr) {
  const scene::Object& object = problem.object();
  const scene::Polygon2 footprint =
      scene::Transformed(object.model->footprint, result.pose.x, result.pose.y, result.pose.yaw);
  const double low = result.verification.z;
  const double high = low + object.height();
  double least = std::numeric_limits<double>::infinity();
  for (const scene::Object& other : scene.objects) {
    if (other.id == object.id || other.id == problem.support()) continue;
    if (!(other.position.z() < high - scene::kHeightTolerance &&
          low < other.top() - scene::kHeightTolerance))
      continue;
    const double gap = scene::SignedDistance(footprint, other.Footprint());
    if (gap < least) {
      least = gap;
      if (nearest) *nearest = other.id;
    }
  }
  return least;
}

// The answer holds every required constraint, stays on the table, keeps 1 cm from everything.
inline void ExpectValidPlacement(const scene::Scene& scene, const constraints::ConstraintSet& set,
                                 const solver::PlacementResult& result) {
  ASSERT_TRUE(result.placed()) << result.message;
  const constraints::PlacementProblem problem(scene, set);
  const constraints::Verification v = problem.Verify(result.pose);
  for (const constraints::ConstraintCheck& check : v.constraints) {
    if (check.constraint.required) {
      EXPECT_TRUE(check.holds) << check.description << " margin " << check.margin;
    }
  }
  EXPECT_TRUE(v.feasible);
  const scene::Polygon2 footprint = scene::Transformed(
      problem.object().model->footprint, result.pose.x, result.pose.y, result.pose.yaw);
  EXPECT_GE(scene.table.InsideMargin(footprint), 0.0);
  std::string nearest;
  EXPECT_GE(IndependentClearance(scene, problem, result, &nearest),
            problem.options().clearance - 1e-12)
      << "too close to " << nearest;
}

}  // namespace placewise::testing
