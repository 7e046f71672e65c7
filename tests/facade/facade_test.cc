// The facade <placewise/placewise.h>: each call's status and message on good and bad input, and
// that its answers agree with the modules' (a placement holds where it was put, a plan's final
// scene shows what it says).
#include <placewise/placewise.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace placewise {
namespace {

using ::testing::HasSubstr;

const std::string kScenes = std::string(PLACEWISE_SOURCE_DIR) + "/scenes/";

TEST(Facade, LoadsASceneOrNamesTheProblem) {
  const SceneResult fruits = LoadScene(kScenes + "fruits.json");
  ASSERT_TRUE(fruits.ok()) << fruits.message;
  EXPECT_GT(fruits.scene.objects.size(), 3u);
  const SceneResult missing = LoadScene(kScenes + "no_such_scene.json");
  EXPECT_EQ(missing.status, Status::kInvalidInput);
  EXPECT_THAT(missing.message, HasSubstr("no_such_scene.json"));
  const SceneResult bad = SceneFromJson(
      R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [{"id": "013_apple", "position": [9, 0, 0]}]})");
  EXPECT_EQ(bad.status, Status::kInvalidInput);
  EXPECT_THAT(bad.field, HasSubstr("objects[0]"));
  EXPECT_STREQ(StatusName(bad.status), "invalid_input");
}

TEST(Facade, PlacesInWordsOrConstraintsAndTheAnswerHolds) {
  const SceneResult s = SceneFromJson(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]}], "held": null})");
  ASSERT_TRUE(s.ok()) << s.message;
  const PlaceResult r = Place(s.scene, "025_mug", "to the left of the plate");
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.object, "025_mug");
  EXPECT_GT(r.position.y(), 0.05);  // the robot's left is +y
  ASSERT_FALSE(r.checks.empty());
  for (const auto& c : r.checks) EXPECT_TRUE(c.holds) << c.description;
  // The scene it returns has the mug there, and the constraint holds in it.
  ASSERT_NE(r.scene.Find("025_mug"), nullptr);
  EXPECT_TRUE(Holds(r.scene, r.request).holds);
  EXPECT_TRUE(Holds(r.scene, "025_mug", "left of the plate").holds);
  EXPECT_FALSE(Holds(r.scene, "025_mug", "right of the plate").holds);
  // The same request as constraints.
  const PlaceResult again = Place(s.scene, r.request);
  ASSERT_TRUE(again.ok()) << again.message;
  // No pose: a status and the reason, not an exception.
  const PlaceResult never = Place(s.scene, "025_mug", "2 m to the left of the plate");
  EXPECT_NE(never.status, Status::kOk);
  EXPECT_FALSE(never.message.empty());
  // An unknown reference is bad input, named.
  const PlaceResult unknown = Place(s.scene, "025_mug", "next to the knife");
  EXPECT_EQ(unknown.status, Status::kInvalidInput);
  EXPECT_THAT(unknown.message, HasSubstr("knife"));
  // A place off the table is understood and refused (the CLI's exit 3), nothing placed.
  const PlaceResult floor = Place(s.scene, "025_mug", "on the floor");
  EXPECT_EQ(floor.status, Status::kRefused);
  EXPECT_THAT(floor.message, HasSubstr("floor"));
  EXPECT_EQ(floor.scene.Find("025_mug"), nullptr);
}

TEST(Facade, PlansAndTheFinalSceneShowsIt) {
  const SceneResult fruits = LoadScene(kScenes + "fruits.json");
  ASSERT_TRUE(fruits.ok()) << fruits.message;
  const PlanResult done = Plan(fruits.scene, "put the banana in the bowl");
  ASSERT_TRUE(done.ok()) << StatusName(done.status) << ": " << done.message;
  EXPECT_FALSE(done.outcome.steps.empty());
  EXPECT_TRUE(Holds(done.outcome.scene, "011_banana", "in the bowl").holds);
  // A refusal and a question are statuses with their reasons.
  const PlanResult knife = Plan(fruits.scene, "hand me the knife");
  EXPECT_EQ(knife.status, Status::kRefused);
  EXPECT_THAT(knife.message, HasSubstr("knife"));
  const PlanResult which = Plan(fruits.scene, "put it there");
  EXPECT_EQ(which.status, Status::kNeedsClarification);
  // A session: "it" is what the command before moved.
  const auto session = PlanSession(fruits.scene, {"pick up the banana", "put it on the plate"});
  ASSERT_EQ(session.size(), 2u);
  ASSERT_TRUE(session.back().ok()) << session.back().message;
  EXPECT_TRUE(Holds(session.back().outcome.scene, "011_banana", "on the plate").holds);
  // Bad options are bad input, named.
  PlanOptions no_model;
  no_model.llm = "nonsense";
  EXPECT_EQ(Plan(fruits.scene, "put the banana in the bowl", no_model).status,
            Status::kInvalidInput);
  PlanOptions no_arm;
  no_arm.arm = "tentacle";
  const PlanResult arm = Plan(fruits.scene, "put the banana in the bowl", no_arm);
  EXPECT_EQ(arm.status, Status::kInvalidInput);
  EXPECT_EQ(arm.field, "arm");
  EXPECT_EQ(Plan(fruits.scene, "   ").status, Status::kInvalidInput);
}

TEST(Facade, EvaluatesASuite) {
  const EvaluateResult r =
      Evaluate(std::string(PLACEWISE_SOURCE_DIR) + "/eval/suites/paper.json");
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.records.size(), 24u);
  ASSERT_FALSE(r.summary.categories.empty());
  const auto& total = r.summary.categories.back();
  EXPECT_EQ(total.category, "total");
  EXPECT_EQ(total.runs, 24);
  EXPECT_GE(total.successes, 20);
  EXPECT_EQ(Evaluate("/no/such/suite.json").status, Status::kInvalidInput);
}

}  // namespace
}  // namespace placewise
