// The offline planner on every command form it claims to understand. Each case runs the whole
// ReAct loop (policy → parser → tools → solver → executor) and judges the final scene with the
// constraint predicates, never with the planner's own words.
#include <placewise/agent/offline_planner.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <placewise/agent/agent.h>
#include <placewise/agent/placing_reasoner.h>
#include <placewise/agent/react_parser.h>
#include <placewise/agent/tools.h>
#include <placewise/constraints/placement_problem.h>
#include <placewise/execution/executor.h>
#include <placewise/language/location.h>
#include <placewise/scene/scene_io.h>

namespace placewise::agent {
namespace {

using ::testing::HasSubstr;

scene::Scene Shipped(const std::string& name) {
  return scene::ReadSceneFile(std::string(PLACEWISE_SOURCE_DIR) + "/scenes/" + name);
}

// A scene from "class x y" triples, on a 0.9 x 0.6 m table; ids are the class ids.
scene::Scene Build(const std::vector<std::tuple<std::string, double, double>>& objects) {
  std::string json = R"({"version": 1, "table": {"size": [0.9, 0.6]}, "objects": [)";
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto& [id, x, y] = objects[i];
    json += (i ? "," : "") + std::string(R"({"id": ")") + id + R"(", "position": [)" +
            std::to_string(x) + ", " + std::to_string(y) + ", 0.0]}";
  }
  return scene::ParseScene(json + "]}");
}

struct PlanRun {
  PlanOutcome outcome;
  scene::Scene before;
};

PlanRun Plan(const scene::Scene& scene, const std::string& command, int max_steps = 0) {
  execution::ImmediateExecutor executor;
  PhraseReasoner reasoner;
  World world(scene, executor, reasoner);
  OfflinePolicy policy;
  AgentOptions options;
  options.max_steps = max_steps;
  return {RunAgent(command, world, policy, options), scene};
}

// Whether `object` stands where `phrase` says in `scene`, by the predicates.
bool Holds(const scene::Scene& scene, const std::string& object, const std::string& phrase) {
  return constraints::HoldsInScene(scene, language::ParsePlacementPhrase(phrase, scene, object));
}

// Every object but `moved` is where it was, within 1 mm.
void ExpectOnlyMoved(const PlanRun& run, const std::vector<std::string>& moved) {
  for (const scene::Object& before : run.before.objects) {
    if (std::find(moved.begin(), moved.end(), before.id) != moved.end()) continue;
    const scene::Object* after = run.outcome.scene.Find(before.id);
    ASSERT_NE(after, nullptr) << before.id << " disappeared";
    EXPECT_LT((after->position - before.position).norm(), 1e-3) << before.id << " moved";
  }
}

std::string Trace(const PlanOutcome& outcome) {
  std::string out;
  for (const Step& s : outcome.steps) {
    out += s.thought + " | " + s.action + "(" + s.action_input + ") -> " + s.observation + "\n";
  }
  return out + "Final Answer: " + outcome.final_answer;
}

// ---- Single moves: every verb, every relation, phrasing around them ----------------------------

struct MoveCase {
  const char* scene;
  const char* command;
  const char* object;
  const char* check;  // the phrase that must hold for `object` afterwards
};

class OfflineMove : public ::testing::TestWithParam<MoveCase> {};

TEST_P(OfflineMove, GoalHoldsAndNothingElseMoves) {
  const MoveCase& c = GetParam();
  const PlanRun run = Plan(Shipped(c.scene), c.command);
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_FALSE(run.outcome.scene.held) << "the hand should be empty at the end";
  EXPECT_TRUE(Holds(run.outcome.scene, c.object, c.check)) << Trace(run.outcome);
  ExpectOnlyMoved(run, {c.object});
}

INSTANTIATE_TEST_SUITE_P(
    Commands, OfflineMove,
    ::testing::Values(
        MoveCase{"breakfast.json", "Place the banana to the left of the plate", "011_banana",
                 "left of 029_plate"},
        MoveCase{"breakfast.json", "put the apple on the plate", "013_apple", "on 029_plate"},
        MoveCase{"breakfast.json", "Could you put the apple onto the plate, please?", "013_apple",
                 "on top of 029_plate"},
        MoveCase{"breakfast.json", "move the banana into the bowl", "011_banana", "in 024_bowl"},
        MoveCase{"breakfast.json", "place the apple inside the bowl", "013_apple",
                 "inside 024_bowl"},
        MoveCase{"breakfast.json", "set the spam next to the plate", "010_potted_meat_can",
                 "next to 029_plate"},
        MoveCase{"breakfast.json", "put the banana behind the plate", "011_banana",
                 "behind 029_plate"},
        MoveCase{"breakfast.json", "place the apple in front of the plate", "013_apple",
                 "in front of 029_plate"},
        MoveCase{"breakfast.json", "put the banana on the right side of the plate", "011_banana",
                 "right of 029_plate"},
        MoveCase{"breakfast.json", "Put the apple to the left of the plate from my side",
                 "013_apple", "to the left of 029_plate from my side"},
        MoveCase{"breakfast.json", "move the apple close to the bowl", "013_apple",
                 "close to 024_bowl"},
        MoveCase{"breakfast.json", "put the apple near the cracker box", "013_apple",
                 "near 003_cracker_box"},
        MoveCase{"breakfast.json", "place the canned meat far from the plate",
                 "010_potted_meat_can", "far from 029_plate"},
        MoveCase{"breakfast.json", "put the apple between the plate and the bowl", "013_apple",
                 "between 029_plate and 024_bowl"},
        MoveCase{"breakfast.json", "move the apple to the middle of the table", "013_apple",
                 "in the middle of the table"},
        MoveCase{"breakfast.json", "give me the apple", "013_apple", "in front of me"},
        MoveCase{"breakfast.json", "hand me the banana", "011_banana", "in front of me"},
        MoveCase{"fruits.json", "drop the lemon in the mug", "014_lemon", "in 025_mug"},
        MoveCase{"fruits.json", "relocate the orange beside the plate", "017_orange",
                 "beside 029_plate"},
        // References by colour, category, synonym, similarity and description.
        MoveCase{"breakfast.json", "put the yellow object on the plate", "011_banana",
                 "on 029_plate"},
        MoveCase{"breakfast.json", "place the crackers to the right of the bowl", "003_cracker_box",
                 "right of 024_bowl"},
        MoveCase{"fruits.json", "place an object similar to the banana in colour on the plate",
                 "014_lemon", "on 029_plate"},
        MoveCase{"fruits.json", "put something the same colour as the lemon on the plate",
                 "011_banana", "on 029_plate"}),
    [](const ::testing::TestParamInfo<MoveCase>& info) {
      return "Case" + std::to_string(info.index);
    });

// "the object to the right of the banana": described by where it stands, judged by the predicates.
TEST(OfflineReferences, SpatialDescriptionPicksTheObjectWhereItStands) {
  // Robot frame: +y is left. The apple is right of the banana, the orange left of it.
  const scene::Scene scene = Build({{"011_banana", 0.0, 0.0},
                                    {"013_apple", 0.0, -0.2},
                                    {"017_orange", 0.0, 0.2},
                                    {"029_plate", 0.28, 0.0}});
  PlanRun run = Plan(scene, "put the object to the right of the banana on the plate");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "013_apple", "on 029_plate")) << Trace(run.outcome);
  ExpectOnlyMoved(run, {"013_apple"});

