#include <placewise/arm/robot_model.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <placewise/arm/kinematics.h>
#include <placewise/scene/error.h>

namespace placewise::arm {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

int LinkIndex(const RobotModel& robot, const std::string& name) {
  const auto& links = robot.links();
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

bool Allowed(const RobotModel& robot, const std::string& a, const std::string& b) {
  int i = LinkIndex(robot, a);
  int j = LinkIndex(robot, b);
  if (i > j) std::swap(i, j);
  const auto& pairs = robot.allowed_self_contacts();
  return std::find(pairs.begin(), pairs.end(), std::make_pair(i, j)) != pairs.end();
}

RobotModel PandaAtOrigin() {
  RobotModel robot = RobotModel::Panda();
  robot.set_base_pose(Eigen::Isometry3d::Identity());
  return robot;
}

void ExpectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance) {
  EXPECT_LT((actual - expected).norm(), tolerance)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

Eigen::VectorXd RandomConfiguration(const RobotModel& robot, std::mt19937& random) {
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    q[i] = std::uniform_real_distribution<double>(robot.lower()[i], robot.upper()[i])(random);
  }
  return q;
}

std::string ErrorOf(const std::string& xml, const RobotOptions& options = {}) {
  try {
    RobotModel::FromUrdfString(xml, options, "test.urdf");
  } catch (const scene::InputError& e) {
    EXPECT_EQ(e.field(), "robot");
    EXPECT_THAT(e.message(), HasSubstr("test.urdf"));
    return e.what();
  }
  ADD_FAILURE() << "no error for\n" << xml;
  return "";
}

// A two-joint planar arm (both joints about z, links 0.5 and 0.3 long along x) with a tool
// frame, to which each error test makes one change.
std::string SmallArm(
    const std::string& joint2_limit = R"(<limit lower="-2" upper="2" velocity="1" effort="1"/>)",
    const std::string& tool_link = "tool0",
    const std::string& link2_collision =
        R"(<collision><geometry><box size="0.3 0.05 0.05"/></geometry></collision>)") {
  return R"(<?xml version="1.0"?>
<robot name="small">
  <link name="base"/>
  <link name="link1"><collision name="capsule_upper"><geometry><cylinder radius="0.03" length="0.4"/></geometry></collision></link>
  <link name="link2">)" +
         link2_collision + R"(</link>
  <link name=")" +
         tool_link + R"("/>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="10"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    )" + joint2_limit +
         R"(
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/><child link=")" +
         tool_link + R"("/><origin xyz="0.3 0 0"/>
  </joint>
</robot>)";
}

