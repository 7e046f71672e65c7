#include <placewise/arm/kinematics.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>

#include <placewise/arm/robot_model.h>

namespace placewise::arm {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::VectorXd RandomConfiguration(const RobotModel& robot, std::mt19937& random) {
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    q[i] = std::uniform_real_distribution<double>(robot.lower()[i], robot.upper()[i])(random);
  }
  return q;
}

// A TCP pose pointing straight down (z = -table z) at `position`, fingers opening along the
// table's y: the top-down grasp.
Eigen::Isometry3d TopDown(const Eigen::Vector3d& position, double yaw = 0.0) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = position;
  return pose;
}

TEST(PoseErrors, PositionAndAngle) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() = Eigen::Vector3d(0.3, 0.4, 0.0);
  b.rotate(Eigen::AngleAxisd(0.25, Eigen::Vector3d(1, 1, 0).normalized()));
  EXPECT_NEAR(PositionError(a, b), 0.5, 1e-12);
  EXPECT_NEAR(AngleError(a, b), 0.25, 1e-12);
  EXPECT_NEAR(AngleError(b, a), 0.25, 1e-12);
  EXPECT_NEAR(AngleError(TopDown({0, 0, 0}), TopDown({0, 0, 0}, kPi)), kPi, 1e-9);
}

// The acceptance test: 1000 random reachable poses (FK of uniform samples inside the
// limits), each solved from home with the default options.
TEST(IkSolver, RoundTripsOnRandomReachablePoses) {
  const RobotModel robot = RobotModel::Panda();
  const IkSolver ik(robot);
  std::mt19937 random(2024);
  constexpr int kPoses = 1000;
  int solved = 0;
  double worst_position = 0.0;
  double worst_angle = 0.0;
  const auto begin = std::chrono::steady_clock::now();
  for (int k = 0; k < kPoses; ++k) {
    const Eigen::VectorXd truth = RandomConfiguration(robot, random);
    const Eigen::Isometry3d target = robot.ToolPose(truth);
    const std::vector<Eigen::VectorXd> solutions = ik.Solve(target, robot.home());
    if (solutions.empty()) continue;
    ++solved;
    for (const Eigen::VectorXd& q : solutions) {
      ASSERT_TRUE(robot.WithinLimits(q)) << q.transpose();
      const Eigen::Isometry3d reached = robot.ToolPose(q);
      worst_position = std::max(worst_position, PositionError(reached, target));
      worst_angle = std::max(worst_angle, AngleError(reached, target));
    }
  }
  const double ms_per_solve =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count() /
      kPoses;
  std::cout << "IK: " << solved << "/" << kPoses << " solved, worst error " << worst_position * 1e3
            << " mm / " << worst_angle << " rad, " << ms_per_solve << " ms per solve\n";
  RecordProperty("ik_solved", solved);
  RecordProperty("ik_ms_per_solve", std::to_string(ms_per_solve));
  EXPECT_GE(solved, 990);
  EXPECT_LT(worst_position, 1e-3);
  EXPECT_LT(worst_angle, 0.01);
}

TEST(IkSolver, NearestSolutionFirst) {
  const RobotModel robot = RobotModel::Panda();
  const IkSolver ik(robot);
  std::mt19937 random(77);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd truth = RandomConfiguration(robot, random);
    const Eigen::Isometry3d target = robot.ToolPose(truth);
    // Start a little off the configuration that produced the target: the answer should be that
    // configuration's branch, not a far-away one.
    Eigen::VectorXd current = truth;
    for (int i = 0; i < robot.dof(); ++i) {
      current[i] =
          std::clamp(current[i] + 0.02 * ((i % 2) ? 1 : -1), robot.lower()[i], robot.upper()[i]);
    }
    const std::vector<Eigen::VectorXd> solutions = ik.Solve(target, current);
    ASSERT_FALSE(solutions.empty());
    EXPECT_LT((solutions.front() - truth).norm(), 0.2) << "pose " << k;
    for (size_t i = 1; i < solutions.size(); ++i) {
      EXPECT_LE((solutions[i - 1] - current).norm(), (solutions[i] - current).norm());
      for (size_t j = 0; j < i; ++j) EXPECT_GT((solutions[i] - solutions[j]).norm(), 1e-3);
    }
  }
}

