// The hard rules (on the table, clearance, support), the height a support or container gives,
// obstacles by height band, and the requests that no pose can satisfy.
#include <placewise/constraints/placement_problem.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>

namespace placewise::constraints {
namespace {

using ::testing::HasSubstr;

scene::Scene Kitchen() {
  return scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [
      {"id": "029_plate", "position": [0.05, 0.0, 0.0]},
      {"id": "013_apple", "position": [0.05, 0.0, 0.0267]},
      {"id": "024_bowl", "position": [-0.25, 0.15, 0.0]},
      {"id": "tall", "class": "custom", "shape": {"box": [0.1, 0.1, 0.3]}, "position": [0.3, -0.2, 0.0]},
      {"id": "low", "class": "custom", "shape": {"box": [0.06, 0.06, 0.02]}, "position": [0.3, -0.08, 0.0]}],
    "held": {"id": "cube", "class": "custom", "shape": {"box": [0.1, 0.1, 0.1]}}})");
}

TEST(PlacementProblem, TableRuleMeasuresTheDistanceToTheEdge) {
  const scene::Scene scene = Kitchen();
  const PlacementProblem problem(scene, ConstraintSet::For("cube", {}));
  const Verification inside = problem.Verify({-0.35, -0.2, 0.0});
  EXPECT_NEAR(inside.table_margin, 0.05, 1e-6);
  EXPECT_TRUE(inside.on_table);
  EXPECT_TRUE(inside.feasible);
  const Verification over = problem.Verify({-0.42, -0.2, 0.0});
  EXPECT_NEAR(over.table_margin, -0.02, 1e-6);
  EXPECT_FALSE(over.feasible);
}

TEST(PlacementProblem, ClearanceIsTheLeastGapToAnyObstacle) {
  const scene::Scene scene = Kitchen();
  const PlacementProblem problem(scene, ConstraintSet::For("cube", {}));
  // The cube's edge 0.005 m from the low block (y up to −0.05): too close.
  const Verification close = problem.Verify({0.3, 0.005, 0.0});
  EXPECT_EQ(close.nearest, "low");
  EXPECT_NEAR(close.clearance, 0.005, 1e-6);
  EXPECT_FALSE(close.clear);
  EXPECT_FALSE(close.feasible);
  const Verification apart = problem.Verify({-0.3, -0.15, 0.0});
  EXPECT_TRUE(apart.clear);
  EXPECT_GE(apart.clearance, 0.01);
}

TEST(PlacementProblem, AKeepoutIsAnObstacleAtEveryHeight) {
  scene::Scene scene = Kitchen();
  scene::AddKeepout(scene, {"robot base", scene::RectanglePolygon({-0.45, -0.05}, {-0.35, 0.05})});
  const PlacementProblem problem(scene, ConstraintSet::For("cube", {}));
  const Verification on = problem.Verify({-0.36, -0.05, 0.0});
  EXPECT_FALSE(on.clear);
  EXPECT_EQ(on.nearest, "robot base");
  EXPECT_FALSE(on.feasible);
  const Verification beside = problem.Verify({-0.35 + 0.05 + 0.02, -0.05, 0.0});
  EXPECT_NEAR(beside.clearance, 0.02, 1e-6);
  EXPECT_TRUE(beside.feasible);
  // On top of the tall box, 0.3 m up, the keepout still counts.
  const PlacementProblem high(
      scene, ConstraintSet::For("cube", {Constraint::Relative(Relation::kOnTopOf, {"tall"})}));
  bool listed = false;
  for (const Obstacle& obstacle : high.obstacles()) listed |= obstacle.id == "robot base";
  EXPECT_TRUE(listed);
}

TEST(PlacementProblem, OnTopSetsTheHeightAndExemptsTheSupport) {
  const scene::Scene scene = Kitchen();
  const PlacementProblem problem(
      scene, ConstraintSet::For("cube", {Constraint::Relative(Relation::kOnTopOf, {"tall"})}));
  EXPECT_NEAR(problem.z(), 0.3, 1e-6);
  EXPECT_EQ(problem.support(), "tall");
  // On top of the tall box the cube overhangs the low block, far below it: no collision.
  const Verification v = problem.Verify({0.3, -0.16, 0.0});
  EXPECT_TRUE(v.constraints[0].holds);
  EXPECT_TRUE(v.clear) << v.nearest;
  EXPECT_TRUE(v.supported);
  EXPECT_TRUE(v.feasible);
  EXPECT_EQ(v.support, "tall");
  for (const Obstacle& obstacle : problem.obstacles()) {
    EXPECT_NE(obstacle.id, "tall");
    EXPECT_NE(obstacle.id, "low");  // below the cube's height band
  }
}