TEST(RobotModel, PandaJointsLimitsAndGripper) {
  const RobotModel robot = RobotModel::Panda();
  EXPECT_EQ(robot.name(), "panda");
  ASSERT_EQ(robot.dof(), 7);
  const double lower[] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
  const double upper[] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  const double velocity[] = {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
  for (int i = 0; i < 7; ++i) {
    const JointInfo& joint = robot.joints()[i];
    EXPECT_EQ(joint.name, "panda_joint" + std::to_string(i + 1));
    EXPECT_FALSE(joint.prismatic);
    EXPECT_DOUBLE_EQ(joint.lower, lower[i]);
    EXPECT_DOUBLE_EQ(joint.upper, upper[i]);
    EXPECT_DOUBLE_EQ(joint.max_velocity, velocity[i]);
    EXPECT_DOUBLE_EQ(joint.max_acceleration, 2.0 * velocity[i]);  // acceleration_scale 2
  }
  EXPECT_DOUBLE_EQ(robot.lower()[3], -3.0718);
  EXPECT_DOUBLE_EQ(robot.upper()[5], 3.7525);
  EXPECT_DOUBLE_EQ(robot.max_velocity()[6], 2.61);

  Eigen::VectorXd ready(7);
  ready << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  EXPECT_TRUE(robot.home().isApprox(ready));
  EXPECT_TRUE(robot.WithinLimits(robot.home()));

  EXPECT_DOUBLE_EQ(robot.max_opening(), 0.08);
  // The fingers are mounted 0.0584 below the flange, the TCP 0.1034 below it.
  EXPECT_NEAR(robot.finger_length(), 0.1034 - 0.0584, 1e-12);

  ExpectNear(robot.base_pose().translation(), {-0.40, 0.0, 0.0}, 1e-12);
  EXPECT_TRUE(robot.base_pose().linear().isIdentity());
}

TEST(RobotModel, DefaultBasePoseStandsOnTheMinusXEdgeFacingPlusX) {
  const Eigen::Isometry3d pose = RobotModel::DefaultBasePose(1.2);
  ExpectNear(pose.translation(), {-0.55, 0.0, 0.0}, 1e-12);
  EXPECT_TRUE(pose.linear().isIdentity());
}

TEST(RobotModel, BaseFootprintIsTheShadowOfTheBaseLink) {
  RobotModel robot = RobotModel::Panda();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(-0.4, 0.1, 0.0);
  pose.linear() = Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitZ()).matrix();
  robot.set_base_pose(pose);
  const scene::Polygon2 shadow = robot.BaseFootprint();
  ASSERT_GE(shadow.size(), 3u);
  // panda_link0: a cylinder of radius 0.085 about the base, and the connector box 0.11 x 0.12
  // centred 0.1 behind it — turned by +90°, "behind" is -y.
  const scene::Box2 box = scene::BoundingBox(shadow);
  EXPECT_NEAR(box.min.x(), -0.4 - 0.085, 2e-3);
  EXPECT_NEAR(box.max.x(), -0.4 + 0.085, 2e-3);
  EXPECT_NEAR(box.max.y(), 0.1 + 0.085, 2e-3);
  EXPECT_NEAR(box.min.y(), 0.1 - 0.1 - 0.055, 1e-9);
  // Every point of the cylinder's rim is inside (the polygon circumscribes the circle).
  for (int k = 0; k < 36; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 36;
    const scene::Point2 rim(-0.4 + 0.085 * std::cos(a), 0.1 + 0.085 * std::sin(a));
    EXPECT_LE(scene::PointSignedDistance(shadow, rim), 1e-9) << a;
  }
  // Nothing of the moving links: the arm's reach above the table is not part of it.
  EXPECT_GT(scene::PointSignedDistance(shadow, {-0.4, 0.3}), 0.0);
}

TEST(RobotModel, ShippedFileEqualsTheBuiltInModel) {
  const RobotModel file =
      RobotModel::FromUrdfFile(std::string(PLACEWISE_SOURCE_DIR) + "/arm/robots/panda.urdf");
  const RobotModel built_in = RobotModel::Panda();
  ASSERT_EQ(file.dof(), built_in.dof());
  EXPECT_EQ(file.links().size(), built_in.links().size());
  EXPECT_EQ(file.allowed_self_contacts(), built_in.allowed_self_contacts());
  EXPECT_TRUE(file.ToolPose(file.home()).isApprox(built_in.ToolPose(built_in.home())));
}

// From the Panda's parameters, at q = 0 the arm stands straight up: shoulder 0.333, upper arm
// 0.316, the elbow's +0.0825 x offset cancelled by the forearm's -0.0825, forearm 0.384 (wrist at
// z 1.033), the wrist's 0.088 x offset, then the flange 0.107 back down:
// flange (0.088, 0, 0.333 + 0.316 + 0.384 - 0.107) = (0.088, 0, 0.926), its z axis pointing down.
// The TCP is 0.1034 further along that axis: (0.088, 0, 0.8226). The hand is turned -45° about
// the flange's z, and the flange frame is the base frame turned by pi about x, so the TCP's
// x = (cos 45°, sin 45°, 0), y = (sin 45°, -cos 45°, 0), z = (0, 0, -1).
TEST(RobotModel, ToolPoseAtZeroMatchesTheHandComputedPose) {
  const RobotModel robot = PandaAtOrigin();
  const Eigen::Isometry3d tcp = robot.ToolPose(Eigen::VectorXd::Zero(7));
  ExpectNear(tcp.translation(), {0.088, 0.0, 0.8226}, 1e-9);
  const double c = std::sqrt(0.5);
  ExpectNear(tcp.linear().col(0), {c, c, 0.0}, 1e-9);
  ExpectNear(tcp.linear().col(1), {c, -c, 0.0}, 1e-9);
  ExpectNear(tcp.linear().col(2), {0.0, 0.0, -1.0}, 1e-9);
}

