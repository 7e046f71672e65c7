// Suite files are validated at load with errors that name the scenario and the field; goals are
// judged on hand-made final scenes.
#include <placewise/eval/scenario.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <placewise/scene/error.h>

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

PlanEnding Done() { return {}; }

PlanEnding Refused(std::string reason = "", std::string answer = "") {
  PlanEnding e;
  e.kind = Expect::kRefusal;
  e.reason = std::move(reason);
  e.answer = std::move(answer);
  return e;
}

PlanEnding Asked(std::vector<std::string> candidates, std::string question = "which one?") {
  PlanEnding e;
  e.kind = Expect::kClarification;
  e.candidates = std::move(candidates);
  e.answer = std::move(question);
  return e;
}

// A one-scenario suite around SceneJson() with the given fields.
Scenario One(json fields) {
  json scenario = {{"id", "x"}, {"scene", SceneJson()}, {"command", "do it"}};
  for (auto& [key, value] : fields.items()) scenario[key] = value;
  const json suite = {{"version", 1}, {"suite", "t"}, {"scenarios", json::array({scenario})}};
  return ParseSuite(suite.dump()).scenarios.front();
}

TEST(Suite, ParsesScenariosAndExpandsSelectors) {
  const Suite suite = ParseSuite(SuiteJson().dump());
  EXPECT_EQ(suite.name, "t");
  ASSERT_EQ(suite.scenarios.size(), 3u);
  EXPECT_EQ(suite.scenarios[0].term, "left_of");
  EXPECT_EQ(suite.scenarios[0].max_steps, 0);  // the agent's own budget
  // {"category": "fruit"}: the banana and the apple, one term each.
  const std::vector<GoalTerm> fruits = suite.scenarios[1].goal.Flattened();
  ASSERT_EQ(fruits.size(), 2u);
  EXPECT_EQ(fruits[0].set.object, "011_banana");
  EXPECT_EQ(fruits[1].set.object, "013_apple");
  EXPECT_TRUE(suite.scenarios[2].expect_refusal());
  EXPECT_TRUE(suite.scenarios[2].goal.empty());
  EXPECT_EQ(suite.scenarios[0].commands, std::vector<std::string>{"Place the banana to the left of the plate"});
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

  s = SuiteJson();
  s["scenarios"][2]["reason"] = "missing_objekt";
  EXPECT_THAT(ErrorOf(s), HasSubstr("did you mean \"missing_object\""));

  s = SuiteJson();
  s["scenarios"][0]["reason"] = "missing_object";
  EXPECT_THAT(ErrorOf(s), HasSubstr("only a scenario that expects a refusal has a reason"));

  s = SuiteJson();
  s["scenarios"][2]["category"] = "clarification";
  s["scenarios"][2].erase("expect");
  EXPECT_THAT(ErrorOf(s), HasSubstr("(no_pineapple).candidates"));
  s["scenarios"][2]["candidates"] = {"011_banana", "016_pear"};
  EXPECT_THAT(ErrorOf(s), HasSubstr("candidates[1]"));

  s = SuiteJson();
  s["scenarios"][0]["commands"] = {"put it there"};
  EXPECT_THAT(ErrorOf(s), HasSubstr("either \"command\""));

  s = SuiteJson();
  s["scenarios"][1]["goal"][0]["at_least"] = 3;
  EXPECT_THAT(ErrorOf(s), HasSubstr("goal[0].at_least"));

  s = SuiteJson();
  s["scenarios"][0]["tags"] = {"Polite"};
  EXPECT_THAT(ErrorOf(s), HasSubstr("tags[0]"));

  EXPECT_THAT(ErrorOf(json::parse(R"({"version": 1, "suite": "x", "scenarios": []})")),
              HasSubstr("non-empty list"));
  EXPECT_THROW(ReadSuiteFile("/nonexistent/suite.json"), scene::InputError);
}