TEST(PlacementProblem, ObjectsOnTheSupportRemainObstacles) {
  const scene::Scene scene = Kitchen();
  const PlacementProblem problem(
      scene,
      ConstraintSet::For("017_orange", {Constraint::Relative(Relation::kOnTopOf, {"029_plate"})}));
  EXPECT_NEAR(problem.z(), 0.0267, 1e-4);
  const Verification on_apple = problem.Verify({0.05, 0.0, 0.0});
  EXPECT_TRUE(on_apple.constraints[0].holds);
  EXPECT_EQ(on_apple.nearest, "013_apple");
  EXPECT_FALSE(on_apple.feasible);
  const Verification beside = problem.Verify({0.02, -0.09, 0.0});
  EXPECT_TRUE(beside.feasible) << beside.clearance;
}

TEST(PlacementProblem, InsideUsesTheInnerBottom) {
  const scene::Scene scene = Kitchen();
  const PlacementProblem problem(
      scene,
      ConstraintSet::For("017_orange", {Constraint::Relative(Relation::kInside, {"024_bowl"})}));
  EXPECT_NEAR(problem.z(), scene.Find("024_bowl")->InnerBottom(), 1e-12);
  EXPECT_TRUE(problem.Verify({-0.25, 0.15, 0.0}).feasible);
}

TEST(PlacementProblem, StaticallyInfeasibleRequestsSayWhy) {
  const scene::Scene scene = Kitchen();
  {
    const PlacementProblem p(
        scene,
        ConstraintSet::For("025_mug", {Constraint::Relative(Relation::kOnTopOf, {"013_apple"})}));
    ASSERT_TRUE(p.infeasibility());
    EXPECT_THAT(p.infeasibility()->reason, HasSubstr("013_apple is not a support"));
  }
  {
    const PlacementProblem p(
        scene,
        ConstraintSet::For("013_apple", {Constraint::Relative(Relation::kInside, {"029_plate"})}));
    ASSERT_TRUE(p.infeasibility());
    EXPECT_THAT(p.infeasibility()->reason, HasSubstr("029_plate is not a container"));
  }
  {
    scene::Scene without_apple = scene;
    without_apple.objects.erase(without_apple.objects.begin() + 1);
    const PlacementProblem p(
        without_apple,
        ConstraintSet::For("029_plate", {Constraint::Relative(Relation::kInside, {"024_bowl"})}));
    ASSERT_TRUE(p.infeasibility());
    EXPECT_THAT(p.infeasibility()->reason,
                HasSubstr("the bowl (024_bowl) is too small for 029_plate"));
  }
  {
    const PlacementProblem p(
        scene, ConstraintSet::For("cube", {Constraint::Relative(Relation::kOnTopOf, {"tall"}),
                                           Constraint::Relative(Relation::kInside, {"024_bowl"})}));
    ASSERT_TRUE(p.infeasibility());
    EXPECT_THAT(p.infeasibility()->reason, HasSubstr("cannot be both"));
    EXPECT_EQ(p.infeasibility()->constraints.size(), 2u);
  }
  {
    const PlacementProblem p(
        scene,
        ConstraintSet::For("029_plate", {Constraint::Relative(Relation::kNear, {"024_bowl"})}));
    ASSERT_TRUE(p.infeasibility());
    EXPECT_THAT(p.infeasibility()->reason, HasSubstr("013_apple rests on it"));
  }
  {
    // Left of the bowl means y above its centre, right of the tall box y below it.
    Constraint left = Constraint::Relative(Relation::kLeftOf, {"024_bowl"});
    Constraint right = Constraint::Relative(Relation::kRightOf, {"tall"});
    const PlacementProblem p(scene, ConstraintSet::For("cube", {left, right}));
    ASSERT_TRUE(p.infeasibility());
    EXPECT_THAT(p.infeasibility()->reason, HasSubstr("exclude each other"));
  }
}