// Joint 1 turns everything about the base's z axis.
TEST(RobotModel, JointOneTurnsTheToolAboutBaseZ) {
  const RobotModel robot = PandaAtOrigin();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  const Eigen::Isometry3d zero = robot.ToolPose(q);
  q[0] = kPi / 2;
  const Eigen::Isometry3d turned = robot.ToolPose(q);
  ExpectNear(turned.translation(), {0.0, 0.088, 0.8226}, 1e-9);
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).matrix();
  EXPECT_TRUE(turned.linear().isApprox(rz * zero.linear(), 1e-9));
}

// Joint 4's axis is the base's -y through the elbow E = (0.0825, 0, 0.649); q4 = -pi/2 turns the
// forearm by +pi/2 about +y, forwards: the TCP's offset from E, (0.0055, 0, 0.1736), becomes
// (0.1736, 0, -0.0055), so the TCP is at (0.2561, 0, 0.6435) and its z axis points along -x.
TEST(RobotModel, JointFourBendsTheElbowForwards) {
  const RobotModel robot = PandaAtOrigin();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[3] = -kPi / 2;
  const Eigen::Isometry3d tcp = robot.ToolPose(q);
  ExpectNear(tcp.translation(), {0.2561, 0.0, 0.6435}, 1e-9);
  ExpectNear(tcp.linear().col(2), {-1.0, 0.0, 0.0}, 1e-9);
}

// Joint 7 turns the hand about the flange axis: at q7 = pi/4 the -45° of the hand is undone and
// the fingers open along the base's -y.
TEST(RobotModel, JointSevenTurnsTheHandAboutTheApproachAxis) {
  const RobotModel robot = PandaAtOrigin();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[6] = kPi / 4;
  const Eigen::Isometry3d tcp = robot.ToolPose(q);
  ExpectNear(tcp.translation(), {0.088, 0.0, 0.8226}, 1e-9);
  ExpectNear(tcp.linear().col(0), {1.0, 0.0, 0.0}, 1e-9);
  ExpectNear(tcp.linear().col(1), {0.0, -1.0, 0.0}, 1e-9);
}

// The ready pose holds the tool in front of the robot, pointing straight down, fingers opening
// across the table (along y): the top-down grasp convention.
TEST(RobotModel, HomeHoldsTheToolDownInFront) {
  const RobotModel robot = RobotModel::Panda();
  const Eigen::Isometry3d tcp = robot.ToolPose(robot.home());
  EXPECT_GT(tcp.linear().col(2).dot(-Eigen::Vector3d::UnitZ()), 1.0 - 1e-6);
  EXPECT_GT(std::abs(tcp.linear().col(1).y()), 1.0 - 1e-6);
  EXPECT_GT(tcp.translation().z(), 0.3);
  EXPECT_GT(tcp.translation().x(), robot.base_pose().translation().x() + 0.2);
}

TEST(RobotModel, BasePoseMovesEverything) {
  RobotModel robot = RobotModel::Panda();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translate(Eigen::Vector3d(0.3, -0.2, 0.1));
  base.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  robot.set_base_pose(base);
  const RobotModel at_origin = PandaAtOrigin();
  std::mt19937 random(3);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = RandomConfiguration(robot, random);
    EXPECT_TRUE(robot.ToolPose(q).isApprox(base * at_origin.ToolPose(q), 1e-12));
    const std::vector<Eigen::Isometry3d> moved = robot.LinkPoses(q, 0.02);
    const std::vector<Eigen::Isometry3d> still = at_origin.LinkPoses(q, 0.02);
    for (size_t i = 0; i < moved.size(); ++i) {
      EXPECT_TRUE(moved[i].isApprox(base * still[i], 1e-12)) << robot.links()[i].name;
    }
  }
}

