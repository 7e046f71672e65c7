// Each relation's predicate on positive and negative cases computed by hand, and the agreement
// of predicate and cost: zero cost where the predicate holds with margin, gradients equal to
// numerical ones.
#include <placewise/constraints/relations.h>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <placewise/constraints/placement_problem.h>
#include <placewise/scene/scene_io.h>

namespace placewise::constraints {
namespace {

// A 2 m table, a 0.2 m base block at the origin, a second block at (0.6, 0), a bowl, and a held
// 0.1 m cube to place: margins can be worked out by hand.
scene::Scene BlockScene() {
  return scene::ParseScene(R"({"version": 1, "table": {"size": [2.0, 2.0]},
    "objects": [
      {"id": "base", "class": "custom", "shape": {"box": [0.2, 0.2, 0.05]}, "position": [0, 0, 0]},
      {"id": "base2", "class": "custom", "shape": {"box": [0.2, 0.2, 0.05]}, "position": [0.6, 0, 0]},
      {"id": "turned", "class": "custom", "shape": {"box": [0.2, 0.2, 0.05]}, "position": [-0.6, -0.6, 0], "yaw": 1.5707963267948966},
      {"id": "024_bowl", "position": [0.5, 0.5, 0]}],
    "held": {"id": "cube", "class": "custom", "shape": {"box": [0.1, 0.1, 0.1]}}})");
}

double Margin(const Constraint& c, double x, double y, double yaw = 0.0,
              const std::string& object = "cube") {
  const scene::Scene scene = BlockScene();
  ConstraintSet set;
  set.object = object;
  set.constraints = {c};
  const PlacementProblem problem(scene, set);
  return problem.Verify({x, y, yaw}).constraints.at(0).margin;
}

TEST(Relations, DirectionalInTheRobotFrame) {
  // Cube centred 0.2 m to the left (+y): gap 0.05, on the axis.
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kLeftOf, {"base"}), 0.0, 0.2), 0.05, 1e-6);
  EXPECT_LT(Margin(Constraint::Relative(Relation::kLeftOf, {"base"}), 0.0, -0.2), 0.0);
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kRightOf, {"base"}), 0.0, -0.2), 0.05, 1e-6);
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kBehind, {"base"}), 0.2, 0.0), 0.05, 1e-6);
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kInFrontOf, {"base"}), -0.2, 0.0), 0.05, 1e-6);
  EXPECT_LT(Margin(Constraint::Relative(Relation::kInFrontOf, {"base"}), 0.2, 0.0), 0.0);
  // Too far: gap 0.30 > 0.25.
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kLeftOf, {"base"}), 0.0, 0.45), -0.05, 1e-6);
  // Overlapping by 0.05: not disjoint.
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kLeftOf, {"base"}), 0.0, 0.1), -0.05, 1e-6);
  // 0.2 along x, 0.05 along y: behind, not left of (more than 45° off the +y axis).
  EXPECT_GT(Margin(Constraint::Relative(Relation::kBehind, {"base"}), 0.2, 0.05), 0.0);
  EXPECT_LT(Margin(Constraint::Relative(Relation::kLeftOf, {"base"}), 0.2, 0.05), 0.0);
  // Exactly on the 45° diagonal the angle margin is zero.
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kLeftOf, {"base"}), 0.3, 0.3), 0.0, 1e-6);
}

TEST(Relations, DirectionalInTheUserAndObjectFrames) {
  // The user faces the robot across the table: their left is −y.
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kLeftOf, {"base"}, Frame::kUser), 0.0, -0.2),
              0.05, 1e-6);
  EXPECT_LT(Margin(Constraint::Relative(Relation::kLeftOf, {"base"}, Frame::kUser), 0.0, 0.2), 0.0);
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kInFrontOf, {"base"}, Frame::kUser), 0.2, 0.0),
              0.05, 1e-6);
  // "turned" has yaw π/2: its own left (+y turned by π/2) is −x.
  EXPECT_NEAR(
      Margin(Constraint::Relative(Relation::kLeftOf, {"turned"}, Frame::kObject), -0.8, -0.6), 0.05,
      1e-6);
  EXPECT_LT(Margin(Constraint::Relative(Relation::kLeftOf, {"turned"}, Frame::kObject), -0.6, -0.4),
            0.0);
}

