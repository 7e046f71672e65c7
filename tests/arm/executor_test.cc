// Grasps and the arm executor: picks and places planned with OMPL against the scene (FCL),
// checked here with the executor's own collision query on every sample of every motion, and
// through the agent's tools as Observations.
#include <placewise/arm/executor.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <placewise/agent/agent.h>
#include <placewise/agent/offline_planner.h>
#include <placewise/agent/placing_reasoner.h>
#include <placewise/agent/tools.h>
#include <placewise/arm/grasps.h>
#include <placewise/arm/stands.h>
#include <placewise/arm/trajectory_io.h>
#include <placewise/constraints/placement_problem.h>
#include <placewise/language/location.h>
#include <placewise/scene/polygon.h>
#include <placewise/scene/scene_io.h>
#include <placewise/solver/placement_solver.h>
#include "tests/execution/executor_contract.h"
#include "tests/support/random_scenes.h"

namespace placewise::arm {
namespace {

using ::testing::HasSubstr;

scene::Scene Breakfast() {
  return scene::ReadSceneFile(std::string(PLACEWISE_SOURCE_DIR) + "/scenes/breakfast.json");
}

RobotModel MountedPanda(const scene::Scene& scene) {
  RobotModel robot = RobotModel::Panda();
  robot.set_base_pose(RobotModel::DefaultBasePose(scene.table.size.x()));
  return robot;
}

// The mobile robot at its default stand: the middle of the table's -x edge, facing it.
RobotModel MobileAt(const scene::Scene& scene) {
  RobotModel robot = RobotModel::MobilePanda();
  const StandOptions options;
  robot.set_mount(DefaultStand(scene.table.size, options).Mount(), FloorPose(options));
  return robot;
}

// The arm is an Executor like any other: the same contract as the immediate executor, with the
// object landing where it was released (the fingers let go within a millimetre).
TEST(MotionExecutor, PassesTheExecutorContract) {
  MotionExecutor arm(MountedPanda(execution::testing::ContractScene()), {});
  execution::testing::ExpectExecutorContract(arm, 1e-3);
}

TEST(MotionExecutor, TheMobileRobotPassesTheExecutorContract) {
  MotionExecutor robot(MobileAt(execution::testing::ContractScene()), {});
  EXPECT_TRUE(robot.mobile());
  execution::testing::ExpectExecutorContract(robot, 1e-3);
}

// On a 1.6 m table the far end is out of the arm's reach from the robot's side: the base drives
// around to a stand that reaches the apple, picks it there, and places it 0.4 m away with at most
// a short move more. The trajectory has the drive (the mount moving, the arm still) and the gripper
// closing and opening.
TEST(MotionExecutor, TheBaseDrivesWhereItsStandCannotReach) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [1.6, 0.9]},
      "objects": [{"id": "013_apple", "position": [0.65, 0.2, 0.0]},
                  {"id": "029_plate", "position": [-0.4, 0.0, 0.0]}]})");
  MotionExecutor robot(MobileAt(scene), {});
  const Stand start = robot.stand();
  const execution::Outcome picked = robot.Pick(scene, "013_apple");
  ASSERT_TRUE(picked.ok()) << picked.reason;
  EXPECT_EQ(robot.base_moves(), 1);
  EXPECT_GT(robot.driven(), 1.0);
  EXPECT_GT(robot.stand().x, start.x + 1.0);
  const execution::Outcome placed = robot.Place(scene, {0.65, -0.2, 0.0}, 0.0);
  ASSERT_TRUE(placed.ok()) << placed.reason;
  // The place is 0.4 m from the pick: at most a short move more.
  EXPECT_LE(robot.base_moves(), 2);
  const double driven = robot.driven();
  EXPECT_NEAR((scene.Find("013_apple")->position - Eigen::Vector3d(0.65, -0.2, 0.0)).norm(), 0.0,
              1e-3);
  int drives = 0;
  int grippers = 0;
  for (const Motion& m : robot.trajectory()) {
    ASSERT_EQ(m.mount.size(), m.trajectory.times.size()) << m.label;
    ASSERT_EQ(m.opening.size(), m.trajectory.times.size()) << m.label;
    if (m.kind == "drive") {
      ++drives;
      if (drives == 1) EXPECT_GT((m.mount.back() - m.mount.front()).head<2>().norm(), 1.0);
      EXPECT_TRUE(m.trajectory.positions.front().isApprox(m.trajectory.positions.back()));
    }
    if (m.kind == "gripper") {
      ++grippers;
      EXPECT_NE(m.opening.front(), m.opening.back()) << m.label;
    }
  }
  EXPECT_EQ(drives, robot.base_moves());
  EXPECT_GE(driven, 1.0);
  EXPECT_EQ(grippers, 2);
  // The file keeps all of it, and the tool's path ends above where the apple went.
  const std::vector<Motion> read =
      ParseTrajectoryJson(TrajectoryJson(robot.robot(), robot.trajectory()), robot.robot());
  ASSERT_EQ(read.size(), robot.trajectory().size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].kind, robot.trajectory()[i].kind);
    EXPECT_EQ(read[i].mount.size(), robot.trajectory()[i].mount.size());
    EXPECT_EQ(read[i].opening, robot.trajectory()[i].opening);
  }
  const std::vector<Eigen::Vector3d> path = ToolPath(robot.robot(), read);
  ASSERT_FALSE(path.empty());
  const auto lowered = std::find_if(read.begin(), read.end(), [](const Motion& m) {
    return m.label == "place 013_apple: lower";
  });
  ASSERT_NE(lowered, read.end());
  std::vector<Motion> upto(read.begin(), lowered + 1);
  const Eigen::Vector3d release = ToolPath(robot.robot(), upto).back();
  EXPECT_LT((release.head<2>() - Eigen::Vector2d(0.65, -0.2)).norm(), 0.06) << release.transpose();
}