TEST(Goal, HoldsOnlyWhenEveryPredicateHoldsAndNothingElseMoved) {
  const Suite suite = ParseSuite(SuiteJson().dump());
  const Scenario& left = suite.scenarios[0];
  // The banana to the plate's left (+y), clear of it: met.
  const scene::Scene good = Moved(left.scene, "011_banana", {-0.05, 0.2, 0.0});
  const GoalCheck met = CheckGoal(left, good, Done());
  EXPECT_TRUE(met.met) << (met.failures.empty() ? "" : met.failures[0]);
  // To its right: the predicate fails, and says so.
  const GoalCheck right =
      CheckGoal(left, Moved(left.scene, "011_banana", {0.05, -0.2, 0.0}), Done());
  EXPECT_FALSE(right.met);
  ASSERT_FALSE(right.failures.empty());
  EXPECT_THAT(right.failures[0], HasSubstr("011_banana"));
  // Met, but the apple (named by no goal) moved 3 cm.
  const GoalCheck disturbed = CheckGoal(left, Moved(good, "013_apple", {0.25, -0.15, 0.0}), Done());
  EXPECT_FALSE(disturbed.met);
  EXPECT_THAT(disturbed.failures.back(), HasSubstr("013_apple moved 0.030 m"));
  // A refusal is a failure where success was expected.
  EXPECT_FALSE(CheckGoal(left, good, Refused()).met);
  // Still in the gripper: a failure naming it.
  scene::Scene held = left.scene;
  held.held = *held.Find("011_banana");
  held.objects.erase(held.objects.begin() + 2);
  const GoalCheck in_hand = CheckGoal(left, held, Done());
  EXPECT_FALSE(in_hand.met);
  EXPECT_THAT(in_hand.failures[0], HasSubstr("still in the gripper"));
}

TEST(Goal, EveryFruitInsideTheBowl) {
  const Suite suite = ParseSuite(SuiteJson().dump());
  const Scenario& bowl = suite.scenarios[1];
  const scene::Object& b = *bowl.scene.Find("024_bowl");
  scene::Scene one =
      Moved(bowl.scene, "013_apple", {b.position.x(), b.position.y(), b.InnerBottom()});
  EXPECT_FALSE(CheckGoal(bowl, one, Done()).met);  // the banana is still out
  // The banana beside the apple in the bowl (contents may touch).
  scene::Scene both = Moved(one, "013_apple", {0.2 - 0.03, 0.15 + 0.03, b.InnerBottom()});
  both = Moved(both, "011_banana", {0.2 + 0.02, 0.15 - 0.04, b.InnerBottom()});
  both.Find("011_banana")->yaw = 0.3;
  const GoalCheck check = CheckGoal(bowl, both, Done());
  EXPECT_TRUE(check.met) << (check.failures.empty() ? "" : check.failures[0]);
}

TEST(Goal, ARefusalIsExpectedAndNothingMayMove) {
  const Suite suite = ParseSuite(SuiteJson().dump());
  const Scenario& refuse = suite.scenarios[2];
  EXPECT_TRUE(CheckGoal(refuse, refuse.scene, Refused()).met);
  EXPECT_FALSE(CheckGoal(refuse, refuse.scene, Done()).met);
  EXPECT_FALSE(CheckGoal(refuse, Moved(refuse.scene, "013_apple", {0.0, -0.2, 0.0}), Refused()).met);
}

