#include <placewise/perception/settle.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <placewise/constraints/constraint.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>
#include <placewise/solver/placement_solver.h>

namespace placewise::perception {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// A scene as an import leaves it before settling: no geometric checks.
scene::Scene Raw(const std::string& objects) {
  scene::SceneReadOptions options;
  options.check_geometry = false;
  scene::Scene scene = scene::ParseScene(
      R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [)" + objects + "]}", options);
  scene.imported_from = "a test";
  return scene;
}

std::string Joined(const std::vector<std::string>& warnings) {
  std::string out;
  for (const std::string& w : warnings) out += w + "\n";
  return out;
}

TEST(Settle, OverlappingNeighboursAreKeptAndNamed) {
  // Apples 0.075 m wide, centres 0.055 m apart: about 0.02 m of overlap.
  scene::Scene scene = Raw(R"({"id": "apple_1", "class": "013_apple", "position": [0.0, 0.0, 0]},
                              {"id": "apple_2", "class": "013_apple", "position": [0.055, 0, 0]})");
  const std::vector<std::string> warnings = Settle(scene);
  ASSERT_EQ(scene.objects.size(), 2u);
  ASSERT_EQ(warnings.size(), 1u) << Joined(warnings);
  EXPECT_THAT(warnings[0], AllOf(HasSubstr("apple_1"), HasSubstr("apple_2"), HasSubstr("0.02")));
  // The scene stays loadable as an import, with the overlap as a warning.
  EXPECT_THAT(Joined(scene::ValidateScene(scene)), HasSubstr("overlap"));
}

TEST(Settle, BelowTheTableIsLiftedOntoIt) {
  scene::Scene scene = Raw(R"({"id": "013_apple", "position": [0.1, 0.1, -0.012]})");
  const std::vector<std::string> warnings = Settle(scene);
  EXPECT_EQ(scene.objects[0].position.z(), 0.0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], AllOf(HasSubstr("013_apple"), HasSubstr("0.012 m below the table")));
}

TEST(Settle, AboveTheTableIsLoweredOntoIt) {
  scene::Scene scene = Raw(R"({"id": "013_apple", "position": [0.1, 0.1, 0.02]})");
  const std::vector<std::string> warnings = Settle(scene);
  EXPECT_EQ(scene.objects[0].position.z(), 0.0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], AllOf(HasSubstr("013_apple"), HasSubstr("0.020 m above the table")));
}

TEST(Settle, FarAboveIsAnErrorNamingTheObject) {
  scene::Scene scene = Raw(R"({"id": "013_apple", "position": [0.1, 0.1, 0.2]})");
  try {
    (void)Settle(scene);
    FAIL();
  } catch (const scene::InputError& e) {
    EXPECT_EQ(e.field(), "objects[0].position[2]");
    EXPECT_THAT(e.what(), AllOf(HasSubstr("013_apple"), HasSubstr("0.200 m above the table")));
  }
  SettleOptions lenient;
  lenient.max_snap = 0.25;
  EXPECT_NO_THROW((void)Settle(scene, lenient));
}

TEST(Settle, OnTopOfASupportSnapsToItsTop) {
  // The plate was seen 3 mm up; once on the table its top is 0.0267 m up, and the apple, seen
  // over its middle at 0.0327 m, 6 mm above that.
  scene::Scene scene = Raw(R"({"id": "029_plate", "position": [0.0, 0.0, 0.003]},
                              {"id": "013_apple", "position": [0.0, 0.0, 0.0327]})");
  const std::vector<std::string> warnings = Settle(scene);
  const scene::Object& apple = *scene.Find("013_apple");
  EXPECT_NEAR(apple.position.z(), scene.Find("029_plate")->top(), 1e-12);
  EXPECT_EQ(scene.RestingOn(apple).kind, scene::Resting::Kind::kOnTop);
  EXPECT_THAT(Joined(warnings), HasSubstr("013_apple was 0.006 m above the top of 029_plate"));
  EXPECT_THAT(Joined(warnings), HasSubstr("029_plate was 0.003 m above the table"));
  EXPECT_NO_THROW((void)scene::ValidateScene(scene));
}