// A board 0.7 m tall stands across the middle of the table between the robot's start and an
// apple 0.55 m from its arm's base, well within its reach: that stand is blocked, so the base
// drives to another stand and picks it from there; without driving the pick fails.
TEST(MotionExecutor, ABlockedStandForcesAMove) {
  const std::string json = R"({"version": 1, "table": {"size": [0.9, 1.0]},
      "objects": [{"id": "013_apple", "position": [0.0, 0.0, 0.0]},
                  {"id": "board", "class": "custom", "position": [-0.1, 0.0, 0.0],
                   "shape": {"box": [0.03, 0.36, 0.7]}}]})";
  scene::Scene kept = scene::ParseScene(json);
  ExecutorOptions stay;
  stay.drive = false;
  MotionExecutor fixed(MobileAt(kept), stay);
  EXPECT_FALSE(fixed.Pick(kept, "013_apple").ok());

  scene::Scene scene = scene::ParseScene(json);
  MotionExecutor robot(MobileAt(scene), {});
  const Stand start = robot.stand();
  const execution::Outcome picked = robot.Pick(scene, "013_apple");
  ASSERT_TRUE(picked.ok()) << picked.reason;
  EXPECT_GE(robot.base_moves(), 1);
  const Stand now = robot.stand();
  EXPECT_GT(std::hypot(now.x - start.x, now.y - start.y), 0.2);
  // Off the table, facing it.
  EXPECT_TRUE(std::abs(now.x) > 0.45 || std::abs(now.y) > 0.5) << now.x << " " << now.y;
}

// The default robot accepts every scene: the shipped ones and 200 random ones on tables from
// 0.6 x 0.4 to 1.6 x 0.9 m. Its base stands beside the table, off its top, and nothing on the
// table touches it at home.
TEST(MotionExecutor, TheMobileRobotStandsBesideEveryTable) {
  std::vector<scene::Scene> scenes;
  for (const char* name : {"fruits.json", "breakfast.json", "cluttered.json"}) {
    scenes.push_back(scene::ReadSceneFile(std::string(PLACEWISE_SOURCE_DIR) + "/scenes/" + name));
  }
  testing::RandomScenes random(12);
  testing::RandomSceneOptions options;
  options.min_table = {0.6, 0.4};
  options.max_table = {1.6, 0.9};
  for (int i = 0; i < 200; ++i) scenes.push_back(random.Scene(options));
  for (const scene::Scene& scene : scenes) {
    const MotionExecutor robot(MobileAt(scene), {});
    const scene::Polygon2 top =
        scene::RectanglePolygon(-0.5 * scene.table.size, 0.5 * scene.table.size);
    EXPECT_GT(scene::SignedDistance(robot.robot().BaseFootprint(), top), 0.0)
        << scene.table.size.transpose();
    EXPECT_EQ(robot.Collision(scene, robot.robot().home()), "") << scene.table.size.transpose();
  }
}

// An object no grasp fits is said to be so, wherever the robot might stand.
TEST(MotionExecutor, TheMobileRobotSaysWhatTheGripperCannotHold) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [-0.2, 0.0, 0.0]},
                  {"id": "box", "class": "custom", "position": [0.2, 0.1, 0.0],
                   "shape": {"box": [0.3, 0.3, 0.3]}}]})");
  MotionExecutor robot(MobileAt(scene), {});
  const execution::Outcome out = robot.Pick(scene, "box");
  EXPECT_EQ(out.status, execution::Outcome::Status::kFailed);
  EXPECT_THAT(out.reason, HasSubstr("too large for the gripper"));
  EXPECT_EQ(robot.base_moves(), 0);
}

// With driving off, the mobile robot is a fixed arm: what its stand cannot reach is out of reach.
TEST(MotionExecutor, WithoutDrivingTheStandIsKept) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [1.6, 0.9]},
      "objects": [{"id": "013_apple", "position": [0.65, 0.2, 0.0]}]})");
  ExecutorOptions options;
  options.drive = false;
  MotionExecutor robot(MobileAt(scene), options);
  EXPECT_FALSE(robot.mobile());
  EXPECT_FALSE(robot.CanPick(scene, "013_apple"));
  const execution::Outcome picked = robot.Pick(scene, "013_apple");
  EXPECT_EQ(picked.status, execution::Outcome::Status::kUnreachable);
  EXPECT_EQ(robot.base_moves(), 0);
  EXPECT_TRUE(robot.trajectory().empty());
}