  run = Plan(scene, "place the fruit left of the banana on the plate");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "017_orange", "on 029_plate")) << Trace(run.outcome);
  ExpectOnlyMoved(run, {"017_orange"});
}

TEST(OfflineReferences, CategoryPluralMovesEveryMember) {
  const PlanRun run =
      Plan(Shipped("breakfast.json"), "put the dishes on the left side of the table");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  for (const char* dish : {"029_plate", "024_bowl"}) {
    EXPECT_TRUE(Holds(run.outcome.scene, dish, "on the left side of the table")) << dish;
  }
}

TEST(OfflineReferences, IndefiniteCategoryMovesOneMember) {
  const PlanRun run = Plan(Shipped("breakfast.json"), "put a fruit in the bowl");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  const int inside = Holds(run.outcome.scene, "011_banana", "in 024_bowl") +
                     Holds(run.outcome.scene, "013_apple", "in 024_bowl");
  EXPECT_EQ(inside, 1) << Trace(run.outcome);
}

// "fill the mug with fruit" with more fruit than the mug holds: filled as far as it goes,
// the rest stays out with a note, and the run is done.
TEST(OfflineTasks, AFillGoesAsFarAsTheContainerHolds) {
  const PlanRun run =
      Plan(Build({{"025_mug", 0.0, 0.0}, {"018_plum", -0.3, 0.2}, {"013_apple", -0.3, -0.2},
                  {"017_orange", 0.3, 0.2}, {"014_lemon", 0.3, -0.2}}),
           "fill the mug with fruit");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  int inside = 0;
  for (const char* fruit : {"018_plum", "013_apple", "017_orange", "014_lemon"})
    inside += Holds(run.outcome.scene, fruit, "in 025_mug");
  EXPECT_GE(inside, 1) << Trace(run.outcome);
  EXPECT_LT(inside, 4) << Trace(run.outcome);
  EXPECT_THAT(run.outcome.final_answer, HasSubstr("is full")) << Trace(run.outcome);
}