TEST(IkSolver, SeveralDistinctSolutionsUpToTheLimit) {
  const RobotModel robot = RobotModel::Panda();
  IkOptions options;
  options.max_solutions = 3;
  const IkSolver ik(robot, options);
  const std::vector<Eigen::VectorXd> solutions = ik.Solve(TopDown({0.0, 0.1, 0.1}), robot.home());
  ASSERT_EQ(solutions.size(), 3u);  // a 7-joint arm has a family of them
  for (const Eigen::VectorXd& q : solutions) {
    EXPECT_LT(PositionError(robot.ToolPose(q), TopDown({0.0, 0.1, 0.1})),
              options.position_tolerance * 1.001);
  }
}

TEST(IkSolver, Deterministic) {
  const RobotModel robot = RobotModel::Panda();
  const IkSolver ik(robot);
  const Eigen::Isometry3d target = TopDown({-0.1, -0.2, 0.05}, 0.3);
  const std::vector<Eigen::VectorXd> a = ik.Solve(target, robot.home());
  const std::vector<Eigen::VectorXd> b = ik.Solve(target, robot.home());
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
  // Another seed of the restarts may find other members of the family, never worse ones.
  IkOptions options;
  options.seed = 99;
  const std::vector<Eigen::VectorXd> c = IkSolver(robot, options).Solve(target, robot.home());
  ASSERT_FALSE(c.empty());
  EXPECT_LT(PositionError(robot.ToolPose(c[0]), target), 1e-3);
}

TEST(IkSolver, UnreachableTargetHasNoSolution) {
  const RobotModel robot = RobotModel::Panda();
  const IkSolver ik(robot);
  EXPECT_TRUE(ik.Solve(TopDown({1.5, 0.0, 0.1}), robot.home()).empty());
  EXPECT_FALSE(ik.SolveLocal(TopDown({1.5, 0.0, 0.1}), robot.home()).has_value());
}

TEST(IkSolver, SolveLocalStaysNearTheSeed) {
  const RobotModel robot = RobotModel::Panda();
  const IkSolver ik(robot);
  Eigen::Isometry3d target = robot.ToolPose(robot.home());
  target.translation() += Eigen::Vector3d(0.02, -0.01, -0.03);
  const std::optional<Eigen::VectorXd> q = ik.SolveLocal(target, robot.home());
  ASSERT_TRUE(q.has_value());
  EXPECT_LT((*q - robot.home()).cwiseAbs().maxCoeff(), 0.2);
  EXPECT_LT(PositionError(robot.ToolPose(*q), target), 1e-3);
}

TEST(IkSolver, TopDownGraspsReachTheTableBeyondTheBase) {
  // Default mounting on the -x edge of a 0.9 x 0.6 table (base at x = -0.40): top-down grasps
  // from just beyond the base to the far third, low and high; the far edge is reached with
  // tilted grasps (arm_bench --reach).
  const RobotModel robot = RobotModel::Panda();
  IkOptions options;
  options.max_solutions = 1;
  const IkSolver ik(robot, options);
  for (double x = -0.25; x <= 0.25 + 1e-9; x += 0.1) {
    for (double y = -0.25; y <= 0.25 + 1e-9; y += 0.125) {
      for (const double z : {0.02, 0.15}) {
        EXPECT_FALSE(ik.Solve(TopDown({x, y, z}), robot.home()).empty())
            << "top-down at " << x << ", " << y << ", " << z;
      }
    }
  }
  EXPECT_TRUE(ik.Solve(TopDown({0.6, 0.0, 0.05}), robot.home()).empty());  // 1 m away
}

TEST(IkSolver, ChecksItsInputs) {
  const RobotModel robot = RobotModel::Panda();
  IkOptions options;
  options.max_iterations = 0;
  EXPECT_THROW(IkSolver(robot, options), std::invalid_argument);
  options = {};
  options.position_tolerance = 0.0;
  EXPECT_THROW(IkSolver(robot, options), std::invalid_argument);
  const IkSolver ik(robot);
  EXPECT_THROW(ik.Solve(TopDown({0, 0, 0.1}), Eigen::VectorXd::Zero(6)), std::invalid_argument);
}

