// Suite files are validated at load with errors that name the scenario and the field; goals are
// judged on hand-made final scenes.
#include "eval/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "scene/error.h"

namespace placewise::eval {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

json SceneJson() {
  return json::parse(R"({"version": 1, "table": {"size": [0.9, 0.6]},
      "objects": [{"id": "029_plate", "position": [0.05, 0.0, 0.0]},
                  {"id": "024_bowl", "position": [0.2, 0.15, 0.0]},
                  {"id": "011_banana", "position": [-0.15, -0.15, 0.0], "yaw": 0.3},
                  {"id": "013_apple", "position": [0.25, -0.18, 0.0]}], "held": null})");
}

json SuiteJson() {
  json simple = {
      {"id", "simple_left_of_1"},
      {"category", "simple"},
      {"term", "left_of"},
      {"command", "Place the banana to the left of the plate"},
      {"scene", SceneJson()},
      {"goal",
       json::array(
           {{{"object", "011_banana"}, {"relation", "left_of"}, {"reference", "029_plate"}}})}};
  json fruits = {{"id", "bowl"},
                 {"category", "high_level"},
                 {"command", "make a bowl of fruits"},
                 {"scene", SceneJson()},
                 {"goal", json::array({{{"object", {{"category", "fruit"}}},
                                        {"relation", "inside"},
                                        {"reference", "024_bowl"}}})}};
  json refuse = {{"id", "no_pineapple"},
                 {"category", "infeasible"},
                 {"command", "put the pineapple in the bowl"},
                 {"scene", SceneJson()},
                 {"expect", "refusal"}};
  return {{"version", 1}, {"suite", "t"}, {"scenarios", json::array({simple, fruits, refuse})}};
}

