// Sessions and the tools the language issue added: a question ends an episode and the next
// command answers it; "it", "them", "the same place" and "put it back" carry across commands;
// a stated distance lands within its band and is reported; a place past the table's edge is
// refused with its reason; check_placement's three verdicts; the step budget grows with the
// table and never ends with an object in the hand. Every verdict comes from the final scene.
#include <placewise/agent/session.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <placewise/agent/agent.h>
#include <placewise/execution/executor.h>
#include <placewise/agent/offline_planner.h>
#include <placewise/agent/placing_reasoner.h>
#include <placewise/agent/tools.h>
#include <placewise/constraints/placement_problem.h>
#include <placewise/execution/executor.h>
#include <placewise/language/location.h>
#include <placewise/scene/scene_io.h>

namespace placewise::agent {
namespace {

using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

// A kitchen table, robot's view (+y left, −x towards the user): a plate in the middle, a bowl
// back left, a mug back right, a banana and a lemon (both yellow), an apple, a soup can.
scene::Scene Kitchen() {
  return scene::ParseScene(R"({
    "version": 1, "table": {"size": [1.0, 0.7]},
    "objects": [
      {"id": "029_plate", "position": [0.05, 0.0, 0.0]},
      {"id": "024_bowl", "position": [0.3, 0.22, 0.0]},
      {"id": "025_mug", "position": [0.3, -0.22, 0.0]},
      {"id": "011_banana", "position": [-0.3, 0.22, 0.0]},
      {"id": "014_lemon", "position": [-0.3, -0.05, 0.0]},
      {"id": "013_apple", "position": [-0.05, 0.26, 0.0]},
      {"id": "005_tomato_soup_can", "position": [-0.25, -0.25, 0.0]}
    ]})");
}

bool Holds(const scene::Scene& scene, const std::string& object, const std::string& phrase) {
  return constraints::HoldsInScene(scene, language::ParsePlacementPhrase(phrase, scene, object));
}

std::string Trace(const PlanOutcome& outcome) {
  std::string out;
  for (const Step& s : outcome.steps)
    out += s.action + "(" + s.action_input + ") -> " + s.observation + "\n";
  return out + "Final Answer: " + outcome.final_answer;
}

// Each object of `before` is where it was, within 1 mm, unless it is in `moved`.
void ExpectUnmoved(const scene::Scene& before, const scene::Scene& after,
                   const std::vector<std::string>& moved = {}) {
  for (const scene::Object& o : before.objects) {
    if (std::find(moved.begin(), moved.end(), o.id) != moved.end()) continue;
    const scene::Object* now = after.Find(o.id);
    ASSERT_NE(now, nullptr) << o.id << " is gone";
    EXPECT_LT((now->position - o.position).norm(), 1e-3) << o.id << " moved";
  }
}

class SessionTest : public ::testing::Test {
 protected:
  explicit SessionTest(scene::Scene scene = Kitchen())
      : world_(std::move(scene), executor_, reasoner_),
        session_(world_, [] { return std::make_unique<OfflinePolicy>(); }) {}