// Central differences of ToolPose: the linear rows are d(position)/dq, the angular rows the
// rotation vector of R(q + h) R(q - h)^T over 2h, all in the table frame.
TEST(RobotModel, JacobianMatchesFiniteDifferencesOfToolPose) {
  RobotModel robot = RobotModel::Panda();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.rotate(Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitZ()));
  base.translation() = Eigen::Vector3d(-0.5, 0.1, 0.0);
  robot.set_base_pose(base);
  std::mt19937 random(11);
  constexpr double h = 1e-6;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = RandomConfiguration(robot, random);
    const Eigen::MatrixXd jacobian = robot.Jacobian(q);
    ASSERT_EQ(jacobian.rows(), 6);
    ASSERT_EQ(jacobian.cols(), 7);
    for (int i = 0; i < 7; ++i) {
      Eigen::VectorXd plus = q;
      Eigen::VectorXd minus = q;
      plus[i] += h;
      minus[i] -= h;
      const Eigen::Isometry3d a = robot.ToolPose(plus);
      const Eigen::Isometry3d b = robot.ToolPose(minus);
      const Eigen::Vector3d linear = (a.translation() - b.translation()) / (2 * h);
      const Eigen::AngleAxisd turn(a.linear() * b.linear().transpose());
      const Eigen::Vector3d angular = turn.angle() * turn.axis() / (2 * h);
      EXPECT_LT((jacobian.block<3, 1>(0, i) - linear).norm(), 1e-6) << "joint " << i;
      EXPECT_LT((jacobian.block<3, 1>(3, i) - angular).norm(), 1e-6) << "joint " << i;
    }
  }
}

TEST(RobotModel, LinksWithCollisionGeometry) {
  const RobotModel robot = RobotModel::Panda();
  std::vector<std::string> names;
  for (const LinkInfo& link : robot.links()) names.push_back(link.name);
  EXPECT_THAT(names,
              ::testing::ElementsAre("panda_link0", "panda_link1", "panda_link2", "panda_link3",
                                     "panda_link4", "panda_link5", "panda_link6", "panda_link7",
                                     "panda_hand", "panda_leftfinger", "panda_rightfinger"));
  const auto& links = robot.links();
  EXPECT_EQ(links[0].parent_joint, -1);
  for (int i = 1; i <= 7; ++i) EXPECT_EQ(links[i].parent_joint, i - 1) << links[i].name;
  for (int i = 8; i <= 10; ++i) EXPECT_EQ(links[i].parent_joint, 6) << links[i].name;
  for (int i = 0; i <= 8; ++i) EXPECT_FALSE(links[i].finger) << links[i].name;
  EXPECT_TRUE(links[9].finger);
  EXPECT_TRUE(links[10].finger);

  // Cylinders named capsule_* are capsules; the base is a plain cylinder (it stands on the
  // table's plane, a capsule's cap would dip below it).
  EXPECT_EQ(links[0].collisions[0].kind, Primitive::Kind::kCylinder);
  for (int i = 1; i <= 7; ++i) {
    for (const Primitive& p : links[i].collisions) {
      EXPECT_EQ(p.kind, Primitive::Kind::kCapsule) << links[i].name;
      EXPECT_GE(p.size.x(), 0.045) << links[i].name;
      EXPECT_LE(p.size.x(), 0.07) << links[i].name;
    }
  }
  ASSERT_EQ(links[8].collisions.size(), 1u);
  EXPECT_EQ(links[8].collisions[0].kind, Primitive::Kind::kBox);
  // Long along the hand's y axis, the direction in which the fingers open.
  ExpectNear(links[8].collisions[0].size, {0.06, 0.2, 0.0584}, 1e-12);
}