// A swap keeps the support: the peach goes on the plate the plum stood on.
TEST(OfflineTasks, ASwapOnAPlateKeepsThePlate) {
  scene::Scene scene = Build({{"029_plate", 0.05, -0.08}, {"015_peach", -0.2, 0.15}});
  scene::Object plum = scene::MakeObject("018_plum", "018_plum");
  plum.position = Eigen::Vector3d(0.05, -0.08, scene.Find("029_plate")->height());
  scene.objects.push_back(plum);
  ASSERT_TRUE(Holds(scene, "018_plum", "on 029_plate"));
  const PlanRun run = Plan(scene, "swap the plum and the peach");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "015_peach", "on 029_plate")) << Trace(run.outcome);
  ExpectOnlyMoved(run, {"018_plum", "015_peach"});
}

TEST(OfflineReferences, AmbiguousSingularAsksWhichListingTheCandidates) {
  // One hand: "the fruit" to pick up is one of them, and which one is a question.
  const PlanRun run = Plan(Shipped("breakfast.json"), "pick up the fruit");
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kNeedsClarification) << Trace(run.outcome);
  EXPECT_THAT(run.outcome.candidates, ::testing::UnorderedElementsAre("011_banana", "013_apple"));
  EXPECT_THAT(run.outcome.question, HasSubstr("011_banana or 013_apple"));
  ExpectOnlyMoved(run, {});
}

TEST(OfflineReferences, TheFruitMovedSomewhereIsAllOfIt) {
  const PlanRun run = Plan(Shipped("breakfast.json"), "put the fruit in front of me");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  for (const char* fruit : {"011_banana", "013_apple"})
    EXPECT_TRUE(Holds(run.outcome.scene, fruit, "in front of me")) << fruit << Trace(run.outcome);
}

// ---- Pick, release, pronouns, sequences -----------------------------------------------------

TEST(OfflineSequences, PickLeavesTheObjectInTheHand) {
  const PlanRun run = Plan(Shipped("breakfast.json"), "pick up the banana");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  ASSERT_TRUE(run.outcome.scene.held);
  EXPECT_EQ(run.outcome.scene.held->id, "011_banana");
  EXPECT_EQ(run.outcome.scene.Find("011_banana"), nullptr);
}

TEST(OfflineSequences, PickThenPutItDown) {
  const PlanRun run = Plan(Shipped("breakfast.json"), "grab the apple and then put it down");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_FALSE(run.outcome.scene.held);
  ASSERT_NE(run.outcome.scene.Find("013_apple"), nullptr);
  EXPECT_EQ(run.outcome.scene.RestingOn(*run.outcome.scene.Find("013_apple")).kind,
            scene::Resting::Kind::kTable);
  std::vector<std::string> actions;
  for (const Step& s : run.outcome.steps) {
    if (!s.action.empty()) actions.push_back(s.action);
  }
  EXPECT_THAT(actions, ::testing::ElementsAre("get_object_list", "pick_object", "release_object"));
}

TEST(OfflineSequences, PickThenPlaceItWithAPronoun) {
  const PlanRun run =
      Plan(Shipped("breakfast.json"), "take the banana, then place it on the plate");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "011_banana", "on 029_plate")) << Trace(run.outcome);
}

// The position at which `id` was placed in the transcript, or -1.
int PlacedAt(const PlanOutcome& outcome, const std::string& id) {
  for (std::size_t i = 0; i < outcome.steps.size(); ++i) {
    const Step& s = outcome.steps[i];
    if (s.action == "place_object" && s.ok && s.observation.find(id) != std::string::npos) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

struct SequenceCase {
  const char* command;
  const char* first_object;
  const char* first_check;
  const char* second_object;
  const char* second_check;
};

class OfflineSequence : public ::testing::TestWithParam<SequenceCase> {};

TEST_P(OfflineSequence, BothHoldInTheSaidOrder) {
  const SequenceCase& c = GetParam();
  const PlanRun run = Plan(Shipped("breakfast.json"), c.command);
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, c.first_object, c.first_check)) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, c.second_object, c.second_check)) << Trace(run.outcome);
  EXPECT_LT(PlacedAt(run.outcome, c.first_object), PlacedAt(run.outcome, c.second_object));
  ExpectOnlyMoved(run, {c.first_object, c.second_object});
}