  execution::ImmediateExecutor executor_;
  PhraseReasoner reasoner_;
  World world_;
  Session session_;
};

TEST_F(SessionTest, AQuestionEndsTheEpisodeAndTheNextCommandAnswersIt) {
  const scene::Scene before = world_.scene();
  const PlanOutcome asked = session_.Run("pick up the yellow one");
  ASSERT_EQ(asked.status, PlanOutcome::Status::kNeedsClarification) << Trace(asked);
  EXPECT_THAT(asked.candidates, UnorderedElementsAre("011_banana", "014_lemon"));
  EXPECT_THAT(asked.question, HasSubstr("011_banana"));
  EXPECT_FALSE(asked.refused());
  EXPECT_TRUE(session_.awaiting_answer());
  EXPECT_FALSE(world_.scene().held);
  ExpectUnmoved(before, world_.scene());

  const PlanOutcome answered = session_.Run("the banana");
  ASSERT_EQ(answered.status, PlanOutcome::Status::kDone) << Trace(answered);
  EXPECT_FALSE(session_.awaiting_answer());
  ASSERT_TRUE(world_.scene().held);
  EXPECT_EQ(world_.scene().held->id, "011_banana");

  // "it" is the banana, now in the hand.
  const PlanOutcome placed = session_.Run("now put it on the plate");
  ASSERT_EQ(placed.status, PlanOutcome::Status::kDone) << Trace(placed);
  EXPECT_FALSE(world_.scene().held);
  EXPECT_TRUE(Holds(world_.scene(), "011_banana", "on the plate")) << Trace(placed);
}

TEST_F(SessionTest, AnAnswerThatIsNoAnswerIsReadAsANewCommand) {
  ASSERT_EQ(session_.Run("put the yellow one in the bowl").status,
            PlanOutcome::Status::kNeedsClarification);
  const PlanOutcome next = session_.Run("put the apple on the plate");
  ASSERT_EQ(next.status, PlanOutcome::Status::kDone) << Trace(next);
  EXPECT_TRUE(Holds(world_.scene(), "013_apple", "on the plate"));
  EXPECT_FALSE(Holds(world_.scene(), "011_banana", "in the bowl"));
  EXPECT_FALSE(Holds(world_.scene(), "014_lemon", "in the bowl"));
}

TEST_F(SessionTest, ItAndThemCarryAcrossCommands) {
  ASSERT_EQ(session_.Run("put the apple next to the mug").status, PlanOutcome::Status::kDone);
  const PlanOutcome it = session_.Run("now move it into the bowl");
  ASSERT_EQ(it.status, PlanOutcome::Status::kDone) << Trace(it);
  EXPECT_TRUE(Holds(world_.scene(), "013_apple", "in the bowl"));

  ASSERT_EQ(session_.Run("put the banana and the lemon on the plate").status,
            PlanOutcome::Status::kDone);
  const PlanOutcome them = session_.Run("actually put them in front of the plate");
  ASSERT_EQ(them.status, PlanOutcome::Status::kDone) << Trace(them);
  EXPECT_TRUE(Holds(world_.scene(), "011_banana", "in front of the plate")) << Trace(them);
  EXPECT_TRUE(Holds(world_.scene(), "014_lemon", "in front of the plate")) << Trace(them);
}

TEST_F(SessionTest, PutItBackReturnsItWhereItStood) {
  const Eigen::Vector2d was = world_.scene().Find("013_apple")->FootprintCentroid();
  ASSERT_EQ(session_.Run("put the apple on the plate").status, PlanOutcome::Status::kDone);
  ASSERT_TRUE(Holds(world_.scene(), "013_apple", "on the plate"));
  const PlanOutcome back = session_.Run("put it back");
  ASSERT_EQ(back.status, PlanOutcome::Status::kDone) << Trace(back);
  const scene::Object* apple = world_.scene().Find("013_apple");
  ASSERT_NE(apple, nullptr);
  EXPECT_FALSE(Holds(world_.scene(), "013_apple", "on the plate"));
  EXPECT_LT((apple->FootprintCentroid() - was).norm(), 0.05) << Trace(back);
}

TEST_F(SessionTest, TheSamePlaceIsThePlaceSaidBefore) {
  ASSERT_EQ(session_.Run("put the lemon to the left of the plate").status,
            PlanOutcome::Status::kDone);
  const PlanOutcome same = session_.Run("put the soup can in the same place");
  ASSERT_EQ(same.status, PlanOutcome::Status::kDone) << Trace(same);
  EXPECT_TRUE(Holds(world_.scene(), "005_tomato_soup_can", "to the left of the plate"));
  EXPECT_TRUE(Holds(world_.scene(), "014_lemon", "to the left of the plate"));
}

TEST_F(SessionTest, TheSameObjectsKeepTheirIdsAndTheSceneSurvivesARefusal) {
  ASSERT_EQ(session_.Run("put the apple in the bowl").status, PlanOutcome::Status::kDone);
  const scene::Scene before = world_.scene();
  const PlanOutcome refused = session_.Run("throw the lemon at the wall");
  EXPECT_EQ(refused.status, PlanOutcome::Status::kRefused);
  EXPECT_EQ(refused.reason, "unsupported_action");
  ExpectUnmoved(before, world_.scene());
  EXPECT_TRUE(Holds(world_.scene(), "013_apple", "in the bowl"));
}

// A plate with an apple and a plum, a bowl with an orange and a lemon, both full enough that a
// banana fits on the plate but not in the bowl.
scene::Scene FruitAround() {
  return scene::ParseScene(R"({
    "version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [
      {"id": "029_plate", "position": [-0.15, 0.12, 0.0]},
      {"id": "013_apple", "position": [-0.15, 0.14, 0.0267]},
      {"id": "018_plum", "position": [-0.1, 0.06, 0.0267]},
      {"id": "024_bowl", "position": [0.2, 0.15, 0.0]},
      {"id": "017_orange", "position": [0.17, 0.15, 0.005]},
      {"id": "014_lemon", "position": [0.24, 0.15, 0.005]},
      {"id": "011_banana", "position": [-0.22, -0.18, 0.0]}
    ]})");
}

class FallbackTest : public SessionTest {
 protected:
  FallbackTest() : SessionTest(FruitAround()) {}
};

