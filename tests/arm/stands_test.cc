// Stands around the table and the drives between them: off the table, facing it, never across.
#include <placewise/arm/stands.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace placewise::arm {
namespace {

constexpr double kBaseRadius = 0.27;  // mobile_panda.urdf's base

// How far the base's disc at (x, y) keeps from the table's rectangle (negative: over it).
double ClearanceFromTable(double x, double y, const Eigen::Vector2d& size) {
  const double dx = std::max(std::abs(x) - 0.5 * size.x(), 0.0);
  const double dy = std::max(std::abs(y) - 0.5 * size.y(), 0.0);
  const double outside = std::hypot(dx, dy);
  if (outside == 0.0) return -kBaseRadius;
  return outside - kBaseRadius;
}

TEST(Stands, AroundTheTableOffItAndFacingIt) {
  const StandOptions options;
  for (const Eigen::Vector2d& size : {Eigen::Vector2d(0.6, 0.4), Eigen::Vector2d(1.6, 0.9)}) {
    const std::vector<Stand> stands = StandsAround(size, options);
    // Every edge, every 10 cm of it, at each of the three lifts.
    const int per_x = 2 * static_cast<int>(std::floor(0.5 * size.x() / 0.1 + 1e-9)) + 1;
    const int per_y = 2 * static_cast<int>(std::floor(0.5 * size.y() / 0.1 + 1e-9)) + 1;
    EXPECT_EQ(stands.size(), static_cast<std::size_t>(3 * 2 * (per_x + per_y)));
    for (const Stand& s : stands) {
      EXPECT_GE(ClearanceFromTable(s.x, s.y, size), 0.03 - 1e-9) << s.x << " " << s.y;
      // Facing the table: its centre is ahead.
      const Eigen::Vector2d ahead(std::cos(s.yaw), std::sin(s.yaw));
      EXPECT_GT(ahead.dot(-Eigen::Vector2d(s.x, s.y)), 0.0) << s.x << " " << s.y;
    }
  }
  const Stand home = DefaultStand({0.9, 0.6}, options);
  EXPECT_DOUBLE_EQ(home.x, -0.75);
  EXPECT_DOUBLE_EQ(home.yaw, 0.0);
}

TEST(Stands, DrivesGoAroundTheTableTheShorterWay) {
  const StandOptions options;
  const Eigen::Vector2d size(1.6, 0.9);
  const Stand a = DefaultStand(size, options);               // middle of the -x edge
  const Stand b{1.1, 0.1, std::numbers::pi, 0.15};          // on the +x edge, lifted
  const std::vector<Eigen::VectorXd> path = DrivePath(a, b, size, options);
  ASSERT_GE(path.size(), 4u);
  EXPECT_TRUE(path.front().isApprox(a.Mount()));
  EXPECT_NEAR(path.back()[0], b.x, 1e-12);
  EXPECT_NEAR(path.back()[1], b.y, 1e-12);
  EXPECT_NEAR(std::remainder(path.back()[2] - b.yaw, 2.0 * std::numbers::pi), 0.0, 1e-12);
  EXPECT_NEAR(path.back()[3], b.torso, 1e-12);
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    length += (path[i + 1].head<2>() - path[i].head<2>()).norm();
    // No turn of more than a quarter between waypoints; never over the table on the way.
    EXPECT_LE(std::abs(path[i + 1][2] - path[i][2]), std::numbers::pi / 2 + 1e-9);
    for (double t = 0.0; t <= 1.0; t += 0.02) {
      const Eigen::VectorXd p = path[i] + t * (path[i + 1] - path[i]);
      EXPECT_GE(ClearanceFromTable(p[0], p[1], size), 0.03 - 1e-9) << p.transpose();
    }
  }
  // The +y way (0.45 + 0.30 m to the corner, 2.2 m along, 0.35 m down) beats the -y way.
  EXPECT_NEAR(length, DriveLength(a, b, size, options), 1e-9);
  EXPECT_NEAR(length, 0.75 + 2.2 + 0.65, 1e-9);
  EXPECT_DOUBLE_EQ(DriveLength(a, a, size, options), 0.0);
}

TEST(Stands, OrderedByReachThenDrive) {
  const StandOptions options;
  const Eigen::Vector2d size(1.6, 0.9);
  std::vector<Stand> stands = StandsAround(size, options);
  const Stand here = DefaultStand(size, options);
  // The far end of the table: only the stands near it can reach.
  const Eigen::Vector3d far(0.75, 0.0, 0.0);
  OrderForTarget(stands, far, here, size, options);
  ASSERT_FALSE(stands.empty());
  for (const Stand& s : stands) {
    EXPECT_LE((far.head<2>() - ArmBaseOf(s, options)).norm(), options.max_reach + 1e-12);
  }
  EXPECT_GT(stands.front().x, 0.0);
  EXPECT_DOUBLE_EQ(stands.front().torso, 0.0);
  // Next to the robot: its own stand comes first.
  std::vector<Stand> near = StandsAround(size, options);
  OrderForTarget(near, Eigen::Vector3d(-0.5, 0.0, 0.0), here, size, options);
  ASSERT_FALSE(near.empty());
  EXPECT_DOUBLE_EQ(near.front().x, here.x);
  EXPECT_DOUBLE_EQ(near.front().y, here.y);
}

}  // namespace
}  // namespace placewise::arm
