#include <placewise/arm/motion_planner.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace placewise::arm {
namespace {

using Valid = std::function<bool(const Eigen::VectorXd&)>;

Eigen::VectorXd Q(std::initializer_list<double> values) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double v : values) q[i++] = v;
  return q;
}

// A point robot in the unit square with a wall x ∈ [0.45, 0.55], y ∈ [0, 0.8]: the way from the
// left to the right goes over the top. `padding` grows the wall (plan padded, check exact).
Valid WallAt(double padding) {
  return [padding](const Eigen::VectorXd& q) {
    return !(q[0] > 0.45 - padding && q[0] < 0.55 + padding && q[1] < 0.8 + padding);
  };
}

const Eigen::VectorXd kLower2 = Q({0, 0});
const Eigen::VectorXd kUpper2 = Q({1, 1});

bool WentOverTheWall(const std::vector<Eigen::VectorXd>& path) {
  for (const Eigen::VectorXd& q : path) {
    if (q[1] > 0.8) return true;
  }
  return false;
}

class PlannerAroundAWall : public testing::TestWithParam<std::string> {};

TEST_P(PlannerAroundAWall, SolvesWithAValidPath) {
  PlannerOptions options;
  options.planner = GetParam();
  options.time_limit_s = 5.0;
  const Eigen::VectorXd start = Q({0.1, 0.1});
  const Eigen::VectorXd goal = Q({0.9, 0.1});
  const JointPath path = PlanJointPath(start, goal, kLower2, kUpper2, WallAt(0.01), options);
  ASSERT_TRUE(path.solved) << path.message;
  EXPECT_TRUE(path.message.empty());
  ASSERT_GE(path.waypoints.size(), 3u);  // the straight line is blocked
  EXPECT_EQ(path.waypoints.front(), start);
  EXPECT_EQ(path.waypoints.back(), goal);
  EXPECT_TRUE(PathValid(path.waypoints, WallAt(0.0), 0.001));
  EXPECT_TRUE(WentOverTheWall(path.waypoints));
  EXPECT_GT(path.planning_ms, 0.0);
  EXPECT_LT(path.planning_ms, 5000.0);
  // Shortcut: not much longer than the shortest way over the wall's padded corners (1.7).
  double length = 0.0;
  for (size_t i = 1; i < path.waypoints.size(); ++i) {
    length += (path.waypoints[i] - path.waypoints[i - 1]).norm();
  }
  EXPECT_LT(length, 3.0);
}

INSTANTIATE_TEST_SUITE_P(MotionPlanner, PlannerAroundAWall,
                         testing::Values("rrtconnect", "prmstar", "bitstar"));

TEST(MotionPlanner, SameSeedSamePath) {
  for (const std::string planner : {"rrtconnect", "bitstar"}) {
    PlannerOptions options;
    options.planner = planner;
    options.time_limit_s = 5.0;
    const Eigen::VectorXd start = Q({0.1, 0.1});
    const Eigen::VectorXd goal = Q({0.9, 0.2});
    const JointPath a = PlanJointPath(start, goal, kLower2, kUpper2, WallAt(0.01), options);
    const JointPath b = PlanJointPath(start, goal, kLower2, kUpper2, WallAt(0.01), options);
    ASSERT_TRUE(a.solved && b.solved) << planner;
    EXPECT_EQ(a.waypoints, b.waypoints) << planner;
  }
}

TEST(MotionPlanner, StraightLineWhenFree) {
  const Eigen::VectorXd start = Q({0.1, 0.1});
  const Eigen::VectorXd goal = Q({0.3, 0.9});
  const JointPath direct = PlanJointPath(start, goal, kLower2, kUpper2, WallAt(0.01));
  ASSERT_TRUE(direct.solved);
  EXPECT_EQ(direct.waypoints, (std::vector<Eigen::VectorXd>{start, goal}));
  // Without the shortcut, a sampling planner still finds (some) path.
  PlannerOptions options;
  options.try_direct = false;
  const JointPath sampled = PlanJointPath(start, goal, kLower2, kUpper2, WallAt(0.01), options);
  ASSERT_TRUE(sampled.solved) << sampled.message;
  EXPECT_TRUE(PathValid(sampled.waypoints, WallAt(0.0), 0.001));
  // Start and goal equal.
  const JointPath still = PlanJointPath(start, start, kLower2, kUpper2, WallAt(0.01));
  ASSERT_TRUE(still.solved);
  EXPECT_EQ(still.waypoints.front(), start);
  EXPECT_EQ(still.waypoints.back(), start);
}