// "with the other fruit": in the holder with most of them, or else the next; the fruit already
// there is not taken out for good to make room.
TEST_F(FallbackTest, WithTheOtherFruitTakesTheNextHolderAndLeavesTheirFruit) {
  const scene::Scene before = world_.scene();
  const PlanOutcome run = session_.Run("put the banana with the other fruit");
  ASSERT_EQ(run.status, PlanOutcome::Status::kDone) << Trace(run);
  const scene::Scene& after = world_.scene();
  const bool in_bowl = Holds(after, "011_banana", "in the bowl");
  const bool on_plate = Holds(after, "011_banana", "on the plate");
  EXPECT_TRUE(in_bowl || on_plate) << Trace(run);
  ExpectUnmoved(before, after, {"011_banana"});
}

// ---- Distances, the table's edge ----------------------------------------------------------------

class DistanceTest : public SessionTest {};

TEST_F(DistanceTest, AStatedDistanceLandsWithinItsBandAndTheObservationSaysTheGap) {
  const PlanOutcome run = session_.Run("put the lemon 10 cm to the right of the plate");
  ASSERT_EQ(run.status, PlanOutcome::Status::kDone) << Trace(run);
  EXPECT_TRUE(Holds(world_.scene(), "014_lemon", "to the right of the plate"));
  // The place step reports the gap it reached; it must lie in 10 cm ± 2 cm.
  double gap = -1.0;
  for (const Step& s : run.steps) {
    const std::size_t at = s.observation.find("(gap ");
    if (s.action == "place_object" && at != std::string::npos)
      gap = std::stod(s.observation.substr(at + 5));
  }
  ASSERT_GE(gap, 0.0) << Trace(run);
  EXPECT_NEAR(gap, 0.10, 0.02) << Trace(run);
  // The scene agrees with the observation: the lemon's gap to the plate.
  const auto checks = constraints::CheckInScene(
      world_.scene(), language::ParsePlacementPhrase("10 cm to the right of the plate",
                                                     world_.scene(), "014_lemon"));
  for (const auto& c : checks) EXPECT_TRUE(c.holds) << constraints::Describe(c.constraint);
}

TEST_F(DistanceTest, ADistancePastTheEdgeIsRefusedWithTheTablesWidth) {
  const scene::Scene before = world_.scene();
  const PlanOutcome run = session_.Run("put the lemon 2 metres to the left of the plate");
  ASSERT_EQ(run.status, PlanOutcome::Status::kRefused) << Trace(run);
  EXPECT_EQ(run.reason, "off_table");
  EXPECT_THAT(run.final_answer, HasSubstr("wide"));
  EXPECT_FALSE(world_.scene().held);
  ExpectUnmoved(before, world_.scene());
}

TEST_F(DistanceTest, ThePlaceOffTheTableIsRefused) {
  const scene::Scene before = world_.scene();
  const PlanOutcome run = session_.Run("put the apple on the floor");
  ASSERT_EQ(run.status, PlanOutcome::Status::kRefused) << Trace(run);
  EXPECT_EQ(run.reason, "off_table");
  ExpectUnmoved(before, world_.scene());
}

// ---- check_placement, place_object with constraint JSON, ask_user -------------------------------

class ToolVerdicts : public ::testing::Test {
 protected:
  execution::ImmediateExecutor executor_;
  PhraseReasoner reasoner_;
  ToolBox tools_;
};

TEST_F(ToolVerdicts, CheckPlacementFitsWithoutMovingAnything) {
  World world(Kitchen(), executor_, reasoner_);
  const scene::Scene before = world.scene();
  const ToolResult r = tools_.Run(world, "check_placement", "013_apple: to the left of the plate");
  EXPECT_TRUE(r.ok) << r.observation;
  ASSERT_TRUE(r.facts && r.facts->check);
  EXPECT_EQ(r.facts->check->verdict, PlacementCheck::Verdict::kFits);
  EXPECT_THAT(r.observation, HasSubstr("fits"));
  ExpectUnmoved(before, world.scene());
  EXPECT_FALSE(world.scene().held);
}

TEST_F(ToolVerdicts, CheckPlacementNeverSaysWhy) {
  World world(Kitchen(), executor_, reasoner_);
  ToolResult r = tools_.Run(world, "check_placement", "029_plate: inside 025_mug");
  EXPECT_FALSE(r.ok);
  ASSERT_TRUE(r.facts && r.facts->check);
  EXPECT_EQ(r.facts->check->verdict, PlacementCheck::Verdict::kNever);
  EXPECT_EQ(r.facts->check->code, "infeasible");
  EXPECT_THAT(r.observation, HasSubstr("can never be"));
  r = tools_.Run(world, "check_placement", "013_apple: 3 m behind the plate");
  ASSERT_TRUE(r.facts && r.facts->check);
  EXPECT_EQ(r.facts->check->verdict, PlacementCheck::Verdict::kNever);
  EXPECT_EQ(r.facts->check->code, "off_table");
}