TEST(Relations, NextToNearFarFrom) {
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kNextTo, {"base"}), 0.2, 0.0), 0.05, 1e-6);
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kNextTo, {"base"}), 0.3, 0.0), -0.05, 1e-6);
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kNear, {"base"}), 0.0, -0.3), 0.05, 1e-6);
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kNear, {"base"}), 0.0, -0.4), -0.05, 1e-6);
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kFarFrom, {"base"}), -0.55, 0.0), 0.05, 1e-6);
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kFarFrom, {"base"}), -0.45, 0.0), -0.05, 1e-6);
  // A group counts as the hull of its members: between base and base2 the cube is inside it.
  EXPECT_LT(Margin(Constraint::Relative(Relation::kNear, {"base", "base2"}), 0.3, 0.0), 0.0);
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kNear, {"base", "base2"}), 0.3, 0.3), 0.05,
              1e-6);
}

TEST(Relations, OnTopOfAndInside) {
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kOnTopOf, {"base"}), 0.05, 0.05), 0.05, 1e-6);
  EXPECT_NEAR(Margin(Constraint::Relative(Relation::kOnTopOf, {"base"}), 0.15, 0.0), -0.05, 1e-6);
  // The bowl's opening is 0.15 m across, centred on the bowl.
  EXPECT_NEAR(
      Margin(Constraint::Relative(Relation::kInside, {"024_bowl"}), 0.5, 0.5, 0.0, "013_apple"),
      0.075, 0.002);
  EXPECT_LT(
      Margin(Constraint::Relative(Relation::kInside, {"024_bowl"}), 0.6, 0.5, 0.0, "013_apple"),
      0.0);
}

TEST(Relations, BetweenAndRegions) {
  const Constraint between = Constraint::Relative(Relation::kBetween, {"base", "base2"});
  EXPECT_NEAR(Margin(between, 0.3, 0.0), 0.10, 1e-6);    // limited by the 0.10 m offset band
  EXPECT_NEAR(Margin(between, 0.3, 0.12), -0.02, 1e-6);  // 0.12 off the segment
  EXPECT_LT(Margin(between, 0.12, 0.3), 0.0);
  // Regions are thirds of the table: the centre is |x|, |y| ≤ 1/3 m on a 2 m table.
  EXPECT_NEAR(Margin(Constraint::InRegion(Region::kCenter), 0.2, 0.2), 1.0 / 3 - 0.2, 1e-6);
  EXPECT_LT(Margin(Constraint::InRegion(Region::kCenter), 0.5, 0.0), 0.0);
  EXPECT_GT(Margin(Constraint::InRegion(Region::kLeftSide), 0.0, 0.5), 0.0);
  EXPECT_LT(Margin(Constraint::InRegion(Region::kLeftSide, Frame::kUser), 0.0, 0.5), 0.0);
  EXPECT_GT(Margin(Constraint::InRegion(Region::kLeftSide, Frame::kUser), 0.0, -0.5), 0.0);
  EXPECT_GT(Margin(Constraint::InRegion(Region::kBackSide), 0.5, 0.0), 0.0);
  EXPECT_GT(Margin(Constraint::InRegion(Region::kFrontSide), -0.5, 0.0), 0.0);
  EXPECT_GT(Margin(Constraint::InRegion(Region::kAnywhere), 0.9, -0.9), 0.0);
}