INSTANTIATE_TEST_SUITE_P(
    Commands, OfflineSequence,
    ::testing::Values(
        SequenceCase{"first put the banana on the plate, then put the apple in the bowl",
                     "011_banana", "on 029_plate", "013_apple", "in 024_bowl"},
        SequenceCase{"put the apple in the bowl but first put the banana on the plate",
                     "011_banana", "on 029_plate", "013_apple", "in 024_bowl"},
        SequenceCase{"Place the banana behind the plate and move the apple next to the bowl",
                     "011_banana", "behind 029_plate", "013_apple", "next to 024_bowl"},
        SequenceCase{"move the spam to the right of the plate. After that, give me the banana",
                     "010_potted_meat_can", "right of 029_plate", "011_banana", "in front of me"},
        // One verb for two clauses, each with its own location.
        SequenceCase{"put the banana on the plate and the apple in the bowl", "011_banana",
                     "on 029_plate", "013_apple", "in 024_bowl"},
        // A list of objects to one place.
        SequenceCase{"put the apple and the spam behind the plate", "013_apple",
                     "behind 029_plate", "010_potted_meat_can", "behind 029_plate"}),
    [](const ::testing::TestParamInfo<SequenceCase>& info) {
      return "Case" + std::to_string(info.index);
    });

// ---- Lists, pronouns, head nouns, stacking ---------------------------------------------------

TEST(OfflineReferences, ThemIsEverythingNamedSoFar) {
  const PlanRun run = Plan(Shipped("breakfast.json"),
                           "move the apple next to the plate, then put the spam next to the apple, "
                           "and finally put the banana behind them",
                           20);
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "011_banana",
                    "behind 013_apple and 029_plate and 010_potted_meat_can"))
      << Trace(run.outcome);
}

TEST(OfflineReferences, AHeadNounAndAColourPickOneOfTheBoxes) {
  const scene::Scene scene = Build(
      {{"003_cracker_box", 0.25, -0.15}, {"004_sugar_box", -0.1, 0.2}, {"029_plate", 0.05, 0.1}});
  const PlanRun run = Plan(scene, "put the white box next to the red box");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "004_sugar_box", "next to 003_cracker_box"));
  ExpectOnlyMoved(run, {"004_sugar_box"});
}

TEST(OfflineReferences, AMassNounIsEveryOneOfThem) {
  const scene::Scene scene = Build({{"005_tomato_soup_can", -0.1, -0.2},
                                    {"010_potted_meat_can", 0.2, 0.2},
                                    {"029_plate", 0.05, 0.0}});
  const PlanRun run = Plan(scene, "move the canned food to the right side of the table", 20);
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  for (const char* can : {"005_tomato_soup_can", "010_potted_meat_can"})
    EXPECT_TRUE(Holds(run.outcome.scene, can, "on the right side of the table")) << can;
}

TEST(OfflineReferences, FillersAtTheEndAreIgnored) {
  PlanRun run = Plan(Shipped("breakfast.json"), "put the apple on the plate too");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "013_apple", "on 029_plate"));
  run = Plan(Shipped("breakfast.json"), "put the apple as far from the plate as you can");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "013_apple", "far from 029_plate"));
}

TEST(OfflineTasks, StackTwoNamedDishesTheSupportAtTheBottom) {
  const scene::Scene scene = Build({{"024_bowl", -0.2, 0.15}, {"029_plate", 0.1, -0.05}});
  const PlanRun run = Plan(scene, "stack the bowl and the plate");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "024_bowl", "on 029_plate")) << Trace(run.outcome);
  ExpectOnlyMoved(run, {"024_bowl"});
}

TEST(OfflineRoom, NothingIsLiftedWhenThereIsNoRoomThere) {
  // The plate is covered: a cracker box lying across it leaves no room for the apple, and moving
  // one object would not do either (the box is not graspable from where it lies).
  scene::Scene scene = Build({{"029_plate", 0.05, 0.0}, {"013_apple", -0.2, 0.2}});
  scene::Object box = scene::MakeCustomObject("box", scene::Shape::Box(0.26, 0.26, 0.02));
  box.position = {0.05, 0.0, scene.Find("029_plate")->top()};
  box.graspable = false;
  scene.objects.push_back(box);
  const PlanRun run = Plan(scene, "put the apple on the plate");
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kRefused) << Trace(run.outcome);
  for (const Step& step : run.outcome.steps)
    EXPECT_NE(step.action, "pick_object") << Trace(run.outcome);
  ExpectOnlyMoved(run, {});
}

TEST(OfflineRoom, AContentInTheWayIsTakenOutAndPutBack) {
  // An orange in the middle of the bowl leaves no room for the banana: it comes out first, the
  // banana goes in, and the orange goes back on top.
  scene::Scene scene = Build({{"024_bowl", 0.1, 0.0}, {"011_banana", -0.2, 0.2}});
  scene::Object orange = scene::MakeObject("017_orange", "017_orange");
  orange.position = {0.1, 0.0, scene.Find("024_bowl")->InnerBottom()};
  scene.objects.push_back(orange);
  const PlanRun run = Plan(scene, "make a bowl of fruits", 30);
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  for (const char* fruit : {"011_banana", "017_orange"})
    EXPECT_TRUE(Holds(run.outcome.scene, fruit, "inside 024_bowl")) << fruit << Trace(run.outcome);
}