TEST(RobotModel, LinkPosesPlaceTheFingersAtTheOpening) {
  const RobotModel robot = RobotModel::Panda();
  std::mt19937 random(5);
  const Eigen::VectorXd q = RandomConfiguration(robot, random);
  for (const double opening : {0.0, 0.03, 0.08}) {
    const std::vector<Eigen::Isometry3d> poses = robot.LinkPoses(q, opening);
    ASSERT_EQ(poses.size(), robot.links().size());
    const Eigen::Isometry3d& hand = poses[8];
    const Eigen::Vector3d left = hand.inverse() * poses[9].translation();
    const Eigen::Vector3d right = hand.inverse() * poses[10].translation();
    ExpectNear(left, {0.0, opening / 2, 0.0584}, 1e-12);
    ExpectNear(right, {0.0, -opening / 2, 0.0584}, 1e-12);
  }
  // Out-of-range openings are clamped to what the gripper can do.
  const std::vector<Eigen::Isometry3d> wide = robot.LinkPoses(q, 0.5);
  EXPECT_NEAR((wide[9].translation() - wide[10].translation()).norm(), 0.08, 1e-12);
}

// LinkPoses walks the tree itself; it must agree with KDL's chain.
TEST(RobotModel, LinkPosesAgreeWithToolPose) {
  const RobotModel robot = RobotModel::Panda();
  std::mt19937 random(9);
  Eigen::Isometry3d hand_to_tcp = Eigen::Isometry3d::Identity();
  hand_to_tcp.translation().z() = 0.1034;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = RandomConfiguration(robot, random);
    const std::vector<Eigen::Isometry3d> poses = robot.LinkPoses(q, 0.04);
    EXPECT_TRUE((poses[8] * hand_to_tcp).isApprox(robot.ToolPose(q), 1e-12));
    EXPECT_TRUE(poses[0].isApprox(robot.base_pose(), 1e-12));
  }
}

TEST(RobotModel, AllowedSelfContactsAreAdjacentLinksAndTheFingers) {
  const RobotModel robot = RobotModel::Panda();
  for (int i = 0; i < 7; ++i) {
    EXPECT_TRUE(
        Allowed(robot, "panda_link" + std::to_string(i), "panda_link" + std::to_string(i + 1)));
  }
  // link7, link8 (no geometry) and the hand are one rigid body; the fingers hang from it.
  EXPECT_TRUE(Allowed(robot, "panda_link7", "panda_hand"));
  EXPECT_TRUE(Allowed(robot, "panda_hand", "panda_leftfinger"));
  EXPECT_TRUE(Allowed(robot, "panda_hand", "panda_rightfinger"));
  // The closed fingers touch each other.
  EXPECT_TRUE(Allowed(robot, "panda_leftfinger", "panda_rightfinger"));
  // Far apart in the tree and at home: always checked.
  EXPECT_FALSE(Allowed(robot, "panda_link0", "panda_hand"));
  EXPECT_FALSE(Allowed(robot, "panda_link1", "panda_link7"));
  EXPECT_FALSE(Allowed(robot, "panda_link2", "panda_leftfinger"));
  EXPECT_FALSE(Allowed(robot, "panda_link0", "panda_link4"));
  for (const auto& [a, b] : robot.allowed_self_contacts()) {
    EXPECT_LT(a, b);
    EXPECT_LT(b, static_cast<int>(robot.links().size()));
  }
}

TEST(RobotModel, SizesAndLimitsAreChecked) {
  RobotModel robot = RobotModel::Panda();
  EXPECT_THROW(robot.ToolPose(Eigen::VectorXd::Zero(6)), std::invalid_argument);
  EXPECT_THROW(robot.Jacobian(Eigen::VectorXd::Zero(8)), std::invalid_argument);
  EXPECT_THROW(robot.LinkPoses(Eigen::VectorXd::Zero(3), 0.0), std::invalid_argument);
  Eigen::VectorXd q = robot.home();
  EXPECT_TRUE(robot.WithinLimits(q));
  q[3] = 0.0;  // joint 4 must stay below -0.0698
  EXPECT_FALSE(robot.WithinLimits(q));
  EXPECT_TRUE(robot.WithinLimits(q, 0.1));
  q[3] = std::nan("");
  EXPECT_FALSE(robot.WithinLimits(q, 1.0));
  EXPECT_THROW(robot.set_home(q), std::invalid_argument);
  Eigen::VectorXd other = robot.home();
  other[0] = 0.5;
  robot.set_home(other);
  EXPECT_DOUBLE_EQ(robot.home()[0], 0.5);
}