// Every sample of every motion within the joint limits and the velocity limits.
void ExpectWithinLimits(const RobotModel& robot, const std::vector<Motion>& motions) {
  for (const Motion& m : motions) {
    ASSERT_FALSE(m.trajectory.positions.empty()) << m.label;
    for (std::size_t i = 0; i < m.trajectory.positions.size(); ++i) {
      EXPECT_TRUE(robot.WithinLimits(m.trajectory.positions[i], 1e-6)) << m.label << " #" << i;
      if (i > 0) {
        const double dt = m.trajectory.times[i] - m.trajectory.times[i - 1];
        ASSERT_GT(dt, 0.0) << m.label;
        const Eigen::VectorXd v =
            (m.trajectory.positions[i] - m.trajectory.positions[i - 1]).cwiseAbs() / dt;
        EXPECT_TRUE((v.array() <= robot.max_velocity().array() * 1.02 + 1e-6).all())
            << m.label << " #" << i;
      }
    }
  }
}

// ---- Grasps --------------------------------------------------------------------------------

TEST(Grasps, SmallObjectsFromTheTopAcrossTheirNarrowSide) {
  const scene::Scene scene = Breakfast();
  const scene::Object& apple = *scene.Find("013_apple");
  const std::vector<Grasp> grasps = GraspsFor(apple, 0.08);
  ASSERT_FALSE(grasps.empty());
  EXPECT_EQ(grasps.front().kind, "top");
  // The first is straight down, closing across the apple.
  const Eigen::Matrix3d r = grasps.front().tcp_in_object.linear();
  EXPECT_NEAR(r.col(2).z(), -1.0, 1e-9);
  EXPECT_NEAR(grasps.front().width, std::min(apple.shape.size.x(), apple.shape.size.y()), 1e-9);
  for (const Grasp& g : grasps) {
    EXPECT_LE(g.width + 0.004, 0.08 + 1e-12);
    // Proper frames: orthonormal, right-handed.
    EXPECT_TRUE((g.tcp_in_object.linear().transpose() * g.tcp_in_object.linear())
                    .isApprox(Eigen::Matrix3d::Identity(), 1e-9));
    EXPECT_NEAR(g.tcp_in_object.linear().determinant(), 1.0, 1e-9);
  }
  // Tilted variants lean the approach by the configured angle.
  const bool tilted = std::any_of(grasps.begin(), grasps.end(), [](const Grasp& g) {
    return std::abs(std::acos(-g.tcp_in_object.linear().col(2).z()) - 0.5) < 1e-9;
  });
  EXPECT_TRUE(tilted);
  // The banana's box is wider than the gripper; its annotated grasp holds it across its body.
  const std::vector<Grasp> banana = GraspsFor(*scene.Find("011_banana"), 0.08);
  ASSERT_FALSE(banana.empty());
  EXPECT_EQ(banana.front().kind, "annotated");
}

// A flat object is held on its sides with the fingertips above the table, not in it: the TCP
// stands at least the fingertips' reach beyond it plus their clearance over the object's bottom.
// The mobile robot picks the scissors (1.6 cm high) that way.
TEST(Grasps, FlatObjectsKeepTheFingertipsAboveTheTable) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [1.0, 0.6]},
      "objects": [{"id": "037_scissors", "position": [0.08, 0.16, 0.0]}]})");
  const scene::Object& scissors = *scene.Find("037_scissors");
  ASSERT_LT(scissors.height(), 0.02);
  const GraspOptions options;
  const std::vector<Grasp> grasps = GraspsFor(scissors, 0.14, options);
  ASSERT_FALSE(grasps.empty());
  for (const Grasp& g : grasps) {
    if (g.kind != "top") continue;
    const Eigen::Vector3d tip = g.tcp_in_object *
                                Eigen::Vector3d(0.0, 0.0, options.fingertip_beyond_tcp);
    EXPECT_GE(tip.z(), options.fingertip_clearance - 1e-9) << g.kind;
    EXPECT_LE(g.tcp_in_object.translation().z(), scissors.height() + 1e-12);
  }
  MotionExecutor robot(MobileAt(scene), {});
  const execution::Outcome picked = robot.Pick(scene, "037_scissors");
  EXPECT_TRUE(picked.ok()) << picked.reason;
}

TEST(Grasps, TallFromTheSidePlatesByTheRimMugAnnotated) {
  const scene::Scene scene = Breakfast();
  const std::vector<Grasp> box = GraspsFor(*scene.Find("003_cracker_box"), 0.08);
  ASSERT_FALSE(box.empty());
  EXPECT_TRUE(std::any_of(box.begin(), box.end(), [](const Grasp& g) { return g.kind == "side"; }));
  const std::vector<Grasp> plate = GraspsFor(*scene.Find("029_plate"), 0.08);
  ASSERT_FALSE(plate.empty());
  for (const Grasp& g : plate) EXPECT_EQ(g.kind, "rim");
  const scene::Object mug = scene.NewObject("025_mug", "025_mug");
  const std::vector<Grasp> mug_grasps = GraspsFor(mug, 0.08);
  ASSERT_FALSE(mug_grasps.empty());
  EXPECT_EQ(mug_grasps.front().kind, "annotated");
  // Nothing fits a gripper that opens 2 cm (the banana's body is wider).
  EXPECT_TRUE(GraspsFor(*scene.Find("011_banana"), 0.02).empty());
}