TEST(Relations, AtAPointAndNegations) {
  // Within 0.05 m of (0.3, 0.3): the cube's centroid 0.03 m from it holds by 0.02.
  EXPECT_NEAR(Margin(Constraint::At({0.3, 0.3}, 0.05), 0.33, 0.3), 0.02, 1e-6);
  EXPECT_NEAR(Margin(Constraint::At({0.3, 0.3}, 0.05), 0.3, 0.4), -0.05, 1e-6);
  // A negated relation holds where the relation does not, by minus its least margin.
  const Constraint left = Constraint::Relative(Relation::kLeftOf, {"base"});
  EXPECT_NEAR(Margin(left.Not(), 0.0, 0.2), -0.05, 1e-6);
  EXPECT_NEAR(Margin(left.Not(), 0.0, -0.2), -Margin(left, 0.0, -0.2), 1e-6);
  EXPECT_GT(Margin(left.Not(), 0.0, -0.2), 0.0);
  // Not inside the bowl: true beside it, false in its middle.
  const Constraint inside = Constraint::Relative(Relation::kInside, {"024_bowl"});
  EXPECT_LT(Margin(inside.Not(), 0.5, 0.5, 0.0, "013_apple"), 0.0);
  EXPECT_GT(Margin(inside.Not(), 0.8, 0.5, 0.0, "013_apple"), 0.0);
  // Not on the base does not make the base a support of the cube.
  ConstraintSet set;
  set.object = "cube";
  set.constraints = {Constraint::Relative(Relation::kOnTopOf, {"base"}).Not()};
  const scene::Scene scene = BlockScene();
  const PlacementProblem problem(scene, set);
  EXPECT_EQ(problem.support(), "table");
  EXPECT_DOUBLE_EQ(problem.z(), 0.0);
}

// Every relation, in one problem each, for the cost tests below.
std::vector<ConstraintSet> OneOfEach() {
  std::vector<ConstraintSet> out;
  auto add = [&](Constraint c, const std::string& object = "cube") {
    ConstraintSet set;
    set.object = object;
    set.constraints = {std::move(c)};
    out.push_back(set);
  };
  add(Constraint::Relative(Relation::kLeftOf, {"base"}));
  add(Constraint::Relative(Relation::kRightOf, {"base"}, Frame::kUser));
  add(Constraint::Relative(Relation::kInFrontOf, {"turned"}, Frame::kObject));
  add(Constraint::Relative(Relation::kBehind, {"base", "base2"}));
  add(Constraint::Relative(Relation::kNextTo, {"base"}));
  add(Constraint::Relative(Relation::kNear, {"base2"}));
  add(Constraint::Relative(Relation::kFarFrom, {"base"}));
  add(Constraint::Relative(Relation::kOnTopOf, {"base"}));
  add(Constraint::Relative(Relation::kInside, {"024_bowl"}), "013_apple");
  add(Constraint::Relative(Relation::kBetween, {"base", "base2"}));
  add(Constraint::InRegion(Region::kCenter));
  add(Constraint::InRegion(Region::kRightSide, Frame::kUser));
  add(Constraint::At({0.3, -0.2}, 0.04));
  add(Constraint::Relative(Relation::kNextTo, {"base"}).Not());
  add(Constraint::Relative(Relation::kBetween, {"base", "base2"}).Not());
  return out;
}

TEST(Relations, CostIsZeroWhereThePredicateHoldsWithMargin) {
  const scene::Scene scene = BlockScene();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-0.9, 0.9);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  int held_with_margin = 0;
  int violated = 0;
  for (const ConstraintSet& set : OneOfEach()) {
    const PlacementProblem problem(scene, set);
    const CompiledConstraint& compiled = problem.constraints().front();
    const double delta = problem.options().weights.cost_margin;
    for (int sample = 0; sample < 400; ++sample) {
      const double x = coordinate(rng);
      const double y = coordinate(rng);
      const double yaw = angle(rng);
      const MovingT<double> moving = PlaceFootprint(problem.object().model->footprint,
                                                    problem.object().model->centroid, x, y, yaw);
      double margins[kMaxMargins];
      const int n = RelationMargins(compiled, moving, margins);
      std::vector<double> residuals(problem.ResidualCount(0));
      problem.Residuals(x, y, yaw, {}, residuals.data());
      const double margin = *std::min_element(margins, margins + n);
      ASSERT_EQ(problem.Verify({x, y, yaw}).constraints[0].margin, margin);
      double violation = 0.0;
      for (int i = 0; i < n; ++i) violation += residuals[i] * residuals[i];
      if (margin >= delta) {
        ++held_with_margin;
        EXPECT_EQ(violation, 0.0) << RelationName(set.constraints[0].relation) << " at " << x
                                  << ", " << y;
      } else if (margin < 0.0) {
        ++violated;
        EXPECT_GT(violation, 0.0) << RelationName(set.constraints[0].relation) << " at " << x
                                  << ", " << y;
      }
    }
  }
  // Both branches were exercised.
  EXPECT_GT(held_with_margin, 100);
  EXPECT_GT(violated, 100);
}