TEST(RobotModel, CopiesAreIndependent) {
  RobotModel a = RobotModel::Panda();
  RobotModel b = a;
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation().x() = 2.0;
  b.set_base_pose(moved);
  EXPECT_NEAR(a.base_pose().translation().x(), -0.40, 1e-12);
  EXPECT_NEAR(b.ToolPose(b.home()).translation().x() - a.ToolPose(a.home()).translation().x(), 2.40,
              1e-12);
  RobotModel c = std::move(b);
  EXPECT_NEAR(c.base_pose().translation().x(), 2.0, 1e-12);
}

TEST(RobotModel, SmallArmFromAString) {
  RobotModel robot = RobotModel::FromUrdfString(SmallArm());
  EXPECT_EQ(robot.name(), "small");
  ASSERT_EQ(robot.dof(), 2);
  EXPECT_EQ(robot.max_opening(), 0.0);
  EXPECT_TRUE(robot.home().isZero());  // not a Panda: zero, inside its limits
  robot.set_base_pose(Eigen::Isometry3d::Identity());
  Eigen::VectorXd q(2);
  q << kPi / 2, -kPi / 2;
  // Up the y axis by 0.5, then turned back to +x for 0.3.
  ExpectNear(robot.ToolPose(q).translation(), {0.3, 0.5, 0.1}, 1e-12);
  ASSERT_EQ(robot.links().size(), 2u);
  EXPECT_EQ(robot.links()[0].collisions[0].kind, Primitive::Kind::kCapsule);
  EXPECT_EQ(robot.links()[1].collisions[0].kind, Primitive::Kind::kBox);
  EXPECT_EQ(robot.allowed_self_contacts(), (std::vector<std::pair<int, int>>{{0, 1}}));
}

TEST(RobotModel, OptionsPickTheToolAndTheAccelerationScale) {
  RobotOptions options;
  options.tcp_link = "link2";
  options.acceleration_scale = 3.0;
  RobotModel robot = RobotModel::FromUrdfString(SmallArm(), options);
  ASSERT_EQ(robot.dof(), 2);
  EXPECT_DOUBLE_EQ(robot.joints()[0].max_acceleration, 6.0);
  EXPECT_DOUBLE_EQ(robot.joints()[1].max_acceleration, 3.0);
  robot.set_base_pose(Eigen::Isometry3d::Identity());
  ExpectNear(robot.ToolPose(Eigen::VectorXd::Zero(2)).translation(), {0.5, 0.0, 0.1}, 1e-12);
  // joint2 is off the chain now, and link2 has geometry: nothing could say where it is.
  options.tcp_link = "link1";
  EXPECT_THAT(ErrorOf(SmallArm(), options),
              HasSubstr("link link2 has collision geometry but is moved by joint joint2"));
  options.acceleration_scale = 0.0;
  EXPECT_THAT(ErrorOf(SmallArm(), options), HasSubstr("acceleration_scale must be positive"));
}