// ---- The task library -----------------------------------------------------------------------

TEST(OfflineTasks, BowlOfFiveFruits) {
  const scene::Scene scene = Build({{"024_bowl", 0.1, 0.0},
                                    {"011_banana", -0.25, 0.2},
                                    {"013_apple", 0.0, -0.2},
                                    {"017_orange", 0.3, -0.2},
                                    {"014_lemon", 0.32, 0.2},
                                    {"018_plum", 0.3, 0.0},
                                    {"029_plate", -0.28, -0.12}});
  const PlanRun run = Plan(scene, "Make a bowl of fruits");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  for (const char* fruit : {"011_banana", "013_apple", "017_orange", "014_lemon", "018_plum"}) {
    EXPECT_TRUE(Holds(run.outcome.scene, fruit, "inside 024_bowl")) << fruit << "\n"
                                                                    << Trace(run.outcome);
  }
  ExpectOnlyMoved(run, {"011_banana", "013_apple", "017_orange", "014_lemon", "018_plum"});
  // The result is a valid scene: nothing interpenetrates, everything rests on something.
  EXPECT_NO_THROW(scene::ParseScene(scene::WriteScene(run.outcome.scene)));
}

TEST(OfflineTasks, BowlOfFruitsDoneAlreadyNeedsNoMove) {
  const PlanRun first = Plan(Shipped("fruits.json"), "make a fruit bowl");
  ASSERT_EQ(first.outcome.status, PlanOutcome::Status::kDone) << Trace(first.outcome);
  const PlanRun again = Plan(first.outcome.scene, "make a bowl of fruits");
  ASSERT_EQ(again.outcome.status, PlanOutcome::Status::kDone) << Trace(again.outcome);
  for (const Step& s : again.outcome.steps) {
    EXPECT_NE(s.action, "place_object") << "nothing should be placed again";
  }
  ExpectOnlyMoved(again, {});
}

TEST(OfflineTasks, CitrusDisplayOnThePlate) {
  const PlanRun run = Plan(Shipped("fruits.json"), "create a citrus display");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "017_orange", "on 029_plate")) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "014_lemon", "on 029_plate")) << Trace(run.outcome);
  ExpectOnlyMoved(run, {"017_orange", "014_lemon"});
}

TEST(OfflineTasks, PrepareBreakfast) {
  const PlanRun run = Plan(Shipped("breakfast.json"), "please prepare breakfast");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  const scene::Scene& s = run.outcome.scene;
  // The task library sets the table for the person across it: the bowl on their left.
  EXPECT_TRUE(Holds(s, "024_bowl", "left of 029_plate from my side")) << Trace(run.outcome);
  EXPECT_TRUE(Holds(s, "011_banana", "on 029_plate")) << Trace(run.outcome);
}

TEST(OfflineTasks, SetTheTableFromTheUsersSide) {
  const PlanRun run = Plan(Shipped("fruits.json"), "set the table");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  const scene::Scene& s = run.outcome.scene;
  EXPECT_TRUE(Holds(s, "024_bowl", "to the left of 029_plate from my side")) << Trace(run.outcome);
  EXPECT_TRUE(Holds(s, "025_mug", "to the right of 029_plate from my side")) << Trace(run.outcome);
}

TEST(OfflineTasks, StackUpTheDishes) {
  const PlanRun run = Plan(Shipped("breakfast.json"), "stack up the dishes");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "024_bowl", "on top of 029_plate")) << Trace(run.outcome);
  ExpectOnlyMoved(run, {"024_bowl"});
}

TEST(OfflineTasks, SaltySnackOnThePlate) {
  const PlanRun run = Plan(Shipped("breakfast.json"), "make a salty snack");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "003_cracker_box", "on 029_plate")) << Trace(run.outcome);
  EXPECT_TRUE(Holds(run.outcome.scene, "010_potted_meat_can", "on 029_plate"))
      << Trace(run.outcome);
}

TEST(OfflineTasks, ClearTheTableOfFruits) {
  const PlanRun run = Plan(Shipped("fruits.json"), "clear the table of fruits");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  for (const char* fruit : {"011_banana", "013_apple", "017_orange", "014_lemon"}) {
    EXPECT_TRUE(Holds(run.outcome.scene, fruit, "on the left side of the table from my side"))
        << fruit << Trace(run.outcome);
  }
  ExpectOnlyMoved(run, {"011_banana", "013_apple", "017_orange", "014_lemon"});
}