TEST(MotionPlanner, InvalidStartOrGoalIsReported) {
  const JointPath in_wall =
      PlanJointPath(Q({0.5, 0.1}), Q({0.9, 0.1}), kLower2, kUpper2, WallAt(0.0));
  EXPECT_FALSE(in_wall.solved);
  EXPECT_EQ(in_wall.message, "start configuration is in collision or outside the joint limits");
  const JointPath outside =
      PlanJointPath(Q({0.1, 0.1}), Q({1.2, 0.1}), kLower2, kUpper2, WallAt(0.0));
  EXPECT_FALSE(outside.solved);
  EXPECT_EQ(outside.message, "goal configuration is in collision or outside the joint limits");
  const JointPath goal_in_wall =
      PlanJointPath(Q({0.1, 0.1}), Q({0.5, 0.5}), kLower2, kUpper2, WallAt(0.0));
  EXPECT_EQ(goal_in_wall.message, "goal configuration is in collision or outside the joint limits");
  EXPECT_TRUE(goal_in_wall.waypoints.empty());
}

TEST(MotionPlanner, EnclosedGoalTimesOut) {
  // The goal sits inside a closed ring: no path exists.
  const Valid ring = [](const Eigen::VectorXd& q) {
    const double r = (q - Q({0.7, 0.7})).norm();
    return r < 0.1 || r > 0.15;
  };
  PlannerOptions options;
  options.time_limit_s = 0.2;
  for (const std::string planner : {"rrtconnect", "bitstar"}) {
    options.planner = planner;
    const JointPath path =
        PlanJointPath(Q({0.1, 0.1}), Q({0.7, 0.7}), kLower2, kUpper2, ring, options);
    EXPECT_FALSE(path.solved) << planner;
    EXPECT_EQ(path.message, "no collision-free path within 0.2 s") << planner;
    EXPECT_GE(path.planning_ms, 190.0) << planner;
    EXPECT_LT(path.planning_ms, 1000.0) << planner;
  }
  options.planner = "rrtconnect";
  options.time_limit_s = 1.0;
  EXPECT_EQ(PlanJointPath(Q({0.1, 0.1}), Q({0.7, 0.7}), kLower2, kUpper2, ring, options).message,
            "no collision-free path within 1.0 s");
}

TEST(MotionPlanner, BadArgumentsThrow) {
  PlannerOptions options;
  options.planner = "rrtstar";
  try {
    (void)PlanJointPath(Q({0.1, 0.1}), Q({0.9, 0.1}), kLower2, kUpper2, WallAt(0.0), options);
    ADD_FAILURE() << "an unknown planner was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("rrtstar"));
    EXPECT_THAT(e.what(), testing::HasSubstr("rrtconnect"));
    EXPECT_THAT(e.what(), testing::HasSubstr("prmstar"));
    EXPECT_THAT(e.what(), testing::HasSubstr("bitstar"));
  }
  EXPECT_THROW(
      (void)PlanJointPath(Q({0.1, 0.1, 0.0}), Q({0.9, 0.1}), kLower2, kUpper2, WallAt(0.0)),
      std::invalid_argument);
  EXPECT_THROW((void)PlanJointPath(Q({0.1, 0.1}), Q({0.9, 0.1}), kUpper2, kLower2, WallAt(0.0)),
               std::invalid_argument);
  EXPECT_THROW((void)PlanJointPath(Q({0.1, 0.1}), Q({0.9, 0.1}), kLower2, kUpper2, Valid()),
               std::invalid_argument);
  EXPECT_THROW((void)PathValid({Q({0.1, 0.1}), Q({0.2, 0.1})}, WallAt(0.0), 0.0),
               std::invalid_argument);
}

// A planar 3-link arm (links 0.4 m, base at the origin) and a box in front of it: swinging from
// below the box to above it with the arm stretched out hits the box; the planner folds the arm.
Valid PlanarArmClearOfBox(double padding) {
  return [padding](const Eigen::VectorXd& q) {
    Eigen::Vector2d joint = Eigen::Vector2d::Zero();
    double angle = 0.0;
    for (int link = 0; link < 3; ++link) {
      angle += q[link];
      const Eigen::Vector2d tip = joint + 0.4 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      for (int k = 0; k <= 40; ++k) {
        const Eigen::Vector2d p = joint + (tip - joint) * (k / 40.0);
        if (p.x() > 0.5 - padding && p.x() < 0.7 + padding && std::abs(p.y()) < 0.1 + padding) {
          return false;
        }
      }
      joint = tip;
    }
    return true;
  };
}