// A moving joint above base_link is a mount joint (a mobile base's x, y, yaw, a torso): set for
// whole motions, never planned; the base and the links above it follow it.
TEST(RobotModel, JointsAboveTheBaseAreTheMount) {
  RobotOptions options;
  options.base_link = "link1";
  RobotModel robot = RobotModel::FromUrdfString(SmallArm(), options, "test.urdf");
  ASSERT_EQ(robot.dof(), 1);
  ASSERT_EQ(robot.mount_joints().size(), 1u);
  EXPECT_EQ(robot.mount_joints()[0].name, "joint1");
  EXPECT_DOUBLE_EQ(robot.mount_joints()[0].upper, 3.0);
  Eigen::Isometry3d floor = Eigen::Isometry3d::Identity();
  floor.translation() = Eigen::Vector3d(1.0, 0.0, -0.5);
  Eigen::VectorXd mount(1);
  mount << kPi / 2;
  robot.set_mount(mount, floor);
  // link1 stands 0.1 above the root, turned a quarter: the tool 0.8 m along +y from there.
  ExpectNear(robot.base_pose().translation(), {1.0, 0.0, -0.4}, 1e-12);
  ExpectNear(robot.root_pose().translation(), {1.0, 0.0, -0.5}, 1e-12);
  ExpectNear(robot.ToolPose(Eigen::VectorXd::Zero(1)).translation(), {1.0, 0.8, -0.4}, 1e-12);
  // link1's capsule is a base link now (moved by the mount only).
  EXPECT_EQ(robot.links()[0].name, "link1");
  EXPECT_EQ(robot.links()[0].parent_joint, -1);
  EXPECT_EQ(robot.links()[1].parent_joint, 0);
  mount << 4.0;
  EXPECT_THROW(robot.set_mount(mount, floor), std::invalid_argument);
  EXPECT_THROW(robot.set_mount(Eigen::VectorXd::Zero(2), floor), std::invalid_argument);
  // A planar joint above the base is not a mount this model can set (say x, y, yaw instead).
  std::string planar = SmallArm();
  planar.replace(planar.find(R"(name="joint1" type="revolute")"),
                   std::string(R"(name="joint1" type="revolute")").size(),
                   R"(name="joint1" type="planar")");
  EXPECT_THAT(ErrorOf(planar, options),
              HasSubstr("joint joint1 above base_link 'link1' must be fixed, prismatic, revolute"));
}

// The default robot's model: the Panda on a Tiago-sized base and torso. Standing 0.30 m off the
// -x edge of a table 0.75 m high, facing it, the whole robot is off the table top, the arm's base
// is just above the table and a top-down grasp at the table's centre is within reach; the lift
// raises the arm and nothing else.
TEST(RobotModel, MobilePandaStandsBesideTheTable) {
  RobotModel robot = RobotModel::MobilePanda();
  ASSERT_EQ(robot.dof(), 7);
  std::vector<std::string> names;
  for (const JointInfo& j : robot.mount_joints()) names.push_back(j.name);
  EXPECT_EQ(names, (std::vector<std::string>{"base_x_joint", "base_y_joint", "base_yaw_joint",
                                             "torso_lift_joint"}));
  EXPECT_DOUBLE_EQ(robot.mount_joints()[3].upper, 0.35);
  Eigen::Isometry3d floor = Eigen::Isometry3d::Identity();
  floor.translation().z() = -0.75;
  Eigen::VectorXd stand(4);
  stand << -0.45 - 0.30, 0.0, 0.0, 0.0;
  robot.set_mount(stand, floor);
  ExpectNear(robot.base_pose().translation(), {-0.75 + 0.20, 0.0, 0.01}, 1e-12);
  const scene::Polygon2 footprint = robot.BaseFootprint();
  ASSERT_GE(footprint.size(), 3u);
  for (const scene::Point2& p : footprint) EXPECT_LT(p.x(), -0.45) << p.transpose();
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  grasp.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  grasp.translation() = Eigen::Vector3d(0.0, 0.0, 0.05);
  const IkSolver ik(robot);
  EXPECT_FALSE(ik.Solve(grasp, robot.home()).empty());
  // Turned to face +y from beside the -y edge, lifted by 0.2 m: the arm's base follows.
  stand << 0.0, -0.30 - 0.30, kPi / 2, 0.2;
  robot.set_mount(stand, floor);
  ExpectNear(robot.base_pose().translation(), {0.0, -0.60 + 0.20, 0.21}, 1e-12);
  ExpectNear(robot.base_pose().linear().col(0), {0.0, 1.0, 0.0}, 1e-12);
}