TEST(Goal, AnyFruitOnThePlateAndABowlOnEitherSide) {
  // Breakfast as a person would accept it: a fruit (any) on the plate, the bowl beside the plate
  // on either side.
  const Scenario s = One({{"category", "high_level"},
                          {"goal", json::parse(R"([
      {"object": {"category": "fruit"}, "quantifier": "any", "relation": "on_top_of",
       "reference": "029_plate"},
      {"any_of": [{"object": "024_bowl", "relation": "left_of", "reference": "029_plate"},
                  {"object": "024_bowl", "relation": "right_of", "reference": "029_plate"}]}])")}});
  const scene::Object& plate = *s.scene.Find("029_plate");
  scene::Scene apple_on =
      Moved(s.scene, "013_apple", {plate.position.x(), plate.position.y(), plate.top()});
  // The bowl stands at (0.2, 0.15): behind the plate, neither side.
  GoalCheck check = CheckGoal(s, apple_on, Done());
  EXPECT_FALSE(check.met);
  apple_on = Moved(apple_on, "024_bowl", {0.05, -0.22, 0.0});  // right of the plate
  check = CheckGoal(s, apple_on, Done());
  EXPECT_TRUE(check.met) << ::testing::PrintToString(check.failures);
  // The banana instead of the apple: also a fruit.
  scene::Scene banana_on =
      Moved(s.scene, "011_banana", {plate.position.x(), plate.position.y(), plate.top()});
  banana_on = Moved(banana_on, "024_bowl", {0.05, 0.22, 0.0});  // left of it
  check = CheckGoal(s, banana_on, Done());
  EXPECT_TRUE(check.met) << (check.failures.empty() ? "" : check.failures[0]);
  // No fruit on the plate: the failure says how many held.
  check = CheckGoal(s, Moved(s.scene, "024_bowl", {0.05, 0.21, 0.0}), Done());
  EXPECT_FALSE(check.met);
  EXPECT_THAT(check.failures.front(), HasSubstr("only 0 of 2 hold, 1 needed"));
}

TEST(Goal, HeldMovedAndNegatedTerms) {
  const Scenario pick = One({{"category", "simple"},
                             {"term", "pick"},
                             {"goal", json::parse(R"([{"held": "011_banana"}])")}});
  scene::Scene holding = pick.scene;
  holding.held = *holding.Find("011_banana");
  std::erase_if(holding.objects, [](const scene::Object& o) { return o.id == "011_banana"; });
  EXPECT_TRUE(CheckGoal(pick, holding, Done()).met);
  EXPECT_FALSE(CheckGoal(pick, pick.scene, Done()).met);

  const Scenario away = One({{"category", "simple"},
                             {"term", "move"},
                             {"goal", json::parse(R"([{"object": "013_apple", "moved_at_least": 0.05},
                                                       {"held": null}])")}});
  EXPECT_FALSE(CheckGoal(away, Moved(away.scene, "013_apple", {0.25, -0.15, 0.0}), Done()).met);
  EXPECT_TRUE(CheckGoal(away, Moved(away.scene, "013_apple", {0.15, -0.1, 0.0}), Done()).met);

  const Scenario not_bowl = One({{"category", "simple"},
                                 {"term", "not_inside"},
                                 {"goal", json::parse(R"([{"object": "013_apple", "relation":
                                     "inside", "reference": "024_bowl", "not": true}])")}});
  EXPECT_TRUE(CheckGoal(not_bowl, not_bowl.scene, Done()).met);
  const scene::Object& bowl = *not_bowl.scene.Find("024_bowl");
  EXPECT_FALSE(CheckGoal(not_bowl,
                         Moved(not_bowl.scene, "013_apple",
                               {bowl.position.x(), bowl.position.y(), bowl.InnerBottom()}),
                         Done())
                   .met);
}

TEST(Goal, RefusalsForTheRightReasonAndQuestionsAboutTheRightObjects) {
  const Scenario knife = One({{"category", "infeasible"},
                              {"reason", "missing_object"},
                              {"mentions", {"knife"}}});
  EXPECT_TRUE(CheckGoal(knife, knife.scene,
                        Refused("missing_object", "There is no knife on the table."))
                  .met);
  const GoalCheck wrong =
      CheckGoal(knife, knife.scene, Refused("not_understood", "I do not understand."));
  EXPECT_FALSE(wrong.met);
  EXPECT_THAT(wrong.failures[0], HasSubstr("another reason (not_understood"));
  EXPECT_THAT(wrong.failures[1], HasSubstr("does not mention 'knife'"));

  const Scenario which =
      One({{"category", "clarification"}, {"candidates", {"011_banana", "013_apple"}}});
  EXPECT_TRUE(CheckGoal(which, which.scene, Asked({"013_apple", "011_banana"})).met);
  EXPECT_FALSE(CheckGoal(which, which.scene, Asked({"013_apple"})).met);
  EXPECT_FALSE(CheckGoal(which, which.scene, Refused()).met);
  EXPECT_FALSE(CheckGoal(which, Moved(which.scene, "013_apple", {0.0, -0.2, 0.0}),
                         Asked({"013_apple", "011_banana"}))
                   .met);
  // A question where a success was expected fails too.
  const Scenario left = ParseSuite(SuiteJson().dump()).scenarios[0];
  EXPECT_FALSE(CheckGoal(left, left.scene, Asked({"011_banana"})).met);
}

}  // namespace
}  // namespace placewise::eval