TEST_F(ToolVerdicts, CheckPlacementNamesTheObjectInTheWay) {
  // An orange in the middle of the bowl leaves no room for the banana; taking the orange out
  // would make room.
  scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [{"id": "024_bowl", "position": [0.1, 0.0, 0.0]},
                {"id": "011_banana", "position": [-0.2, 0.2, 0.0]}]})");
  scene::Object orange = scene::MakeObject("017_orange", "017_orange");
  orange.position = {0.1, 0.0, scene.Find("024_bowl")->InnerBottom()};
  scene.objects.push_back(orange);
  World world(scene, executor_, reasoner_);
  const ToolResult r = tools_.Run(world, "check_placement", "011_banana: inside 024_bowl");
  EXPECT_FALSE(r.ok);
  ASSERT_TRUE(r.facts && r.facts->check) << r.observation;
  EXPECT_EQ(r.facts->check->verdict, PlacementCheck::Verdict::kNoRoom) << r.observation;
  EXPECT_EQ(r.facts->check->blocker, "017_orange");
  EXPECT_EQ(r.facts->check->anchor, "024_bowl");
  EXPECT_THAT(r.observation, HasSubstr("moving 017_orange out of the way"));
  ExpectUnmoved(scene, world.scene());
}

TEST_F(ToolVerdicts, PlaceObjectTakesConstraintJson) {
  World world(Kitchen(), executor_, reasoner_);
  ASSERT_TRUE(tools_.Run(world, "pick_object", "013_apple").ok);
  const ToolResult r = tools_.Run(
      world, "place_object",
      R"([{"relation": "left_of", "reference": "029_plate"}, {"relation": "near", "reference": "029_plate"}])");
  ASSERT_TRUE(r.ok) << r.observation;
  EXPECT_TRUE(Holds(world.scene(), "013_apple", "to the left of the plate"));
  EXPECT_TRUE(Holds(world.scene(), "013_apple", "near the plate"));
  EXPECT_FALSE(world.scene().held);
}

TEST_F(ToolVerdicts, PlaceObjectRejectsJsonOutsideTheLanguageAndKeepsTheObjectInHand) {
  World world(Kitchen(), executor_, reasoner_);
  ASSERT_TRUE(tools_.Run(world, "pick_object", "013_apple").ok);
  const ToolResult r = tools_.Run(
      world, "place_object", R"({"relation": "levitating_above", "reference": "029_plate"})");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.observation, HasSubstr("levitating_above"));
  ASSERT_TRUE(world.scene().held);
  EXPECT_EQ(world.scene().held->id, "013_apple");
}

TEST_F(ToolVerdicts, AskUserCarriesTheQuestionAndTheIdsItNames) {
  World world(Kitchen(), executor_, reasoner_);
  const ToolResult r =
      tools_.Run(world, "ask_user", "Do you mean 011_banana or 014_lemon by 'the yellow one'?");
  ASSERT_TRUE(r.facts && r.facts->question);
  EXPECT_THAT(r.facts->candidates, UnorderedElementsAre("011_banana", "014_lemon"));
  EXPECT_FALSE(tools_.Run(world, "ask_user", "").ok);
}

// ---- The step budget ----------------------------------------------------------------------------

TEST(StepBudget, GrowsWithTheTable) {
  scene::Scene scene = Kitchen();  // 7 objects
  EXPECT_EQ(DefaultStepBudget(scene), 15 + 3 * 4);
  scene.objects.resize(2);
  EXPECT_EQ(DefaultStepBudget(scene), 15);
}

TEST(StepBudget, ClearingAFullTableFitsTheDefaultBudget) {
  execution::ImmediateExecutor executor;
  PhraseReasoner reasoner;
  World world(Kitchen(), executor, reasoner);
  OfflinePolicy policy;
  const PlanOutcome run = RunAgent("put everything on the left side of the table", world, policy);
  EXPECT_NE(run.status, PlanOutcome::Status::kStepLimit) << Trace(run);
}

TEST(StepBudget, RunningOutWithAnObjectInTheHandPutsItDown) {
  execution::ImmediateExecutor executor;
  PhraseReasoner reasoner;
  World world(Kitchen(), executor, reasoner);
  OfflinePolicy policy;
  AgentOptions options;
  // Listing, checking and picking take three steps: the budget ends with the banana in hand.
  options.max_steps = 3;
  const PlanOutcome run = RunAgent("put the banana in the bowl", world, policy, options);
  ASSERT_EQ(run.status, PlanOutcome::Status::kStepLimit) << Trace(run);
  EXPECT_FALSE(run.scene.held) << Trace(run);
  EXPECT_NE(run.scene.Find("011_banana"), nullptr);
  ASSERT_FALSE(run.steps.empty());
  EXPECT_EQ(run.steps.back().action, "release_object") << Trace(run);
}

}  // namespace
}  // namespace placewise::agent
