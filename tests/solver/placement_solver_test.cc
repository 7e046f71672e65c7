#include <placewise/solver/placement_solver.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <numbers>

#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>
#include "tests/solver/solver_test_util.h"

namespace placewise::solver {
namespace {

using constraints::Constraint;
using constraints::ConstraintSet;
using constraints::Frame;
using constraints::Region;
using constraints::Relation;
using testing::ExpectValidPlacement;
using ::testing::HasSubstr;

scene::Scene Breakfast() {
  return scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [
      {"id": "029_plate", "position": [0.05, 0.0, 0.0]},
      {"id": "011_banana", "position": [-0.25, -0.18, 0.0], "yaw": 0.3},
      {"id": "013_apple", "position": [0.3, 0.18, 0.0]},
      {"id": "024_bowl", "position": [-0.25, 0.17, 0.0]},
      {"id": "003_cracker_box", "position": [0.33, -0.2, 0.0]}],
    "held": null})");
}

double GapTo(const scene::Scene& scene, const std::string& object, const PlacementResult& r,
             const std::string& reference) {
  const scene::Object placed =
      scene.Find(object) ? *scene.Find(object) : scene::MakeObject(object, object);
  return scene::SignedDistance(
      scene::Transformed(placed.model->footprint, r.pose.x, r.pose.y, r.pose.yaw),
      scene.Find(reference)->Footprint());
}

TEST(PlacementSolver, EveryRelationHoldsWithoutCollision) {
  const scene::Scene scene = Breakfast();
  const PlacementSolver solver;
  const std::vector<ConstraintSet> requests = {
      ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kLeftOf, {"029_plate"})}),
      ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kRightOf, {"029_plate"})}),
      ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kInFrontOf, {"029_plate"})}),
      ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kBehind, {"029_plate"})}),
      ConstraintSet::For("025_mug",
                         {Constraint::Relative(Relation::kLeftOf, {"029_plate"}, Frame::kUser)}),
      ConstraintSet::For("025_mug",
                         {Constraint::Relative(Relation::kBehind, {"011_banana"}, Frame::kObject)}),
      ConstraintSet::For("017_orange", {Constraint::Relative(Relation::kNextTo, {"013_apple"})}),
      ConstraintSet::For("017_orange",
                         {Constraint::Relative(Relation::kNear, {"013_apple", "011_banana"})}),
      ConstraintSet::For("017_orange", {Constraint::Relative(Relation::kFarFrom, {"024_bowl"})}),
      ConstraintSet::For("017_orange", {Constraint::Relative(Relation::kOnTopOf, {"029_plate"})}),
      ConstraintSet::For("017_orange", {Constraint::Relative(Relation::kInside, {"024_bowl"})}),
      ConstraintSet::For("017_orange",
                         {Constraint::Relative(Relation::kOnTopOf, {"003_cracker_box"})}),
      ConstraintSet::For("025_mug",
                         {Constraint::Relative(Relation::kBetween, {"029_plate", "011_banana"})}),
      ConstraintSet::For("025_mug", {Constraint::InRegion(Region::kCenter)}),
      ConstraintSet::For("025_mug", {Constraint::InRegion(Region::kLeftSide)}),
      ConstraintSet::For("025_mug", {Constraint::InRegion(Region::kFrontSide)}),
      ConstraintSet::For("025_mug", {Constraint::InRegion(Region::kAnywhere)}),
      ConstraintSet::For("013_apple", {Constraint::Relative(Relation::kLeftOf, {"029_plate"}),
                                       Constraint::Relative(Relation::kNear, {"024_bowl"})}),
      ConstraintSet::For("011_banana", {Constraint::Relative(Relation::kBehind, {"029_plate"})}),
      ConstraintSet::For("025_mug", {}),
      ConstraintSet::For("025_mug", {Constraint::At({-0.1, -0.2}, 0.02)}),
      ConstraintSet::For("017_orange",
                         {Constraint::Relative(Relation::kNear, {"024_bowl"}),
                          Constraint::Relative(Relation::kInside, {"024_bowl"}).Not()}),
      ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kLeftOf, {"029_plate"}),
                                     Constraint::Relative(Relation::kNextTo, {"029_plate"}).Not()}),
  };
  for (const ConstraintSet& set : requests) {
    SCOPED_TRACE(constraints::WriteConstraintSet(set));
    const PlacementResult result = solver.Solve(scene, set);
    ExpectValidPlacement(scene, set, result);
  }
}