// An elliptic cylinder (the marker: 2.1 x 12 cm) is grasped across its axes, where parallel
// fingers hold it without twisting it, and collides as its ellipse, not as the 12 cm disc around
// it: a marker lying 5 cm beside another is picked.
TEST(Grasps, AnEllipticCylinderIsGraspedAndCollidesAsItsEllipse) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.7, 0.5]},
      "objects": [{"id": "040_large_marker", "position": [-0.02, 0.15, 0.0]},
                  {"id": "marker_blue", "class": "040_large_marker", "position": [0.03, 0.15, 0.0]}]})");
  const scene::Object& marker = *scene.Find("040_large_marker");
  ASSERT_EQ(marker.shape.kind, scene::ShapeKind::kCylinder);
  const std::vector<Grasp> grasps = GraspsFor(marker, 0.14);
  ASSERT_FALSE(grasps.empty());
  for (const Grasp& g : grasps) {
    const Eigen::Vector3d closing = g.tcp_in_object.linear().col(1);
    const bool across_x = std::abs(std::abs(closing.x()) - 1.0) < 1e-9;
    const bool across_y = std::abs(std::abs(closing.y()) - 1.0) < 1e-9;
    ASSERT_TRUE(across_x || across_y) << g.kind;
    EXPECT_NEAR(g.width, across_x ? marker.shape.size.x() : marker.shape.size.y(), 1e-9);
  }
  EXPECT_NEAR(grasps.front().width, marker.shape.size.x(), 1e-9);  // the narrow side first
  MotionExecutor robot(MobileAt(scene), {});
  EXPECT_TRUE(robot.CanPick(scene, "040_large_marker"));
  const execution::Outcome picked = robot.Pick(scene, "040_large_marker");
  EXPECT_TRUE(picked.ok()) << picked.reason;
}

// The power drill and the extra large clamp are wider than any stroke across their boxes; the
// catalog's handle grasps hold them, and the robot picks both.
TEST(Grasps, TheDrillAndTheLargeClampAreHeldByTheirHandles) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [1.0, 0.6]},
      "objects": [{"id": "035_power_drill", "position": [-0.1, -0.15, 0.0]},
                  {"id": "052_extra_large_clamp", "position": [0.2, 0.12, 0.0]}]})");
  for (const std::string id : {"035_power_drill", "052_extra_large_clamp"}) {
    const scene::Object& tool = *scene.Find(id);
    ASSERT_GT(std::min(tool.shape.size.x(), tool.shape.size.y()), 0.14) << id;
    const std::vector<Grasp> grasps = GraspsFor(tool, 0.14);
    ASSERT_FALSE(grasps.empty()) << id;
    for (const Grasp& g : grasps) {
      EXPECT_EQ(g.kind, "annotated") << id;
      EXPECT_LE(g.width, 0.05) << id;
    }
  }
  MotionExecutor robot(MobileAt(scene), {});
  const execution::Outcome drill = robot.Pick(scene, "035_power_drill");
  ASSERT_TRUE(drill.ok()) << drill.reason;
  const execution::Outcome put = robot.Place(scene, {0.3, -0.15, 0.0}, 0.0);
  ASSERT_TRUE(put.ok()) << put.reason;
  ASSERT_NE(scene.Find("035_power_drill"), nullptr);
  EXPECT_NEAR(scene.Find("035_power_drill")->position.x(), 0.3, 1e-3);
  const execution::Outcome clamp = robot.Pick(scene, "052_extra_large_clamp");
  EXPECT_TRUE(clamp.ok()) << clamp.reason;
}

// A banana lying on a plate beside an apple: held across its body straight, the 0.2 m hand
// touches the apple; turned 0.5 rad about the vertical it swings clear, and the pick succeeds.
TEST(Grasps, ARoundedBodyIsAlsoHeldTurnedPastItsNeighbour) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [-0.1, -0.05, 0.0]},
                  {"id": "011_banana", "position": [-0.1, -0.1, 0.0267], "yaw": 1.5708},
                  {"id": "013_apple", "position": [-0.1, 0.01, 0.0267]}]})");
  const std::vector<Grasp> grasps = GraspsFor(*scene.Find("011_banana"), 0.14);
  const GraspOptions options;
  const bool turned = std::any_of(grasps.begin(), grasps.end(), [&](const Grasp& g) {
    const Eigen::Vector3d closing = g.tcp_in_object.linear().col(1);
    return g.kind == "annotated" && std::abs(std::abs(closing.y()) -
                                             std::sin(options.rounded_turn)) < 1e-9;
  });
  EXPECT_TRUE(turned);
  GraspOptions straight_only = options;
  straight_only.rounded_turn = 0.0;
  ExecutorOptions straight;
  straight.grasps = straight_only;
  straight.grasps.tilts.clear();
  straight.drive = false;
  ExecutorOptions here;
  here.drive = false;
  scene::Scene copy = scene;
  MotionExecutor without(MobileAt(copy), straight);
  EXPECT_FALSE(without.Pick(copy, "011_banana").ok());
  MotionExecutor robot(MobileAt(scene), here);
  const execution::Outcome picked = robot.Pick(scene, "011_banana");
  EXPECT_TRUE(picked.ok()) << picked.reason;
}