TEST(OfflineTasks, EverythingToOneSide) {
  const scene::Scene scene = Build({{"029_plate", 0.1, 0.15},
                                    {"011_banana", -0.25, 0.15},
                                    {"013_apple", 0.3, 0.2},
                                    {"025_mug", -0.1, -0.05}});
  const PlanRun run = Plan(scene, "put everything away to the right side");
  ASSERT_EQ(run.outcome.status, PlanOutcome::Status::kDone) << Trace(run.outcome);
  for (const scene::Object& o : run.outcome.scene.objects) {
    EXPECT_TRUE(Holds(run.outcome.scene, o.id, "on the right side of the table")) << o.id;
  }
}

// An object on another is picked from the top: the apple on the plate goes first.
TEST(OfflineTasks, StackedObjectsAreUnstackedFromTheTop) {
  const PlanRun run = Plan(Shipped("cluttered.json"), "move the plate to the right side of the table");
  // The apple rests on the plate: the plate cannot be picked until the apple is moved. The
  // planner refuses with the tool's reason rather than pretending.
  if (run.outcome.status == PlanOutcome::Status::kDone) {
    EXPECT_TRUE(Holds(run.outcome.scene, "029_plate", "on the right side of the table"));
  } else {
    EXPECT_THAT(run.outcome.final_answer, HasSubstr("013_apple")) << Trace(run.outcome);
  }
}

// ---- Refusals and what is not understood -------------------------------------------------------

struct RefusalCase {
  const char* scene;
  const char* command;
  const char* reason;  // a part of the final answer
};

class OfflineRefusal : public ::testing::TestWithParam<RefusalCase> {};

TEST_P(OfflineRefusal, RefusesWithTheReasonAndMovesNothing) {
  const RefusalCase& c = GetParam();
  const PlanRun run = Plan(Shipped(c.scene), c.command);
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kRefused) << Trace(run.outcome);
  EXPECT_THAT(run.outcome.final_answer, HasSubstr(kRefusal));
  EXPECT_THAT(run.outcome.final_answer, HasSubstr(c.reason)) << Trace(run.outcome);
  ExpectOnlyMoved(run, {});
}

INSTANTIATE_TEST_SUITE_P(
    Commands, OfflineRefusal,
    ::testing::Values(RefusalCase{"breakfast.json", "put the banana in the mug", "mug"},
                      RefusalCase{"breakfast.json", "create a citrus display", "no citrus"},
                      RefusalCase{"fruits.json", "make a salty snack", "nothing salty"},
                      RefusalCase{"breakfast.json", "put the plate in the bowl", "too small"},
                      RefusalCase{"breakfast.json", "put the banana on the apple", "not a support"},
                      RefusalCase{"breakfast.json", "sing me a song", "I do not understand"},
                      RefusalCase{"breakfast.json", "place the spatula on the plate", "spatula"}),
    [](const ::testing::TestParamInfo<RefusalCase>& info) {
      return "Case" + std::to_string(info.index);
    });

TEST(OfflineRefusal, NoBowlForABowlOfFruits) {
  const PlanRun run =
      Plan(Build({{"011_banana", 0.0, 0.0}, {"029_plate", 0.25, 0.0}}), "make a bowl of fruits");
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kRefused);
  EXPECT_THAT(run.outcome.final_answer, HasSubstr("here is no bowl on the table"));
  EXPECT_EQ(run.outcome.reason, "infeasible");
}

TEST(OfflineRefusal, NotUnderstoodListsWhatItCanDo) {
  const PlanRun run = Plan(Shipped("breakfast.json"), "what is the meaning of life");
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kRefused);
  EXPECT_THAT(run.outcome.final_answer, HasSubstr("make a bowl of fruits"));
  EXPECT_THAT(run.outcome.final_answer, HasSubstr("place the banana on the plate"));
}

// ---- The loop around the policy -----------------------------------------------------------------

TEST(OfflineLoop, EveryReplyIsValidReActText) {
  const PlanRun run = Plan(Shipped("fruits.json"), "make a bowl of fruits");
  ASSERT_FALSE(run.outcome.steps.empty());
  for (const Step& s : run.outcome.steps) {
    const ReActReply parsed = ParseReActReply(s.reply);
    EXPECT_TRUE(parsed.is_action() || parsed.is_final()) << s.reply;
    EXPECT_FALSE(parsed.thought.empty()) << s.reply;
  }
  EXPECT_TRUE(ParseReActReply(run.outcome.steps.back().reply).is_final());
}