TEST(PlacementSolver, NegationsAndPointsAreHonoured) {
  const scene::Scene scene = Breakfast();
  const PlacementSolver solver;
  // Left of the plate but not next to it: a gap beyond next_to's 0.10 m.
  const ConstraintSet apart = ConstraintSet::For(
      "025_mug", {Constraint::Relative(Relation::kLeftOf, {"029_plate"}),
                  Constraint::Relative(Relation::kNextTo, {"029_plate"}).Not()});
  const PlacementResult a = solver.Solve(scene, apart);
  ASSERT_TRUE(a.placed()) << a.message;
  EXPECT_GT(GapTo(scene, "025_mug", a, "029_plate"), 0.10);
  // Within 2 cm of a point that is free.
  const PlacementResult b =
      solver.Solve(scene, ConstraintSet::For("025_mug", {Constraint::At({-0.1, -0.2}, 0.02)}));
  ASSERT_TRUE(b.placed()) << b.message;
  const scene::Object mug = scene::MakeObject("025_mug", "025_mug");
  const scene::Point2 centroid =
      scene::Point2(b.pose.x, b.pose.y) +
      Eigen::Rotation2Dd(b.pose.yaw) * mug.model->centroid;
  EXPECT_LE((centroid - scene::Point2(-0.1, -0.2)).norm(), 0.02 + 1e-9);
  // A point under the plate: refused, naming it.
  const PlacementResult c =
      solver.Solve(scene, ConstraintSet::For("025_mug", {Constraint::At({0.05, 0.0}, 0.02)}));
  EXPECT_FALSE(c.placed());
  EXPECT_THAT(c.message, HasSubstr("within 0.020 m of (0.050, 0.000)"));
}

// Every relation again in the shipped scenes: a cluttered table (15 objects, things on things)
// and a fruit table.
TEST(PlacementSolver, EveryRelationHoldsInTheShippedScenes) {
  const PlacementSolver solver;
  struct Case {
    const char* scene;
    std::vector<ConstraintSet> requests;
  };
  const std::vector<Case> cases = {
      {"cluttered.json",
       {ConstraintSet::For("061_foam_brick",
                           {Constraint::Relative(Relation::kLeftOf, {"009_gelatin_box"})}),
        ConstraintSet::For("061_foam_brick",
                           {Constraint::Relative(Relation::kBehind, {"014_lemon"}, Frame::kUser)}),
        ConstraintSet::For("061_foam_brick",
                           {Constraint::Relative(Relation::kNextTo, {"018_plum"})}),
        ConstraintSet::For("061_foam_brick",
                           {Constraint::Relative(Relation::kNear, {"014_lemon", "018_plum"})}),
        ConstraintSet::For("061_foam_brick",
                           {Constraint::Relative(Relation::kFarFrom, {"003_cracker_box"})}),
        ConstraintSet::For("015_peach", {Constraint::Relative(Relation::kOnTopOf, {"029_plate"})}),
        ConstraintSet::For("015_peach", {Constraint::Relative(Relation::kInside, {"025_mug"})}),
        ConstraintSet::For("015_peach",
                           {Constraint::Relative(Relation::kOnTopOf, {"002_master_chef_can"})}),
        ConstraintSet::For("015_peach",
                           {Constraint::Relative(Relation::kBetween, {"014_lemon", "018_plum"})}),
        ConstraintSet::For("015_peach", {Constraint::InRegion(Region::kAnywhere)}),
        ConstraintSet::For("014_lemon",
                           {Constraint::Relative(Relation::kRightOf, {"011_banana"})})}},
      {"fruits.json",
       {ConstraintSet::For("011_banana", {Constraint::Relative(Relation::kInside, {"024_bowl"})}),
        ConstraintSet::For("013_apple", {Constraint::Relative(Relation::kInside, {"024_bowl"})}),
        ConstraintSet::For("017_orange",
                           {Constraint::Relative(Relation::kInFrontOf, {"024_bowl"})}),
        ConstraintSet::For("014_lemon", {Constraint::Relative(Relation::kOnTopOf, {"029_plate"})}),
        ConstraintSet::For("025_mug",
                           {Constraint::Relative(Relation::kBetween, {"029_plate", "024_bowl"})}),
        ConstraintSet::For("025_mug", {Constraint::InRegion(Region::kRightSide, Frame::kUser)})}},
  };
  for (const Case& c : cases) {
    const scene::Scene scene =
        scene::ReadSceneFile(std::string(PLACEWISE_SOURCE_DIR "/scenes/") + c.scene);
    for (const ConstraintSet& set : c.requests) {
      SCOPED_TRACE(std::string(c.scene) + "\n" + constraints::WriteConstraintSet(set));
      ExpectValidPlacement(scene, set, solver.Solve(scene, set));
    }
  }
}