// The mobile robot orders the grasps of a far object by its shoulder (not by its base, 0.33 m
// lower and 0.26 m further back): a mustard bottle within comfortable reach is taken from the
// top, straight down, as the grasps come, so the hand stays above its neighbours when it is
// put down beside a taller box.
TEST(MotionExecutor, TheMobileRobotTakesATallBottleFromTheTop) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [1.4, 0.8]},
      "objects": [{"id": "006_mustard_bottle", "position": [-0.3, -0.02, 0.0]},
                  {"id": "004_sugar_box", "position": [-0.05, 0.28, 0.0]}]})");
  MotionExecutor robot(MobileAt(scene), {});
  const execution::Outcome picked = robot.Pick(scene, "006_mustard_bottle");
  ASSERT_TRUE(picked.ok()) << picked.reason;
  ASSERT_TRUE(robot.held_grasp().has_value());
  EXPECT_EQ(robot.held_grasp()->kind, "top");
  EXPECT_NEAR(robot.held_grasp()->tcp_in_object.linear().col(2).z(), -1.0, 1e-9);
  const execution::Outcome put = robot.Place(scene, {-0.05, 0.16, 0.0}, 0.0);
  EXPECT_TRUE(put.ok()) << put.reason;
}

// A plum inside a bowl, 2 mm from an orange and over the bowl's modelled wall: the closed
// fingers slide up the wall and the plum past the orange as it is lifted straight out.
TEST(MotionExecutor, AFruitIsLiftedOutOfABowlPastItsNeighbour) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [1.0, 0.7]},
      "objects": [{"id": "024_bowl", "position": [-0.2, 0.15, 0.0]},
                  {"id": "017_orange", "position": [-0.1993, 0.1495, 0.005]},
                  {"id": "018_plum", "position": [-0.2525, 0.1125, 0.005]}]})");
  ASSERT_EQ(scene.RestingOn(*scene.Find("018_plum")).kind, scene::Resting::Kind::kInside);
  MotionExecutor robot(MobileAt(scene), {});
  const execution::Outcome picked = robot.Pick(scene, "018_plum");
  EXPECT_TRUE(picked.ok()) << picked.reason;
  EXPECT_EQ(scene.Find("018_plum"), nullptr);
  EXPECT_NE(scene.Find("017_orange"), nullptr);
}

// When no stand will do, the reason is what stops the pick, not "out of reach": a lemon deep in
// a mug leaves no room for the fingers.
TEST(MotionExecutor, WhatNoStandCanDoIsSaidWithItsCause) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [1.0, 0.7]},
      "objects": [{"id": "025_mug", "position": [0.33, 0.15, 0.0]},
                  {"id": "014_lemon", "position": [0.3147, 0.149, 0.0063]}]})");
  MotionExecutor robot(MobileAt(scene), {});
  const execution::Outcome picked = robot.Pick(scene, "014_lemon");
  ASSERT_FALSE(picked.ok());
  EXPECT_THAT(picked.reason, HasSubstr("025_mug"));
  EXPECT_THAT(picked.reason, HasSubstr("from the best stand"));
  EXPECT_EQ(robot.base_moves(), 0);
  EXPECT_TRUE(robot.trajectory().empty());
  EXPECT_NE(scene.Find("014_lemon"), nullptr);
}

// A flat object is first held as high as the fingertips still pass its middle by 2 mm, so the
// hand clears a neighbour just taller than the usual grasp allows: the marker (1.9 cm) goes
// down 2.5 cm beside the power drill (5.7 cm), where the hand of the lower grasp touches it.
TEST(Grasps, AFlatObjectIsHeldHighEnoughToPassOverANeighbour) {
  const std::string json = R"({"version": 1, "table": {"size": [1.0, 0.6]},
      "objects": [{"id": "035_power_drill", "position": [-0.1, -0.17, 0.0]},
                  {"id": "040_large_marker", "position": [0.28, -0.12, 0.0]}]})";
  const GraspOptions options;
  scene::Scene scene = scene::ParseScene(json);
  const scene::Object& marker = *scene.Find("040_large_marker");
  const std::vector<Grasp> grasps = GraspsFor(marker, 0.14, options);
  ASSERT_FALSE(grasps.empty());
  const double tip = grasps.front().tcp_in_object.translation().z() - options.fingertip_beyond_tcp;
  EXPECT_NEAR(tip, 0.5 * marker.height() - options.middle_overlap, 1e-9);
  // Beside the drill: its +x face at -0.008, the marker's centre 3.55 cm off it; the fingers
  // close along x, and the hand, 0.2 m long that way, reaches 7 cm over the drill's top.
  const Eigen::Vector3d beside(-0.008 + 0.0355, -0.1725, 0.0);
  auto places = [&](const GraspOptions& grasp_options) {
    scene::Scene s = scene::ParseScene(json);
    ExecutorOptions executor;
    executor.grasps = grasp_options;
    executor.regrasps = 0;  // the grasp taken at the pick is the one it is put down with
    MotionExecutor robot(MobileAt(s), executor);
    const execution::Outcome picked = robot.Pick(s, "040_large_marker");
    EXPECT_TRUE(picked.ok()) << picked.reason;
    return picked.ok() && robot.Place(s, beside, 0.0).ok();
  };
  EXPECT_TRUE(places(options));
  GraspOptions low_only = options;
  low_only.middle_overlap = 1.0;  // no high variant
  EXPECT_FALSE(places(low_only));
}