TEST(Settle, InsideAContainerSnapsToItsBottom) {
  scene::Scene scene = Raw(R"({"id": "024_bowl", "position": [0.0, 0.0, 0.0]},
                              {"id": "013_apple", "position": [0.01, 0.0, 0.01]})");
  (void)Settle(scene);
  const scene::Object& apple = *scene.Find("013_apple");
  EXPECT_NEAR(apple.position.z(), scene.Find("024_bowl")->InnerBottom(), 1e-12);
  EXPECT_EQ(scene.RestingOn(apple).kind, scene::Resting::Kind::kInside);
}

TEST(Settle, PartlyOnAnotherGoesDownBesideItWithTheOverlapNamed) {
  // The apple's centre (0.155 m from the plate's) is past the plate's rim (radius 0.13 m), its
  // footprint (radius 0.0375 m) reaches 0.0125 m back over it; it was seen 0.01 m up: nearer the
  // table than the plate's top.
  scene::Scene scene = Raw(R"({"id": "029_plate", "position": [0.0, 0.0, 0.0]},
                              {"id": "013_apple", "position": [0.155, 0.0, 0.01]})");
  const std::vector<std::string> warnings = Settle(scene);
  const scene::Object& apple = *scene.Find("013_apple");
  EXPECT_EQ(apple.position.z(), 0.0);
  EXPECT_THAT(Joined(warnings), HasSubstr("029_plate overlaps 013_apple"));
  EXPECT_THAT(Joined(warnings), HasSubstr("013_apple was 0.010 m above the table"));
  EXPECT_NO_THROW((void)scene::ValidateScene(scene));
}

TEST(Settle, ImportedScenesLoadAgainHandWrittenStayStrict) {
  scene::Scene scene = Raw(R"({"id": "apple_1", "class": "013_apple", "position": [0.0, 0.0, 0]},
                              {"id": "apple_2", "class": "013_apple", "position": [0.055, 0, 0]})");
  (void)Settle(scene);
  const std::string text = scene::WriteScene(scene);
  EXPECT_THAT(text, HasSubstr(R"("source": {"imported_from": "a test"})"));
  const scene::Scene again = scene::ParseScene(text);
  EXPECT_EQ(again.imported_from, scene.imported_from);
  EXPECT_EQ(again.objects.size(), 2u);
  // The same objects without the record of their import: an error, as before.
  scene.imported_from.reset();
  try {
    (void)scene::ParseScene(scene::WriteScene(scene));
    FAIL();
  } catch (const scene::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("interpenetrate"));
  }
  // A hand-written file may not lay a catalog object on its side.
  EXPECT_THROW((void)scene::ParseScene(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "013_apple", "shape": {"box": [0.07, 0.07, 0.07]},
                   "position": [0, 0, 0]}]})"),
               scene::InputError);
}

TEST(Settle, SolverTreatsAnOverlappingPairAsObstacles) {
  // Two cracker boxes that overlap by 2 cm, as noise leaves them; the mug goes next to one.
  scene::Scene scene =
      Raw(R"({"id": "box_1", "class": "003_cracker_box", "position": [0.0, 0.0, 0]},
             {"id": "box_2", "class": "003_cracker_box", "position": [0.0, 0.145, 0]},
             {"id": "029_plate", "position": [0.28, -0.15, 0]})");
  const std::vector<std::string> warnings = Settle(scene);
  ASSERT_THAT(Joined(warnings), HasSubstr("box_1 overlaps box_2"));
  const scene::Scene loaded = scene::ParseScene(scene::WriteScene(scene));
  const solver::PlacementSolver solver;
  for (const constraints::Relation relation :
       {constraints::Relation::kLeftOf, constraints::Relation::kRightOf,
        constraints::Relation::kInFrontOf, constraints::Relation::kNextTo}) {
    const auto set = constraints::ConstraintSet::For(
        "025_mug", {constraints::Constraint::Relative(relation, {"box_1"})});
    const solver::PlacementResult result = solver.Solve(loaded, set);
    ASSERT_TRUE(result.placed()) << constraints::RelationName(relation) << ": " << result.message;
    const scene::Object mug = scene::MakeObject("025_mug", "025_mug");
    const scene::Polygon2 placed =
        scene::Transformed(mug.model->footprint, result.pose.x, result.pose.y, result.pose.yaw);
    for (const scene::Object& other : loaded.objects) {
      EXPECT_GE(scene::SignedDistance(placed, other.Footprint()), 0.01 - 1e-6)
          << constraints::RelationName(relation) << " touches " << other.id;
    }
  }
}

}  // namespace
}  // namespace placewise::perception