TEST(MotionPlanner, PlanarArmAroundABox) {
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(3, -M_PI);
  const Eigen::VectorXd upper = Eigen::VectorXd::Constant(3, M_PI);
  const Eigen::VectorXd start = Q({-0.6, 0.0, 0.0});
  const Eigen::VectorXd goal = Q({0.6, 0.0, 0.0});
  ASSERT_FALSE(PathValid({start, goal}, PlanarArmClearOfBox(0.0)));
  for (const std::string planner : {"rrtconnect", "prmstar", "bitstar"}) {
    PlannerOptions options;
    options.planner = planner;
    options.time_limit_s = 5.0;
    options.resolution = 0.002;  // 0.02 rad: link tips move < 3 cm between checks
    const JointPath path =
        PlanJointPath(start, goal, lower, upper, PlanarArmClearOfBox(0.02), options);
    ASSERT_TRUE(path.solved) << planner << ": " << path.message;
    EXPECT_TRUE(PathValid(path.waypoints, PlanarArmClearOfBox(0.0), 0.002)) << planner;
  }
}

TEST(PathValid, ChecksEverySegment) {
  const Valid valid = WallAt(0.0);
  EXPECT_TRUE(PathValid({}, valid));
  EXPECT_TRUE(PathValid({Q({0.1, 0.1})}, valid));
  EXPECT_FALSE(PathValid({Q({0.5, 0.1})}, valid));
  EXPECT_FALSE(PathValid({Q({0.1, 0.1}), Q({0.9, 0.1})}, valid));
  EXPECT_TRUE(PathValid({Q({0.1, 0.1}), Q({0.4, 0.9}), Q({0.6, 0.9}), Q({0.9, 0.1})}, valid));
  // Both ends free, the middle through the wall's top: found at a fine step, missed when the
  // step is longer than the segment.
  const std::vector<Eigen::VectorXd> clipping = {Q({0.3, 0.9}), Q({0.7, 0.7})};
  EXPECT_FALSE(PathValid(clipping, valid, 0.001));
  EXPECT_TRUE(PathValid(clipping, valid, 1.0));
  const Eigen::VectorXd nan = Q({std::nan(""), 0.1});
  EXPECT_FALSE(PathValid({Q({0.1, 0.1}), nan}, [](const Eigen::VectorXd&) { return true; }));
}

// Checks the time parameterisation's invariants from its samples.
void ExpectWithinLimits(const Trajectory& t, const std::vector<Eigen::VectorXd>& waypoints,
                        const Eigen::VectorXd& vmax, const Eigen::VectorXd& amax, double dt) {
  ASSERT_FALSE(t.times.empty());
  ASSERT_EQ(t.positions.size(), t.times.size());
  ASSERT_EQ(t.velocities.size(), t.times.size());
  EXPECT_EQ(t.times.front(), 0.0);
  EXPECT_EQ(t.positions.front(), waypoints.front());
  EXPECT_EQ(t.positions.back(), waypoints.back());
  EXPECT_EQ(t.velocities.front().norm(), 0.0);
  EXPECT_EQ(t.velocities.back().norm(), 0.0);
  for (size_t k = 1; k < t.times.size(); ++k) {
    const double step = t.times[k] - t.times[k - 1];
    ASSERT_GT(step, 0.0) << k;
    EXPECT_LE(step, dt + 1e-12) << k;
    const Eigen::ArrayXd v = (t.positions[k] - t.positions[k - 1]).array().abs() / step;
    const Eigen::ArrayXd a = (t.velocities[k] - t.velocities[k - 1]).array().abs() / step;
    EXPECT_TRUE((v <= vmax.array() * (1 + 1e-9)).all()) << k << ": " << v.transpose();
    EXPECT_TRUE((a <= amax.array() * (1 + 1e-6)).all()) << k << ": " << a.transpose();
    EXPECT_TRUE((t.velocities[k].array().abs() <= vmax.array() * (1 + 1e-9)).all()) << k;
  }
  // Every waypoint is a sample, reached at rest, in order.
  size_t k = 0;
  for (const Eigen::VectorXd& w : waypoints) {
    while (k < t.positions.size() && t.positions[k] != w) ++k;
    ASSERT_LT(k, t.positions.size()) << "waypoint " << w.transpose() << " missing";
    EXPECT_EQ(t.velocities[k].norm(), 0.0);
  }
}