TEST(PlacementSolver, DirectionalAnswersKeepAFewCentimetresOnTheAxis) {
  const scene::Scene scene = Breakfast();
  const PlacementSolver solver;
  const scene::Point2 plate = scene.Find("029_plate")->FootprintCentroid();
  struct Case {
    Relation relation;
    scene::Point2 axis;
  };
  for (const Case& c : {Case{Relation::kLeftOf, {0, 1}}, Case{Relation::kRightOf, {0, -1}},
                        Case{Relation::kInFrontOf, {-1, 0}}, Case{Relation::kBehind, {1, 0}}}) {
    const ConstraintSet set =
        ConstraintSet::For("025_mug", {Constraint::Relative(c.relation, {"029_plate"})});
    const PlacementResult r = solver.Solve(scene, set);
    ASSERT_TRUE(r.placed()) << constraints::RelationName(c.relation) << ": " << r.message;
    const double gap = GapTo(scene, "025_mug", r, "029_plate");
    EXPECT_GE(gap, 0.02) << constraints::RelationName(c.relation);
    EXPECT_LE(gap, 0.08) << constraints::RelationName(c.relation);
    const scene::Point2 offset = scene::Point2(r.pose.x, r.pose.y) - plate;
    EXPECT_GT(offset.dot(c.axis), 0.1);
    EXPECT_LT(std::abs(offset.x() * c.axis.y() - offset.y() * c.axis.x()), 0.03)
        << constraints::RelationName(c.relation) << " is off the plate's axis";
  }
}

TEST(PlacementSolver, OnTopAndInsideGoNearTheMiddle) {
  const scene::Scene scene = Breakfast();
  const PlacementSolver solver;
  const PlacementResult on = solver.Solve(
      scene,
      ConstraintSet::For("017_orange", {Constraint::Relative(Relation::kOnTopOf, {"029_plate"})}));
  ASSERT_TRUE(on.placed());
  EXPECT_LT(
      (scene::Point2(on.pose.x, on.pose.y) - scene.Find("029_plate")->FootprintCentroid()).norm(),
      0.02);
  EXPECT_NEAR(on.position().z(), scene.Find("029_plate")->top(), 1e-9);
  const PlacementResult in = solver.Solve(
      scene,
      ConstraintSet::For("017_orange", {Constraint::Relative(Relation::kInside, {"024_bowl"})}));
  ASSERT_TRUE(in.placed());
  EXPECT_LT(
      (scene::Point2(in.pose.x, in.pose.y) - scene.Find("024_bowl")->FootprintCentroid()).norm(),
      0.02);
  EXPECT_NEAR(in.position().z(), scene.Find("024_bowl")->InnerBottom(), 1e-9);
}

// The caller (the arm) may turn poses down: the solver then offers the next-best feasible one.
TEST(PlacementSolver, AcceptChoosesTheNextBestFeasiblePose) {
  const scene::Scene scene = Breakfast();
  const ConstraintSet set =
      ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kNextTo, {"029_plate"})});
  const PlacementResult free = PlacementSolver().Solve(scene, set);
  ASSERT_TRUE(free.placed());
  // Only poses on the other side of the plate from the free answer are acceptable.
  PlacementSolver::Options options;
  int offered = 0;
  const bool free_left = free.pose.y > 0.0;
  options.accept = [&](const Eigen::Vector3d& position, double) {
    ++offered;
    return free_left ? position.y() < -0.05 : position.y() > 0.05;
  };
  const PlacementResult other = PlacementSolver(options).Solve(scene, set);
  ASSERT_TRUE(other.placed()) << other.message;
  EXPECT_EQ(other.pose.y > 0.0, !free_left);
  EXPECT_GE(offered, 1);
  EXPECT_EQ(other.rejected, offered - 1);
  ExpectValidPlacement(scene, set, other);
  EXPECT_LE(free.verification.objective, other.verification.objective);

  options.accept = [](const Eigen::Vector3d&, double) { return false; };
  const PlacementResult none = PlacementSolver(options).Solve(scene, set);
  EXPECT_FALSE(none.placed());
  EXPECT_GT(none.rejected, 0);
  EXPECT_THAT(none.message, HasSubstr("turned down"));
}