TEST(Relations, PenaltyVanishesExactlyForPosesThatHoldWithMargin) {
  const scene::Scene scene = BlockScene();
  ConstraintSet set;
  set.object = "cube";
  set.constraints = {Constraint::Relative(Relation::kLeftOf, {"base"})};
  const PlacementProblem problem(scene, set);
  const Pose2 good{0.0, 0.22, 0.0};
  ASSERT_TRUE(problem.Verify(good).feasible);
  EXPECT_DOUBLE_EQ(problem.Penalized(good), problem.Objective(good));
  EXPECT_EQ(problem.Violation(good), 0.0);
  const Pose2 bad{0.0, 0.12, 0.0};  // overlaps base by 0.03
  EXPECT_GT(problem.Penalized(bad), problem.Objective(bad) + 1.0);
  EXPECT_NEAR(problem.Violation(bad), 0.03 + problem.options().clearance, 1e-6);
}

TEST(Relations, ResidualGradientsMatchNumericalOnes) {
  using Jet = ceres::Jet<double, 3>;
  const scene::Scene scene = BlockScene();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(-0.9, 0.9);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  int compared = 0;
  int kinks = 0;
  for (const ConstraintSet& set : OneOfEach()) {
    const PlacementProblem problem(scene, set);
    for (int sample = 0; sample < 60; ++sample) {
      const double p[3] = {coordinate(rng), coordinate(rng), angle(rng)};
      const std::vector<int> active = problem.ObstaclesNear(scene::Point2(p[0], p[1]), 0.5);
      const int count = problem.ResidualCount(static_cast<int>(active.size()));
      std::vector<Jet> jets(count);
      problem.Residuals(Jet(p[0], 0), Jet(p[1], 1), Jet(p[2], 2), active, jets.data());
      auto evaluate = [&](int axis, double step) {
        double q[3] = {p[0], p[1], p[2]};
        q[axis] += step;
        std::vector<double> r(count);
        problem.Residuals(q[0], q[1], q[2], active, r.data());
        return r;
      };
      constexpr double h = 1e-6;
      for (int axis = 0; axis < 3; ++axis) {
        const std::vector<double> plus = evaluate(axis, h);
        const std::vector<double> minus = evaluate(axis, -h);
        const std::vector<double> center = evaluate(axis, 0.0);
        for (int i = 0; i < count; ++i) {
          const double forward = (plus[i] - center[i]) / h;
          const double backward = (center[i] - minus[i]) / h;
          // At a kink (hinge, change of closest feature) one-sided slopes differ: skip it.
          if (std::abs(forward - backward) > 1e-3 * (1.0 + std::abs(forward))) {
            ++kinks;
            continue;
          }
          ++compared;
          const double numeric = 0.5 * (forward + backward);
          ASSERT_NEAR(jets[i].v[axis], numeric, 1e-4 * (1.0 + std::abs(numeric)))
              << RelationName(set.constraints[0].relation) << " residual " << i << " axis " << axis;
        }
      }
    }
  }
  EXPECT_GT(compared, 5000);
  EXPECT_LT(kinks, compared / 50);
}

}  // namespace
}  // namespace placewise::constraints