TEST(TimeParameterize, WithinLimitsThroughEveryWaypoint) {
  // A zero-length segment (1 → 2), one joint moving alone (2 → 3), a move too short to reach
  // the cruise speed (3 → 4, a triangular profile).
  const std::vector<Eigen::VectorXd> waypoints = {Q({0.0, 0.0, 0.0}),   Q({1.5, -0.5, 0.2}),
                                                  Q({1.5, -0.5, 0.2}),  Q({1.5, 0.5, 0.2}),
                                                  Q({1.52, 0.5, 0.21}), Q({-1.0, 2.0, -3.0})};
  const Eigen::VectorXd vmax = Q({1.0, 0.5, 2.0});
  const Eigen::VectorXd amax = Q({2.0, 1.0, 4.0});
  const Trajectory t = TimeParameterize(waypoints, vmax, amax, 0.02);
  ExpectWithinLimits(t, waypoints, vmax, amax, 0.02);
  EXPECT_EQ(t.duration(), t.times.back());
  // The samples before the second waypoint lie on the straight segment to it.
  const Eigen::VectorXd d = waypoints[1] - waypoints[0];
  size_t k = 1;
  for (; t.positions[k] != waypoints[1]; ++k) {
    const Eigen::VectorXd& q = t.positions[k];
    EXPECT_LT((q - waypoints[0] - d * (q[0] / d[0])).norm(), 1e-12) << k;
  }
  EXPECT_GT(k, 50u);  // 2 s at 0.02 s
}

TEST(TimeParameterize, TrapezoidAndTriangleDurations) {
  const Eigen::VectorXd vmax = Q({1.0});
  const Eigen::VectorXd amax = Q({2.0});
  // 2 rad at 1 rad/s, 2 rad/s²: 0.5 s up, 1.5 s cruising, 0.5 s down.
  const Trajectory long_move = TimeParameterize({Q({0.0}), Q({2.0})}, vmax, amax, 0.01);
  EXPECT_NEAR(long_move.duration(), 2.5, 1e-12);
  ExpectWithinLimits(long_move, {Q({0.0}), Q({2.0})}, vmax, amax, 0.01);
  double peak = 0.0;
  for (const Eigen::VectorXd& v : long_move.velocities) peak = std::max(peak, v[0]);
  EXPECT_NEAR(peak, 1.0, 1e-12);
  // 0.1 rad never reaches the cruise speed: 2·√(0.1 / 2) s.
  const Trajectory short_move = TimeParameterize({Q({0.3}), Q({0.2})}, vmax, amax, 0.01);
  EXPECT_NEAR(short_move.duration(), 2.0 * std::sqrt(0.05), 1e-12);
  ExpectWithinLimits(short_move, {Q({0.3}), Q({0.2})}, vmax, amax, 0.01);
  // The slowest joint sets the pace, the others follow in proportion.
  const Trajectory two =
      TimeParameterize({Q({0.0, 0.0}), Q({2.0, 0.2})}, Q({1.0, 1.0}), Q({2.0, 2.0}), 0.01);
  EXPECT_NEAR(two.duration(), 2.5, 1e-12);
}

TEST(TimeParameterize, DegenerateInputs) {
  const Eigen::VectorXd vmax = Q({1.0, 1.0});
  const Eigen::VectorXd amax = Q({1.0, 1.0});
  EXPECT_TRUE(TimeParameterize({}, vmax, amax).times.empty());
  const Trajectory still = TimeParameterize({Q({0.1, 0.2}), Q({0.1, 0.2})}, vmax, amax);
  ASSERT_EQ(still.times.size(), 1u);
  EXPECT_EQ(still.duration(), 0.0);
  EXPECT_EQ(still.positions[0], Q({0.1, 0.2}));
  EXPECT_THROW((void)TimeParameterize({Q({0.0, 0.0}), Q({1.0, 0.0})}, Q({1.0, 0.0}), amax),
               std::invalid_argument);
  EXPECT_THROW((void)TimeParameterize({Q({0.0, 0.0}), Q({1.0})}, vmax, amax),
               std::invalid_argument);
  EXPECT_THROW((void)TimeParameterize({Q({0.0, 0.0}), Q({1.0, 0.0})}, vmax, amax, 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace placewise::arm