TEST(RobotModel, NotXmlIsAClearError) {
  EXPECT_THAT(ErrorOf("this is not a robot"), HasSubstr("test.urdf: not well-formed XML"));
  EXPECT_THAT(ErrorOf("<robot name='x'><link name='a'></robot>"),
              HasSubstr("not well-formed XML (Error reading end tag.)"));
  EXPECT_THAT(ErrorOf("<scene version='1'/>"),
              HasSubstr("not a valid URDF: Could not find the 'robot' element"));
  EXPECT_THAT(ErrorOf("   \n"), HasSubstr("the URDF is empty"));
}

TEST(RobotModel, MissingLimitsNameTheJoint) {
  const std::string message = ErrorOf(SmallArm(""));
  EXPECT_THAT(message, HasSubstr("joint2"));
  EXPECT_THAT(message, HasSubstr("limits"));
  EXPECT_THAT(ErrorOf(SmallArm(R"(<limit lower="1" upper="-1" velocity="1" effort="1"/>)")),
              HasSubstr("joint joint2: <limit> lower (1) must be below upper (-1)"));
  EXPECT_THAT(ErrorOf(SmallArm(R"(<limit lower="-1" upper="1" velocity="0" effort="1"/>)")),
              HasSubstr("joint joint2: <limit> velocity must be positive"));
}

TEST(RobotModel, MeshCollisionsAreRejected) {
  const std::string message = ErrorOf(SmallArm(
      R"(<limit lower="-2" upper="2" velocity="1" effort="1"/>)", "tool0",
      R"(<collision><geometry><mesh filename="package://x/link2.stl"/></geometry></collision>)"));
  EXPECT_THAT(message,
              HasSubstr("link link2: mesh collisions are not supported, use box/cylinder/sphere"));
}

TEST(RobotModel, DegenerateShapesAreRejected) {
  EXPECT_THAT(
      ErrorOf(SmallArm(R"(<limit lower="-2" upper="2" velocity="1" effort="1"/>)", "tool0",
                       R"(<collision><geometry><box size="0.3 0 0.05"/></geometry></collision>)")),
      HasSubstr("link link2: box sizes must be positive"));
}

TEST(RobotModel, MissingToolLinkIsNamed) {
  const std::string message =
      ErrorOf(SmallArm(R"(<limit lower="-2" upper="2" velocity="1" effort="1"/>)", "gripper"));
  EXPECT_THAT(message, HasSubstr("no tool link"));
  EXPECT_THAT(message, HasSubstr("panda_tcp, tcp, tool0"));
  RobotOptions options;
  options.tcp_link = "flange";
  EXPECT_THAT(ErrorOf(SmallArm(), options), HasSubstr("tcp_link 'flange' is not a link"));
  options.tcp_link = "link1";
  options.base_link = "link2";
  EXPECT_THAT(ErrorOf(SmallArm(), options), HasSubstr("no chain from base_link 'link2'"));
  options = {};
  options.base_link = "world";
  EXPECT_THAT(ErrorOf(SmallArm(), options), HasSubstr("base_link 'world' is not a link"));
}

TEST(RobotModel, BadFingerJointsAreNamed) {
  RobotOptions options;
  options.finger_joints = {"joint_x"};
  EXPECT_THAT(ErrorOf(SmallArm(), options), HasSubstr("finger joint 'joint_x' is not a joint"));
  options.finger_joints = {"joint2"};
  EXPECT_THAT(ErrorOf(SmallArm(), options), HasSubstr("finger joint joint2 must be prismatic"));
}

TEST(RobotModel, UnreadableFileIsNamed) {
  try {
    RobotModel::FromUrdfFile("/nonexistent/arm.urdf");
    FAIL() << "no error";
  } catch (const scene::InputError& e) {
    EXPECT_EQ(e.field(), "robot");
    EXPECT_THAT(e.message(), HasSubstr("/nonexistent/arm.urdf"));
    EXPECT_THAT(e.message(), HasSubstr("cannot read"));
  }
}

}  // namespace
}  // namespace placewise::arm