// The message of the InputError `text` raises.
std::string ErrorOf(const json& suite) {
  try {
    (void)ParseSuite(suite.dump());
  } catch (const scene::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

scene::Scene Moved(scene::Scene s, const std::string& id, Eigen::Vector3d position) {
  s.Find(id)->position = position;
  return s;
}

TEST(Suite, ParsesScenariosAndExpandsSelectors) {
  const Suite suite = ParseSuite(SuiteJson().dump());
  EXPECT_EQ(suite.name, "t");
  ASSERT_EQ(suite.scenarios.size(), 3u);
  EXPECT_EQ(suite.scenarios[0].term, "left_of");
  EXPECT_EQ(suite.scenarios[0].max_steps, 16);
  // {"category": "fruit"}: the banana and the apple, one term each.
  ASSERT_EQ(suite.scenarios[1].goal.size(), 2u);
  EXPECT_EQ(suite.scenarios[1].goal[0].set.object, "011_banana");
  EXPECT_EQ(suite.scenarios[1].goal[1].set.object, "013_apple");
  EXPECT_TRUE(suite.scenarios[2].expect_refusal);
  EXPECT_TRUE(suite.scenarios[2].goal.empty());
}

TEST(Suite, BadFilesNameTheScenarioAndTheField) {
  json s = SuiteJson();
  s["scenarios"][0]["goal"][0]["reference"] = "029_plat";
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenarios[0] (simple_left_of_1).goal[0]"));
  EXPECT_THAT(ErrorOf(s), HasSubstr("029_plat"));

  s = SuiteJson();
  s["scenarios"][1]["goal"][0]["object"] = json{{"category", "vegetable"}};
  EXPECT_THAT(ErrorOf(s), HasSubstr("no object of category 'vegetable'"));

  s = SuiteJson();
  s["scenarios"][0]["goal"][0]["relation"] = "leftish";
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenarios[0] (simple_left_of_1).goal[0].relation"));

  s = SuiteJson();
  s["scenarios"][0].erase("term");
  EXPECT_THAT(ErrorOf(s), HasSubstr("a simple scenario names its spatial term"));

  s = SuiteJson();
  s["scenarios"][2]["id"] = "bowl";
  EXPECT_THAT(ErrorOf(s), HasSubstr("duplicate id 'bowl'"));

  s = SuiteJson();
  s["scenarios"][1]["category"] = "hard";
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenarios[1] (bowl).category"));

  s = SuiteJson();
  s["scenarios"][2]["goal"] = s["scenarios"][0]["goal"];
  EXPECT_THAT(ErrorOf(s), HasSubstr("expects a refusal has no goal"));

  s = SuiteJson();
  s["scenarios"][0]["scene"]["objects"][0]["position"] = {0.05, 0.0, 0.2};
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenarios[0] (simple_left_of_1).scene.objects[0]"));

  s = SuiteJson();
  s["scenarios"][0]["mood"] = "happy";
  EXPECT_THAT(ErrorOf(s), HasSubstr("mood"));

  EXPECT_THAT(ErrorOf(json::parse(R"({"version": 1, "suite": "x", "scenarios": []})")),
              HasSubstr("non-empty list"));
  EXPECT_THROW(ReadSuiteFile("/nonexistent/suite.json"), scene::InputError);
}

TEST(Goal, HoldsOnlyWhenEveryPredicateHoldsAndNothingElseMoved) {
  const Suite suite = ParseSuite(SuiteJson().dump());
  const Scenario& left = suite.scenarios[0];
  // The banana to the plate's left (+y), clear of it: met.
  const scene::Scene good = Moved(left.scene, "011_banana", {-0.05, 0.2, 0.0});
  const GoalCheck met = CheckGoal(left, good, false);
  EXPECT_TRUE(met.met) << (met.failures.empty() ? "" : met.failures[0]);
  // To its right: the predicate fails, and says so.
  const GoalCheck right =
      CheckGoal(left, Moved(left.scene, "011_banana", {0.05, -0.2, 0.0}), false);
  EXPECT_FALSE(right.met);
  ASSERT_FALSE(right.failures.empty());
  EXPECT_THAT(right.failures[0], HasSubstr("011_banana"));
  // Met, but the apple (named by no goal) moved 3 cm.
  const GoalCheck disturbed = CheckGoal(left, Moved(good, "013_apple", {0.25, -0.15, 0.0}), false);
  EXPECT_FALSE(disturbed.met);
  EXPECT_THAT(disturbed.failures.back(), HasSubstr("013_apple moved 0.030 m"));
  // A refusal is a failure where success was expected.
  EXPECT_FALSE(CheckGoal(left, good, true).met);
  // Still in the gripper: a failure naming it.
  scene::Scene held = left.scene;
  held.held = *held.Find("011_banana");
  held.objects.erase(held.objects.begin() + 2);
  const GoalCheck in_hand = CheckGoal(left, held, false);
  EXPECT_FALSE(in_hand.met);
  EXPECT_THAT(in_hand.failures[0], HasSubstr("still in the gripper"));
}

TEST(Goal, EveryFruitInsideTheBowl) {
  const Suite suite = ParseSuite(SuiteJson().dump());
  const Scenario& bowl = suite.scenarios[1];
  const scene::Object& b = *bowl.scene.Find("024_bowl");
  scene::Scene one =
      Moved(bowl.scene, "013_apple", {b.position.x(), b.position.y(), b.InnerBottom()});
  EXPECT_FALSE(CheckGoal(bowl, one, false).met);  // the banana is still out
  // The banana beside the apple in the bowl (contents may touch).
  scene::Scene both = Moved(one, "013_apple", {0.2 - 0.03, 0.15 + 0.03, b.InnerBottom()});
  both = Moved(both, "011_banana", {0.2 + 0.02, 0.15 - 0.04, b.InnerBottom()});
  both.Find("011_banana")->yaw = 0.3;
  const GoalCheck check = CheckGoal(bowl, both, false);
  EXPECT_TRUE(check.met) << (check.failures.empty() ? "" : check.failures[0]);
}

TEST(Goal, ARefusalIsExpectedAndNothingMayMove) {
  const Suite suite = ParseSuite(SuiteJson().dump());
  const Scenario& refuse = suite.scenarios[2];
  EXPECT_TRUE(CheckGoal(refuse, refuse.scene, true).met);
  EXPECT_FALSE(CheckGoal(refuse, refuse.scene, false).met);
  EXPECT_FALSE(CheckGoal(refuse, Moved(refuse.scene, "013_apple", {0.0, -0.2, 0.0}), true).met);
}

}  // namespace
}  // namespace placewise::eval