// A gelatin box goes on a plate beside a tuna can. Held across its narrow side (as it was
// picked), the fingers at the release would meet the can; held across the other side they would
// not. Without regrasps that is the end; with them the robot puts the box back where it was,
// takes it the other way, and places it, the extra motions labelled "regrasp".
TEST(MotionExecutor, AnObjectHeldTheWrongWayIsPutBackAndTakenAgain) {
  const std::string json = R"({"version": 1, "table": {"size": [1.0, 0.8]},
      "objects": [{"id": "029_plate", "position": [0.3, 0.0, 0.0]},
                  {"id": "007_tuna_fish_can", "position": [0.2986, 0.0, 0.0267]},
                  {"id": "009_gelatin_box", "position": [0.3, -0.25, 0.0]}]})";
  const Eigen::Vector3d place(0.374, -0.0632, 0.0267);
  const double yaw = -0.654;
  auto run = [&](int regrasps, scene::Scene& scene) {
    ExecutorOptions options;
    options.regrasps = regrasps;
    auto robot = std::make_unique<MotionExecutor>(MobileAt(scene), options);
    const execution::Outcome picked = robot->Pick(scene, "009_gelatin_box");
    EXPECT_TRUE(picked.ok()) << picked.reason;
    return robot;
  };
  scene::Scene without_scene = scene::ParseScene(json);
  auto without = run(0, without_scene);
  EXPECT_FALSE(without->CanPlace(without_scene, place, yaw));
  EXPECT_FALSE(without->Place(without_scene, place, yaw).ok());
  EXPECT_TRUE(without_scene.held.has_value());  // a failed place keeps it in the hand

  scene::Scene scene = scene::ParseScene(json);
  auto robot = run(4, scene);
  EXPECT_TRUE(robot->CanPlace(scene, place, yaw));
  const execution::Outcome put = robot->Place(scene, place, yaw);
  ASSERT_TRUE(put.ok()) << put.reason;
  EXPECT_EQ(robot->regrasps(), 1);
  EXPECT_FALSE(scene.held.has_value());
  const scene::Object* box = scene.Find("009_gelatin_box");
  ASSERT_NE(box, nullptr);
  EXPECT_NEAR((box->position - place).norm(), 0.0, 1e-3);
  int regrasp_motions = 0;
  for (const Motion& m : robot->trajectory()) {
    if (m.label.rfind("regrasp: ", 0) == 0) ++regrasp_motions;
  }
  EXPECT_EQ(regrasp_motions, 8);  // put down (4 motions), taken again (4)
  ExpectWithinLimits(robot->robot(), robot->trajectory());
}

// ---- The executor ----------------------------------------------------------------------------

TEST(MotionExecutor, PickAndPlaceMoveTheObjectAndEveryMotionIsChecked) {
  scene::Scene scene = Breakfast();
  const scene::Scene before = scene;
  MotionExecutor arm(MountedPanda(scene), {});
  const MotionExecutor fresh(MountedPanda(scene), {});
  const execution::Outcome picked = arm.Pick(scene, "013_apple");
  ASSERT_TRUE(picked.ok()) << picked.reason;
  ASSERT_TRUE(scene.held);
  EXPECT_EQ(scene.held->id, "013_apple");
  EXPECT_EQ(scene.Find("013_apple"), nullptr);
  // To the pre-grasp, the approach, the gripper closing, the lift.
  ASSERT_EQ(arm.trajectory().size(), 4u);
  EXPECT_EQ(arm.trajectory()[2].kind, "gripper");
  EXPECT_GT(arm.trajectory()[2].opening.front(), arm.trajectory()[2].opening.back());
  ExpectWithinLimits(arm.robot(), arm.trajectory());
  // The transit to the pre-grasp touches nothing, sample by sample.
  for (const Eigen::VectorXd& q : arm.trajectory()[0].trajectory.positions) {
    ASSERT_EQ(fresh.Collision(before, q), "");
  }
  // At the end of the approach the TCP is at the grasp.
  ASSERT_TRUE(arm.held_grasp());
  const Eigen::Isometry3d grasp =
      ObjectPose(*before.Find("013_apple")) * arm.held_grasp()->tcp_in_object;
  const Eigen::Isometry3d reached =
      arm.robot().ToolPose(arm.trajectory()[1].trajectory.positions.back());
  EXPECT_LT(PositionError(grasp, reached), 1e-3);
  EXPECT_LT(AngleError(grasp, reached), 0.01);

  // Place it to the left of the plate, where the solver says.
  const constraints::ConstraintSet set =
      language::ParsePlacementPhrase("to the left of the plate", scene, "013_apple");
  const solver::PlacementResult where = solver::PlacementSolver().Solve(scene, set);
  ASSERT_TRUE(where.placed());
  const execution::Outcome placed = arm.Place(scene, where.position(), where.pose.yaw);
  ASSERT_TRUE(placed.ok()) << placed.reason;
  EXPECT_FALSE(scene.held);
  const scene::Object* apple = scene.Find("013_apple");
  ASSERT_NE(apple, nullptr);
  EXPECT_LT((apple->position - where.position()).norm(), 1e-9);
  EXPECT_TRUE(constraints::HoldsInScene(scene, set));
  EXPECT_NO_THROW(scene::ParseScene(scene::WriteScene(scene)));
  // ... then the transport, the lowering, the gripper opening, the retreat.
  EXPECT_EQ(arm.trajectory().size(), 8u);
  EXPECT_EQ(arm.trajectory()[6].kind, "gripper");
  EXPECT_LT(arm.trajectory()[6].opening.front(), arm.trajectory()[6].opening.back());
  ExpectWithinLimits(arm.robot(), arm.trajectory());

  // The trajectory round-trips through its JSON.
  const std::vector<Motion> read =
      ParseTrajectoryJson(TrajectoryJson(arm.robot(), arm.trajectory()), arm.robot());
  ASSERT_EQ(read.size(), arm.trajectory().size());
  EXPECT_EQ(read[2].label, arm.trajectory()[2].label);
  EXPECT_TRUE(read[2].trajectory.positions.back().isApprox(
      arm.trajectory()[2].trajectory.positions.back(), 1e-9));
}