TEST(CartesianLine, StraightDownStaysOnTheLine) {
  const RobotModel robot = RobotModel::Panda();
  const IkSolver ik(robot);
  const std::vector<Eigen::VectorXd> start =
      ik.Solve(TopDown({0.05, 0.1, 0.15}, 0.4), robot.home());
  ASSERT_FALSE(start.empty());
  // From exactly where the start is (IK is only within its tolerance of the asked pose), so that
  // the line is exactly 10 cm long.
  const Eigen::Isometry3d above = robot.ToolPose(start.front());
  Eigen::Isometry3d below = above;
  below.translation().z() -= 0.10;
  int checked = 0;
  const auto path = CartesianLine(robot, ik, start.front(), below, [&](const Eigen::VectorXd& q) {
    ++checked;
    return robot.WithinLimits(q);
  });
  ASSERT_TRUE(path.has_value());
  ASSERT_EQ(path->size(), 11u);  // the start and ten 1 cm steps
  EXPECT_EQ(checked, 11);
  EXPECT_EQ(path->front(), start.front());
  double previous_z = 1.0;
  for (size_t i = 0; i < path->size(); ++i) {
    const Eigen::Isometry3d tcp = robot.ToolPose((*path)[i]);
    const Eigen::Vector3d off = tcp.translation() - above.translation();
    EXPECT_LT(std::hypot(off.x(), off.y()), 1e-3) << i;
    EXPECT_LT(tcp.translation().z(), previous_z);
    EXPECT_NEAR(off.z(), -0.01 * static_cast<double>(i), 1e-3) << i;
    EXPECT_LT(AngleError(tcp, above), 0.01) << i;
    previous_z = tcp.translation().z();
    if (i > 0) {
      EXPECT_LE(((*path)[i] - (*path)[i - 1]).cwiseAbs().maxCoeff(), 0.2) << i;
    }
  }
  EXPECT_LT(PositionError(robot.ToolPose(path->back()), below), 1e-3);
}

TEST(CartesianLine, TurnsInSmallAngleSteps) {
  const RobotModel robot = RobotModel::Panda();
  const IkSolver ik(robot);
  const Eigen::Isometry3d from = TopDown({0.0, 0.0, 0.1});
  const std::vector<Eigen::VectorXd> start = ik.Solve(from, robot.home());
  ASSERT_FALSE(start.empty());
  const Eigen::Isometry3d to = TopDown({0.0, 0.0, 0.1}, 0.3);
  const auto path =
      CartesianLine(robot, ik, start.front(), to, [](const Eigen::VectorXd&) { return true; });
  ASSERT_TRUE(path.has_value());
  // 0.3 rad in 0.05 rad steps: 6, or 7 when the IK start is a hair further from the target.
  EXPECT_GE(path->size(), 7u);
  EXPECT_LE(path->size(), 8u);
  for (std::size_t i = 0; i < path->size(); ++i) {
    EXPECT_LT(PositionError(robot.ToolPose((*path)[i]), from), 1e-3);
    if (i > 0) {
      EXPECT_LE(AngleError(robot.ToolPose((*path)[i]), robot.ToolPose((*path)[i - 1])), 0.051) << i;
    }
  }
  EXPECT_LT(AngleError(robot.ToolPose(path->back()), to), 0.01);
}

TEST(CartesianLine, FailsWhenAStepIsInvalidOrUnreachable) {
  const RobotModel robot = RobotModel::Panda();
  const IkSolver ik(robot);
  const Eigen::Isometry3d above = TopDown({0.0, 0.0, 0.15});
  const Eigen::VectorXd start = ik.Solve(above, robot.home()).front();
  Eigen::Isometry3d below = above;
  below.translation().z() = 0.05;
  // A "table" at z = 0.1 that the TCP may not pass.
  auto above_table = [&](const Eigen::VectorXd& q) {
    return robot.ToolPose(q).translation().z() > 0.1;
  };
  EXPECT_FALSE(CartesianLine(robot, ik, start, below, above_table).has_value());
  EXPECT_FALSE(CartesianLine(robot, ik, start, above, [](const Eigen::VectorXd&) {
                 return false;
               }).has_value());
  // Out of reach half way.
  Eigen::Isometry3d far = above;
  far.translation().x() = 0.6;
  EXPECT_FALSE(CartesianLine(robot, ik, start, far, [](const Eigen::VectorXd&) {
                 return true;
               }).has_value());
  EXPECT_THROW(CartesianLine(robot, ik, start, below, above_table, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace placewise::arm