TEST(PlacementSolver, ANeighbourIsGivenRoomWhenThereIsRoom) {
  // A can just left of the plate, off its axis: the mug goes left of the plate but not wedged.
  const scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "029_plate", "position": [0.0, -0.05, 0.0]},
                {"id": "005_tomato_soup_can", "position": [-0.1, 0.16, 0.0]}], "held": null})");
  const PlacementResult r = PlacementSolver().Solve(
      scene,
      ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kLeftOf, {"029_plate"})}));
  ASSERT_TRUE(r.placed()) << r.message;
  EXPECT_GE(GapTo(scene, "025_mug", r, "005_tomato_soup_can"), 0.02);
}

TEST(PlacementSolver, TurnsALongObjectToFitAndSaysWhyWhenItMayNot) {
  // 0.15 m between a long block and the left edge of the table: the banana (0.18 m long along
  // its y) fits only when turned a quarter turn.
  const scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "block", "class": "custom", "shape": {"box": [0.5, 0.3, 0.05]}, "position": [0, 0, 0]}],
    "held": null})");
  const ConstraintSet set =
      ConstraintSet::For("011_banana", {Constraint::Relative(Relation::kLeftOf, {"block"})});
  const PlacementResult turned = PlacementSolver().Solve(scene, set);
  ExpectValidPlacement(scene, set, turned);
  EXPECT_NEAR(std::abs(std::cos(turned.pose.yaw)), 0.0, 0.35) << "yaw " << turned.pose.yaw;
  ConstraintSet fixed = set;
  fixed.yaw = 0.0;
  const PlacementResult refused = PlacementSolver().Solve(scene, fixed);
  EXPECT_FALSE(refused.placed());
  EXPECT_EQ(refused.message, "no free space to the left of block on the table");
  EXPECT_EQ(refused.blocking, std::vector<std::size_t>{0});
}

TEST(PlacementSolver, InfeasibleRequestsNameTheConstraint) {
  const scene::Scene scene = Breakfast();
  const PlacementSolver solver;
  {
    const PlacementResult r = solver.Solve(
        scene,
        ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kOnTopOf, {"013_apple"})}));
    EXPECT_FALSE(r.placed());
    EXPECT_THAT(r.message, HasSubstr("013_apple is not a support"));
  }
  {
    const PlacementResult r = solver.Solve(
        scene,
        ConstraintSet::For("029_plate", {Constraint::Relative(Relation::kInside, {"024_bowl"})}));
    EXPECT_FALSE(r.placed());
    EXPECT_THAT(r.message, HasSubstr("the bowl (024_bowl) is too small for 029_plate"));
  }
  {
    const PlacementResult r = solver.Solve(
        scene, ConstraintSet::For("025_mug",
                                  {Constraint::Relative(Relation::kNear, {"003_cracker_box"}),
                                   Constraint::Relative(Relation::kFarFrom, {"003_cracker_box"})}));
    EXPECT_FALSE(r.placed());
    EXPECT_EQ(r.message,
              "025_mug cannot be both near 003_cracker_box and far from 003_cracker_box (each "
              "alone is possible)");
    EXPECT_EQ(r.blocking, (std::vector<std::size_t>{0, 1}));
  }
  try {
    (void)solver.Solve(
        scene, ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kNear, {"dishes"})}));
    ADD_FAILURE() << "an unknown reference must be an input error";
  } catch (const scene::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("reference 'dishes' is not in the scene"));
  }
}