TEST(MotionExecutor, OutOfReachIsSaid) {
  // A 3 m table: the far end is well beyond a Panda at the near edge.
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [3.0, 0.8]},
      "objects": [{"id": "013_apple", "position": [1.3, 0.2, 0.0]}]})");
  MotionExecutor arm(MountedPanda(scene), {});
  const execution::Outcome out = arm.Pick(scene, "013_apple");
  EXPECT_EQ(out.status, execution::Outcome::Status::kUnreachable);
  EXPECT_EQ(out.reason, "013_apple is out of reach");
  EXPECT_FALSE(scene.held);
  EXPECT_TRUE(arm.trajectory().empty());
}

TEST(MotionExecutor, ABoxedInObjectCannotBeGrasped) {
  // A pen of four tall walls 4 mm around the apple: no finger gets in, from any side.
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "013_apple", "position": [0.0, 0.0, 0.0]},
        {"id": "wall_front", "class": "custom", "shape": {"box": [0.02, 0.14, 0.2]}, "position": [0.052, 0.0, 0.0]},
        {"id": "wall_back", "class": "custom", "shape": {"box": [0.02, 0.14, 0.2]}, "position": [-0.052, 0.0, 0.0]},
        {"id": "wall_left", "class": "custom", "shape": {"box": [0.08, 0.02, 0.2]}, "position": [0.0, 0.052, 0.0]},
        {"id": "wall_right", "class": "custom", "shape": {"box": [0.08, 0.02, 0.2]}, "position": [0.0, -0.052, 0.0]}]})");
  MotionExecutor arm(MountedPanda(scene), {});
  const execution::Outcome out = arm.Pick(scene, "013_apple");
  EXPECT_EQ(out.status, execution::Outcome::Status::kNoPath) << out.reason;
  EXPECT_THAT(out.reason, HasSubstr("every grasp of 013_apple collides"));
  EXPECT_FALSE(scene.held);
}

TEST(MotionExecutor, PlansAroundAWall) {
  // A wall 0.6 m high between the arm's start and the apple: the straight joint-space move is
  // blocked, the planner goes around it.
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "013_apple", "position": [0.0, 0.23, 0.0]},
        {"id": "wall", "class": "custom", "shape": {"box": [0.3, 0.02, 0.6]},
         "position": [-0.2, 0.15, 0.0]}]})");
  const scene::Scene before = scene;
  MotionExecutor arm(MountedPanda(scene), {});
  const MotionExecutor fresh(MountedPanda(scene), {});
  const execution::Outcome out = arm.Pick(scene, "013_apple");
  ASSERT_TRUE(out.ok()) << out.reason;
  const std::vector<Eigen::VectorXd>& transit = arm.trajectory()[0].trajectory.positions;
  const auto valid = [&](const Eigen::VectorXd& q) { return fresh.Collision(before, q).empty(); };
  EXPECT_FALSE(PathValid({transit.front(), transit.back()}, valid, 0.01))
      << "the straight move should be blocked, or this test proves nothing";
  for (const Eigen::VectorXd& q : transit) ASSERT_EQ(fresh.Collision(before, q), "");
}