TEST(PlacementProblem, ADistancePastTheTableEdgeIsOffTheTable) {
  const scene::Scene scene = Kitchen();
  // The plate reaches y = ±0.13 on a table 0.6 m wide: a 0.3 m gap to its left is past the edge.
  Constraint far_left = Constraint::Relative(Relation::kLeftOf, {"029_plate"});
  far_left.thresholds.min_gap = 0.27;
  far_left.thresholds.max_gap = 0.33;
  const PlacementProblem off(scene, ConstraintSet::For("cube", {far_left}));
  ASSERT_TRUE(off.infeasibility());
  EXPECT_TRUE(off.infeasibility()->off_table);
  EXPECT_THAT(off.infeasibility()->reason, HasSubstr("the table is 0.600 m wide"));
  // 10 cm fits: no static problem, and the check reports the gap at a pose.
  Constraint near_left = far_left;
  near_left.thresholds.min_gap = 0.08;
  near_left.thresholds.max_gap = 0.12;
  const PlacementProblem fits(scene, ConstraintSet::For("cube", {near_left}));
  EXPECT_FALSE(fits.infeasibility());
  const Verification v = fits.Verify({0.05, 0.23, 0.0});
  ASSERT_TRUE(v.constraints[0].gap.has_value());
  EXPECT_NEAR(*v.constraints[0].gap, 0.23 - 0.05 - 0.1305, 0.003);
  // Regions have no gap.
  const PlacementProblem region(scene, ConstraintSet::For("cube", {Constraint::InRegion(Region::kCenter)}));
  EXPECT_FALSE(region.Verify({0.0, 0.0, 0.0}).constraints[0].gap.has_value());
}

TEST(PlacementProblem, RequestsThatMakeNoSenseAreInputErrors) {
  const scene::Scene scene = Kitchen();
  EXPECT_THROW(PlacementProblem(scene, ConstraintSet::For("pineapple", {})), scene::InputError);
  EXPECT_THROW(
      PlacementProblem(
          scene, ConstraintSet::For("cube", {Constraint::Relative(Relation::kNear, {"dishes"})})),
      scene::InputError);
  EXPECT_THROW(PlacementProblem(
                   scene, ConstraintSet::For(
                              "024_bowl", {Constraint::Relative(Relation::kNear, {"024_bowl"})})),
               scene::InputError);
}

TEST(PlacementProblem, TheHeldObjectAndCatalogClassesCanBePlaced) {
  const scene::Scene scene = Kitchen();
  const PlacementProblem held(scene, ConstraintSet::For("cube", {}));
  EXPECT_EQ(held.object().id, "cube");
  EXPECT_TRUE(held.object().is_custom());
  const PlacementProblem fresh(scene, ConstraintSet::For("025_mug", {}));
  EXPECT_EQ(fresh.object().class_id, "025_mug");
  EXPECT_EQ(fresh.obstacles().size(), scene.objects.size());
  // An object of the scene is not its own obstacle.
  const PlacementProblem moved(scene, ConstraintSet::For("024_bowl", {}));
  for (const Obstacle& obstacle : moved.obstacles()) EXPECT_NE(obstacle.id, "024_bowl");
}

TEST(PlacementProblem, YawIsFixedForDiscsAndWhenAsked) {
  const scene::Scene scene = Kitchen();
  EXPECT_TRUE(PlacementProblem(scene, ConstraintSet::For("029_plate", {})).yaw_fixed());
  EXPECT_FALSE(PlacementProblem(scene, ConstraintSet::For("011_banana", {})).yaw_fixed());
  ConstraintSet fixed = ConstraintSet::For("011_banana", {});
  fixed.yaw = 0.7;
  const PlacementProblem problem(scene, fixed);
  EXPECT_TRUE(problem.yaw_fixed());
  EXPECT_DOUBLE_EQ(problem.preferred_yaw(), 0.7);
  // Boxes and ellipses repeat every half turn.
  EXPECT_DOUBLE_EQ(PlacementProblem(scene, ConstraintSet::For("011_banana", {})).yaw_period(),
                   3.14159265358979323846);
}

}  // namespace
}  // namespace placewise::constraints