TEST(PlacementSolver, AFullSupportHasNoFreeSpace) {
  // Four apples leave no room for an orange on the plate's flat top.
  const scene::Scene scene = scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "029_plate", "position": [0.0, 0.0, 0.0]},
                {"id": "a", "class": "013_apple", "position": [0.05, 0.05, 0.0267]},
                {"id": "b", "class": "013_apple", "position": [-0.05, 0.05, 0.0267]},
                {"id": "c", "class": "013_apple", "position": [0.05, -0.05, 0.0267]},
                {"id": "d", "class": "013_apple", "position": [-0.05, -0.05, 0.0267]}], "held": null})");
  const PlacementResult r = PlacementSolver().Solve(
      scene,
      ConstraintSet::For("017_orange", {Constraint::Relative(Relation::kOnTopOf, {"029_plate"})}));
  EXPECT_FALSE(r.placed());
  EXPECT_THAT(r.message, HasSubstr("no free space on top of 029_plate"));
  EXPECT_TRUE(r.stats.fallback);
}

TEST(PlacementSolver, SameInputSameOutputBitForBit) {
  const scene::Scene scene = Breakfast();
  const ConstraintSet set = ConstraintSet::For(
      "025_mug", {Constraint::Relative(Relation::kBetween, {"029_plate", "011_banana"})});
  const PlacementResult a = PlacementSolver().Solve(scene, set);
  const PlacementResult b = PlacementSolver().Solve(scene, set);
  const PlacementResult c =
      PlacementSolver().Solve(scene::ParseScene(scene::WriteScene(scene)), set);
  ASSERT_TRUE(a.placed());
  for (const PlacementResult* other : {&b, &c}) {
    EXPECT_EQ(std::memcmp(&a.pose, &other->pose, sizeof a.pose), 0);
    EXPECT_EQ(
        std::memcmp(&a.verification.objective, &other->verification.objective, sizeof(double)), 0);
    EXPECT_EQ(a.stats.seeds, other->stats.seeds);
    EXPECT_EQ(a.stats.ceres_iterations, other->stats.ceres_iterations);
  }
}

TEST(PlacementSolver, MatchesOrBeatsTheGridObjective) {
  const scene::Scene scene = Breakfast();
  const PlacementSolver solver;
  for (const ConstraintSet& set :
       {ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kLeftOf, {"029_plate"})}),
        ConstraintSet::For("017_orange", {Constraint::Relative(Relation::kNextTo, {"013_apple"})}),
        ConstraintSet::For(
            "025_mug", {Constraint::Relative(Relation::kBetween, {"029_plate", "011_banana"})})}) {
    const constraints::PlacementProblem problem(scene, set);
    const PlacementResult ours = solver.Solve(problem);
    const PlacementResult grid = GridSearch(problem, {0.01, 8});
    ASSERT_TRUE(ours.placed());
    ASSERT_TRUE(grid.placed());
    EXPECT_LE(ours.verification.objective, grid.verification.objective + 1e-12);
  }
}

TEST(PlacementSolver, OptionsAreValidated) {
  PlacementSolver::Options options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.refine_candidates = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("refine_candidates"));
  EXPECT_THROW(PlacementSolver{options}, std::invalid_argument);
}

TEST(PlacementSolver, AppliedPlacementIsAValidScene) {
  const scene::Scene scene = Breakfast();
  const ConstraintSet set =
      ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kLeftOf, {"029_plate"})});
  const constraints::PlacementProblem problem(scene, set);
  const PlacementResult r = PlacementSolver().Solve(problem);
  const scene::Scene after = ApplyPlacement(scene, problem, r);
  ASSERT_EQ(after.objects.size(), scene.objects.size() + 1);
  EXPECT_NO_THROW(scene::ValidateScene(after));
  EXPECT_DOUBLE_EQ(after.Find("025_mug")->position.y(), r.pose.y);
  // Moving an object of the scene keeps the count.
  const ConstraintSet move =
      ConstraintSet::For("013_apple", {Constraint::Relative(Relation::kOnTopOf, {"029_plate"})});
  const constraints::PlacementProblem move_problem(scene, move);
  const scene::Scene moved =
      ApplyPlacement(scene, move_problem, PlacementSolver().Solve(move_problem));
  EXPECT_EQ(moved.objects.size(), scene.objects.size());
  EXPECT_EQ(moved.RestingOn(*moved.Find("013_apple")).id, "029_plate");
  EXPECT_NO_THROW(scene::ValidateScene(moved));
}

}  // namespace
}  // namespace placewise::solver