TEST(MotionExecutor, CanPlaceAnswersForTheHeldObject) {
  scene::Scene scene = Breakfast();
  MotionExecutor arm(MountedPanda(scene), {});
  EXPECT_FALSE(arm.CanPlace(scene, {0.1, 0.2, 0.0}, 0.0));  // nothing held
  ASSERT_TRUE(arm.Pick(scene, "013_apple").ok());
  EXPECT_TRUE(arm.CanPlace(scene, {0.1, 0.2, 0.0}, 0.0));
  scene::Scene far = scene;
  far.table.size = {3.0, 0.8};
  EXPECT_FALSE(arm.CanPlace(far, {1.3, 0.2, 0.0}, 0.0));
}

TEST(MotionExecutor, GraspSlipIsInjectedWithItsSeed) {
  scene::Scene scene = Breakfast();
  ExecutorOptions options;
  options.grasp_slip_probability = 1.0;
  MotionExecutor arm(MountedPanda(scene), options);
  const execution::Outcome out = arm.Pick(scene, "013_apple");
  EXPECT_EQ(out.status, execution::Outcome::Status::kFailed);
  EXPECT_EQ(out.reason, "grasp of 013_apple failed: it slipped out of the gripper");
  EXPECT_FALSE(scene.held);
  EXPECT_NE(scene.Find("013_apple"), nullptr);
}

TEST(MotionExecutor, AnObjectHeldFromTheStartIsPlaced) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]}],
      "held": {"id": "013_apple"}})");
  MotionExecutor arm(MountedPanda(scene), {});
  EXPECT_TRUE(arm.CanPlace(scene, {0.05, 0.0, scene.Find("029_plate")->top()}, 0.0));
  const execution::Outcome out = arm.Place(scene, {0.05, 0.0, scene.Find("029_plate")->top()}, 0.0);
  ASSERT_TRUE(out.ok()) << out.reason;
  EXPECT_FALSE(scene.held);
  EXPECT_EQ(scene.RestingOn(*scene.Find("013_apple")).id, "029_plate");
}

// ---- Through the agent's tools ---------------------------------------------------------------

TEST(ArmTools, ObservationsNameTheReason) {
  scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [3.0, 0.8]},
      "objects": [{"id": "013_apple", "position": [1.3, 0.2, 0.0]},
                  {"id": "011_banana", "position": [-1.1, 0.0, 0.0]}]})");
  MotionExecutor arm(MountedPanda(scene), {});
  agent::PhraseReasoner reasoner;
  agent::World world(scene, arm, reasoner);
  const agent::ToolBox tools;
  agent::ToolResult r = tools.Run(world, "pick_object", "apple");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.observation, "Cannot pick up 013_apple: 013_apple is out of reach.");
  r = tools.Run(world, "pick_object", "banana");
  ASSERT_TRUE(r.ok) << r.observation;
  // Far from the apple: only the reachable part of the far region will do.
  r = tools.Run(world, "place_object", "next to the apple");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.observation, HasSubstr("the arm cannot reach or let go of"));
  EXPECT_TRUE(world.scene().held);
  r = tools.Run(world, "release_object", "");
  EXPECT_TRUE(r.ok) << r.observation;
  const scene::Object* banana = world.scene().Find("011_banana");
  ASSERT_NE(banana, nullptr);
  EXPECT_LT((banana->position.head<2>() - arm.robot().base_pose().translation().head<2>()).norm(),
            1.0);
}

TEST(ArmTools, AFifthFruitIsLetGoAboveThePileInTheBowl) {
  // Four fruits in the bowl leave no room for the fingers beside a fifth: it is let go just
  // above the fruits around its place, and lands where the solver put it.
  const scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "024_bowl", "position": [0.1, 0.0, 0.0]},
                  {"id": "011_banana", "position": [-0.25, 0.2, 0.0]},
                  {"id": "013_apple", "position": [0.0, -0.2, 0.0]},
                  {"id": "017_orange", "position": [0.22, -0.2, 0.0]},
                  {"id": "014_lemon", "position": [0.18, 0.22, 0.0]},
                  {"id": "018_plum", "position": [0.02, 0.2, 0.0]}]})");
  MotionExecutor arm(MountedPanda(scene), {});
  agent::PhraseReasoner reasoner;
  agent::World world(scene, arm, reasoner);
  agent::OfflinePolicy policy;
  const agent::PlanOutcome outcome = agent::RunAgent("make a bowl of fruits", world, policy, {});
  ASSERT_EQ(outcome.status, agent::PlanOutcome::Status::kDone) << outcome.final_answer;
  for (const char* fruit : {"011_banana", "013_apple", "017_orange", "014_lemon", "018_plum"}) {
    EXPECT_TRUE(constraints::HoldsInScene(
        outcome.scene, language::ParsePlacementPhrase("inside 024_bowl", outcome.scene, fruit)))
        << fruit;
  }
  // The last place let go higher than the plum's bottom: above the fruits beside it.
  const Motion& lower = arm.trajectory()[arm.trajectory().size() - 3];
  ASSERT_EQ(lower.label, "place 018_plum: lower");
  const scene::Object& plum = *outcome.scene.Find("018_plum");
  const Eigen::Isometry3d released = arm.robot().ToolPose(lower.trajectory.positions.back());
  EXPECT_GT(released.translation().z(), plum.position.z() + plum.height() / 2 + 0.005);
}

}  // namespace
}  // namespace placewise::arm