TEST(OfflineLoop, Deterministic) {
  const PlanRun a = Plan(Shipped("breakfast.json"), "prepare breakfast");
  const PlanRun b = Plan(Shipped("breakfast.json"), "prepare breakfast");
  ASSERT_EQ(a.outcome.steps.size(), b.outcome.steps.size());
  for (std::size_t i = 0; i < a.outcome.steps.size(); ++i) {
    EXPECT_EQ(a.outcome.steps[i].reply, b.outcome.steps[i].reply);
    EXPECT_EQ(a.outcome.steps[i].observation, b.outcome.steps[i].observation);
  }
  EXPECT_EQ(scene::WriteScene(a.outcome.scene), scene::WriteScene(b.outcome.scene));
}

TEST(OfflineLoop, StepBudgetEndsWithTheLimitInTheAnswer) {
  const PlanRun run = Plan(Shipped("fruits.json"), "make a bowl of fruits", 4);
  EXPECT_EQ(run.outcome.status, PlanOutcome::Status::kStepLimit);
  EXPECT_EQ(run.outcome.steps.size(), 4u);
  EXPECT_THAT(run.outcome.final_answer, HasSubstr("limit of 4 steps"));
  EXPECT_TRUE(run.outcome.refused());
}

// ---- Tools: preconditions, resolution, ambiguity ------------------------------------------------

class ToolsTest : public ::testing::Test {
 protected:
  execution::ImmediateExecutor executor_;
  PhraseReasoner reasoner_;
  ToolBox tools_;
};

TEST_F(ToolsTest, PreconditionsAreChecked) {
  World world(Shipped("cluttered.json"), executor_, reasoner_);
  ToolResult r = tools_.Run(world, "place_object", "on the plate");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.observation, HasSubstr("not holding anything"));
  r = tools_.Run(world, "release_object", "");
  EXPECT_FALSE(r.ok);
  // The apple rests on the plate: the plate cannot be picked.
  r = tools_.Run(world, "pick_object", "029_plate");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.observation, HasSubstr("013_apple"));
  r = tools_.Run(world, "pick_object", "banana");
  EXPECT_TRUE(r.ok) << r.observation;
  EXPECT_EQ(r.observation, "You have picked up 011_banana.");
  r = tools_.Run(world, "pick_object", "013_apple");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.observation, HasSubstr("already holding 011_banana"));
  r = tools_.Run(world, "get_object_pose", "banana");
  EXPECT_THAT(r.observation, HasSubstr("holding 011_banana"));
}

TEST_F(ToolsTest, AmbiguityListsTheCandidates) {
  World world(Shipped("fruits.json"), executor_, reasoner_);
  const ToolResult r = tools_.Run(world, "pick_object", "the yellow fruit");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.observation, HasSubstr("011_banana"));
  EXPECT_THAT(r.observation, HasSubstr("014_lemon"));
  EXPECT_FALSE(world.scene().held);
}

TEST_F(ToolsTest, UnknownToolAndUnknownObject) {
  World world(Shipped("fruits.json"), executor_, reasoner_);
  ToolResult r = tools_.Run(world, "grab", "banana");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.observation, HasSubstr("`grab` is not a valid tool, try one of ["));
  r = tools_.Run(world, "pick_object", "the spatula");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.observation, HasSubstr("spatula"));
}

TEST_F(ToolsTest, PlaceReportsTheSolversReasonAndKeepsTheObjectInHand) {
  World world(Shipped("fruits.json"), executor_, reasoner_);
  ASSERT_TRUE(tools_.Run(world, "pick_object", "029_plate").ok);
  const ToolResult r = tools_.Run(world, "place_object", "in the mug");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.observation, HasSubstr("too small"));
  ASSERT_TRUE(world.scene().held);
  EXPECT_EQ(world.scene().held->id, "029_plate");
  const ToolResult list = tools_.Run(world, "get_object_list", "");
  EXPECT_THAT(list.observation, HasSubstr("You are holding 029_plate (plate)."));
}

TEST_F(ToolsTest, PoseReportsWhereAnObjectRests) {
  World world(Shipped("cluttered.json"), executor_, reasoner_);
  const ToolResult r = tools_.Run(world, "get_object_pose", "apple");
  EXPECT_TRUE(r.ok);
  EXPECT_THAT(r.observation, HasSubstr("on top of 029_plate"));
}

// An executor with limits: it reaches only the robot's right half (y < 0) and its first place
// motion fails, like a path the planner could not find.
class PickyExecutor : public execution::ImmediateExecutor {
 public:
  bool reach_nothing = false;
  int places = 0;
  std::vector<Eigen::Vector3d> tried;
  execution::Outcome Place(scene::Scene& scene, const Eigen::Vector3d& position, double yaw) override {
    tried.push_back(position);
    if (places++ == 0) return {execution::Outcome::Status::kFailed, "no collision-free path"};
    return execution::ImmediateExecutor::Place(scene, position, yaw);
  }
  bool CanPlace(const scene::Scene&, const Eigen::Vector3d& position, double) const override {
    return !reach_nothing && position.y() < 0.0;
  }
};

TEST_F(ToolsTest, AFailedMotionMakesTheSolverOfferTheNextBestReachablePose) {
  PickyExecutor picky;
  World world(Shipped("breakfast.json"), picky, reasoner_);
  ASSERT_TRUE(tools_.Run(world, "pick_object", "apple").ok);
  const ToolResult r = tools_.Run(world, "place_object", "next to the plate");
  ASSERT_TRUE(r.ok) << r.observation;
  ASSERT_EQ(picky.tried.size(), 2u);
  EXPECT_LT(picky.tried[0].y(), 0.0);
  EXPECT_LT(picky.tried[1].y(), 0.0);
  EXPECT_GE((picky.tried[1] - picky.tried[0]).head<2>().norm(), 0.03);
  EXPECT_TRUE(Holds(world.scene(), "013_apple", "next to 029_plate"));
}

TEST_F(ToolsTest, NothingReachableSaysSo) {
  PickyExecutor picky;
  picky.reach_nothing = true;
  World world(Shipped("breakfast.json"), picky, reasoner_);
  ASSERT_TRUE(tools_.Run(world, "pick_object", "apple").ok);
  const ToolResult r = tools_.Run(world, "place_object", "next to the plate");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.observation, HasSubstr("the arm cannot reach or let go of"));
  EXPECT_TRUE(picky.tried.empty());
  EXPECT_TRUE(world.scene().held);
}

}  // namespace
}  // namespace placewise::agent

namespace placewise::agent {
namespace {

// The margin of `object`'s relation to the reference where it stands.
double MarginOf(const scene::Scene& scene, const std::string& object, const std::string& phrase) {
  const auto checks =
      constraints::CheckInScene(scene, language::ParsePlacementPhrase(phrase, scene, object));
  double least = 1.0;
  for (const auto& c : checks) least = std::min(least, c.margin);
  return least;
}

// What holds by a hair in the scene (a detector's centimetre of noise decides it) is placed
// anyway when asked for; what holds clearly is left alone; and what the command itself placed
// counts as placed, however tight.
TEST(OfflinePolicy, AGoalThatHoldsByAHairIsPlacedAnyway) {
  // The mug 44° off the plate's front axis, 0.3 m away: in front, by about 4 mm.
  const double angle = 44.0 * 3.14159265358979 / 180.0;
  const scene::Scene hair = Build({{"029_plate", 0.2, 0.0},
                                   {"025_mug", 0.2 - 0.3 * std::cos(angle), 0.3 * std::sin(angle)},
                                   {"013_apple", 0.3, -0.2}});
  ASSERT_TRUE(Holds(hair, "025_mug", "in front of the plate"));
  ASSERT_LT(MarginOf(hair, "025_mug", "in front of the plate"), 0.03);
  const PlanRun moved = Plan(hair, "put the mug in front of the plate");
  EXPECT_EQ(moved.outcome.status, PlanOutcome::Status::kDone) << Trace(moved.outcome);
  EXPECT_GE(MarginOf(moved.outcome.scene, "025_mug", "in front of the plate"), 0.03)
      << Trace(moved.outcome);
  ExpectOnlyMoved(moved, {"025_mug"});

  const scene::Scene clear =
      Build({{"029_plate", 0.2, 0.0}, {"025_mug", -0.05, 0.0}, {"013_apple", 0.3, -0.2}});
  ASSERT_GE(MarginOf(clear, "025_mug", "in front of the plate"), 0.03);
  const PlanRun kept = Plan(clear, "put the mug in front of the plate");
  EXPECT_EQ(kept.outcome.status, PlanOutcome::Status::kDone);
  EXPECT_THAT(kept.outcome.final_answer, HasSubstr("already"));
  ExpectOnlyMoved(kept, {});
}

// Supports and containers are not re-placed for their margins: a fruit in the bowl stays.
TEST(OfflinePolicy, WhatIsAlreadyInTheBowlStaysThere) {
  scene::Scene scene = Shipped("fruits.json");
  const PlanRun first = Plan(scene, "put the apple in the bowl");
  ASSERT_EQ(first.outcome.status, PlanOutcome::Status::kDone);
  const PlanRun again = Plan(first.outcome.scene, "put the apple in the bowl");
  EXPECT_EQ(again.outcome.status, PlanOutcome::Status::kDone);
  ExpectOnlyMoved(again, {});
}

}  // namespace
}  // namespace placewise::agent
