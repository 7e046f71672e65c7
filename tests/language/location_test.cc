#include <placewise/language/location.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cctype>
#include <optional>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include <placewise/constraints/constraint.h>
#include <placewise/language/reference.h>
#include <placewise/scene/scene_io.h>

namespace placewise::constraints {

// Readable failures: "to the left of 029_plate (from the user's side) frame=user gap=0.1".
void PrintTo(const Constraint& c, std::ostream* os) {
  *os << Describe(c) << " frame=" << FrameName(c.frame);
  if (c.thresholds.gap) *os << " gap=" << *c.thresholds.gap;
  if (c.thresholds.min_gap) *os << " min_gap=" << *c.thresholds.min_gap;
  if (c.thresholds.max_gap) *os << " max_gap=" << *c.thresholds.max_gap;
}

namespace {

using language::ParsePlacementPhrase;
using language::PhraseError;
using language::ReferenceError;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

// Plate in the middle, bowl back left, banana front left, apple back right, orange front right,
// cracker box at the back, a custom box in front; the mug is held.
//   x: back = +x, front = −x;  y: left = +y, right = −y (robot's view).
const scene::Scene& Breakfast() {
  static const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [
      {"id": "029_plate", "position": [0.0, 0.0, 0.0]},
      {"id": "024_bowl", "position": [0.28, 0.17, 0.0]},
      {"id": "011_banana", "position": [-0.3, 0.18, 0.0]},
      {"id": "013_apple", "position": [0.3, -0.2, 0.0]},
      {"id": "017_orange", "position": [-0.3, -0.2, 0.0]},
      {"id": "003_cracker_box", "position": [0.38, -0.02, 0.0]},
      {"id": "box_a", "class": "custom", "shape": {"box": [0.1, 0.1, 0.05]}, "position": [-0.1, -0.22, 0]}
    ],
    "held": {"id": "025_mug"}})");
  return scene;
}

// Two apples (ambiguous), a lemon and a banana (both yellow), the mug on the table.
const scene::Scene& TwoApples() {
  static const scene::Scene scene = scene::ParseScene(R"({
    "version": 1, "table": {"size": [0.9, 0.6]},
    "objects": [
      {"id": "029_plate", "position": [0.0, 0.0, 0.0]},
      {"id": "013_apple", "position": [0.3, -0.2, 0.0]},
      {"id": "apple_2", "class": "013_apple", "position": [0.3, 0.2, 0.0]},
      {"id": "014_lemon", "position": [-0.3, 0.2, 0.0]},
      {"id": "011_banana", "position": [-0.3, -0.15, 0.0]},
      {"id": "025_mug", "position": [0.0, 0.22, 0.0]}
    ],
    "held": null})");
  return scene;
}

ConstraintSet Parse(std::string_view text, std::string_view object = "025_mug",
                    const scene::Scene& scene = Breakfast()) {
  return ParsePlacementPhrase(text, scene, object);
}

// The phrase's one constraint; fails the test when there are more or none.
Constraint One(std::string_view text, std::string_view object = "025_mug",
               const scene::Scene& scene = Breakfast()) {
  const ConstraintSet set = Parse(text, object, scene);
  EXPECT_EQ(set.constraints.size(), 1u) << text;
  return set.constraints.empty() ? Constraint{} : set.constraints.front();
}

std::string TestName(const std::string& text, std::size_t index) {
  std::string name;
  for (char c : text) name.push_back(std::isalnum(static_cast<unsigned char>(c)) ? c : '_');
  return name + "_" + std::to_string(index);
}

struct FormCase {
  std::string text;
  Constraint expected;
};

void PrintTo(const FormCase& c, std::ostream* os) { *os << '"' << c.text << '"'; }

class PhraseForms : public ::testing::TestWithParam<FormCase> {};

TEST_P(PhraseForms, ReadsTheRelationAndItsReference) {
  const FormCase& c = GetParam();
  const ConstraintSet set = Parse(c.text);
  EXPECT_EQ(set.object, "025_mug");
  EXPECT_THAT(set.constraints, ElementsAre(c.expected)) << Describe(set.constraints.at(0));
}

const std::vector<std::string> kPlate = {"029_plate"};
const std::vector<std::string> kBowl = {"024_bowl"};

INSTANTIATE_TEST_SUITE_P(
    Directions, PhraseForms,
    ::testing::Values(
        FormCase{"to the left of the plate", Constraint::Relative(Relation::kLeftOf, kPlate)},
        FormCase{"on the left side of the plate", Constraint::Relative(Relation::kLeftOf, kPlate)},
        FormCase{"left of the plate", Constraint::Relative(Relation::kLeftOf, kPlate)},
        FormCase{"on the left of the plate", Constraint::Relative(Relation::kLeftOf, kPlate)},
        FormCase{"on the left-hand side of the plate",
                 Constraint::Relative(Relation::kLeftOf, kPlate)},
        FormCase{"to the right of the plate", Constraint::Relative(Relation::kRightOf, kPlate)},
        FormCase{"on the right side of the plate",
                 Constraint::Relative(Relation::kRightOf, kPlate)},
        FormCase{"right of the plate", Constraint::Relative(Relation::kRightOf, kPlate)},
        FormCase{"on the right of the plate", Constraint::Relative(Relation::kRightOf, kPlate)},
        FormCase{"in front of the plate", Constraint::Relative(Relation::kInFrontOf, kPlate)},
        FormCase{"at the front of the plate", Constraint::Relative(Relation::kInFrontOf, kPlate)},
        FormCase{"behind the plate", Constraint::Relative(Relation::kBehind, kPlate)},
        FormCase{"in back of the plate", Constraint::Relative(Relation::kBehind, kPlate)},
        FormCase{"at the back of the plate", Constraint::Relative(Relation::kBehind, kPlate)},
        // The near and far sides are the speaker's, the user's.
        FormCase{"on the far side of the plate",
                 Constraint::Relative(Relation::kBehind, kPlate, Frame::kUser)},
        FormCase{"on the near side of the plate",
                 Constraint::Relative(Relation::kInFrontOf, kPlate, Frame::kUser)}),
    [](const auto& info) { return TestName(info.param.text, info.index); });

INSTANTIATE_TEST_SUITE_P(
    SupportAndContainment, PhraseForms,
    ::testing::Values(
        FormCase{"on the plate", Constraint::Relative(Relation::kOnTopOf, kPlate)},
        FormCase{"onto the plate", Constraint::Relative(Relation::kOnTopOf, kPlate)},
        FormCase{"on top of the plate", Constraint::Relative(Relation::kOnTopOf, kPlate)},
        FormCase{"atop the plate", Constraint::Relative(Relation::kOnTopOf, kPlate)},
        FormCase{"in the bowl", Constraint::Relative(Relation::kInside, kBowl)},
        FormCase{"into the bowl", Constraint::Relative(Relation::kInside, kBowl)},
        FormCase{"inside the bowl", Constraint::Relative(Relation::kInside, kBowl)},
        FormCase{"inside of the bowl", Constraint::Relative(Relation::kInside, kBowl)},
        FormCase{"within the bowl", Constraint::Relative(Relation::kInside, kBowl)}),
    [](const auto& info) { return TestName(info.param.text, info.index); });

INSTANTIATE_TEST_SUITE_P(
    Proximity, PhraseForms,
    ::testing::Values(
        FormCase{"beside the plate", Constraint::Relative(Relation::kNextTo, kPlate)},
        FormCase{"next to the plate", Constraint::Relative(Relation::kNextTo, kPlate)},
        FormCase{"by the plate", Constraint::Relative(Relation::kNextTo, kPlate)},
        FormCase{"alongside the plate", Constraint::Relative(Relation::kNextTo, kPlate)},
        FormCase{"close to the plate", Constraint::Relative(Relation::kNear, kPlate)},
        FormCase{"near the plate", Constraint::Relative(Relation::kNear, kPlate)},
        FormCase{"nearby the plate", Constraint::Relative(Relation::kNear, kPlate)},
        FormCase{"not far from the plate", Constraint::Relative(Relation::kNear, kPlate)},
        FormCase{"far from the plate", Constraint::Relative(Relation::kFarFrom, kPlate)},
        FormCase{"away from the plate", Constraint::Relative(Relation::kFarFrom, kPlate)},
        FormCase{"far away from the plate", Constraint::Relative(Relation::kFarFrom, kPlate)}),
    [](const auto& info) { return TestName(info.param.text, info.index); });

INSTANTIATE_TEST_SUITE_P(
    TableRegions, PhraseForms,
    ::testing::Values(
        FormCase{"in the middle of the table", Constraint::InRegion(Region::kCenter)},
        FormCase{"in the centre of the table", Constraint::InRegion(Region::kCenter)},
        FormCase{"in the center of the table", Constraint::InRegion(Region::kCenter)},
        FormCase{"in the middle", Constraint::InRegion(Region::kCenter)},
        FormCase{"on the left side of the table", Constraint::InRegion(Region::kLeftSide)},
        FormCase{"on the right side of the table", Constraint::InRegion(Region::kRightSide)},
        FormCase{"at the front of the table", Constraint::InRegion(Region::kFrontSide)},
        FormCase{"at the back of the table", Constraint::InRegion(Region::kBackSide)},
        FormCase{"on the left", Constraint::InRegion(Region::kLeftSide)},
        FormCase{"anywhere", Constraint::InRegion(Region::kAnywhere)},
        FormCase{"somewhere", Constraint::InRegion(Region::kAnywhere)},
        FormCase{"on the table", Constraint::InRegion(Region::kAnywhere)}),
    [](const auto& info) { return TestName(info.param.text, info.index); });

// Words that do not change the constraint.
INSTANTIATE_TEST_SUITE_P(
    IgnoredModifiers, PhraseForms,
    ::testing::Values(
        FormCase{"right next to the plate", Constraint::Relative(Relation::kNextTo, kPlate)},
        FormCase{"directly behind the plate", Constraint::Relative(Relation::kBehind, kPlate)},
        FormCase{"just in front of the plate", Constraint::Relative(Relation::kInFrontOf, kPlate)},
        FormCase{"slightly to the left of the plate",
                 Constraint::Relative(Relation::kLeftOf, kPlate)},
        FormCase{"a bit to the right of the plate",
                 Constraint::Relative(Relation::kRightOf, kPlate)},
        FormCase{"somewhere near the plate", Constraint::Relative(Relation::kNear, kPlate)}),
    [](const auto& info) { return TestName(info.param.text, info.index); });

INSTANTIATE_TEST_SUITE_P(
    Tolerance, PhraseForms,
    ::testing::Values(
        FormCase{"LEFT OF THE PLATE", Constraint::Relative(Relation::kLeftOf, kPlate)},
        FormCase{"  left of the plate.  ", Constraint::Relative(Relation::kLeftOf, kPlate)},
        FormCase{"it left of the plate", Constraint::Relative(Relation::kLeftOf, kPlate)},
        FormCase{"Put it to the left of the plate!",
                 Constraint::Relative(Relation::kLeftOf, kPlate)},
        FormCase{"place it next to the 'bowl'", Constraint::Relative(Relation::kNextTo, kBowl)},
        FormCase{"Please, \"in the bowl\".", Constraint::Relative(Relation::kInside, kBowl)},
        FormCase{"please put it in front of the plate, thanks",
                 Constraint::Relative(Relation::kInFrontOf, kPlate)},
        FormCase{"the mug to the left of the plate",
                 Constraint::Relative(Relation::kLeftOf, kPlate)},
        FormCase{"put the red cup behind the plate",
                 Constraint::Relative(Relation::kBehind, kPlate)},
        FormCase{"next to 029_plate", Constraint::Relative(Relation::kNextTo, kPlate)},
        FormCase{"next to the dinner plate", Constraint::Relative(Relation::kNextTo, kPlate)}),
    [](const auto& info) { return TestName(info.param.text, info.index); });

TEST(PhraseGrammar, BetweenTwoReferencesKeepsTheirOrder) {
  EXPECT_EQ(One("between the banana and the orange"),
            Constraint::Relative(Relation::kBetween, {"011_banana", "017_orange"}));
  EXPECT_EQ(One("in between the orange and the banana"),
            Constraint::Relative(Relation::kBetween, {"017_orange", "011_banana"}));
}

TEST(PhraseGrammar, BetweenConsumesItsAndButNotTheNextClause) {
  const ConstraintSet set = Parse("between the banana and the orange and near the plate");
  EXPECT_THAT(set.constraints,
              ElementsAre(Constraint::Relative(Relation::kBetween, {"011_banana", "017_orange"}),
                          Constraint::Relative(Relation::kNear, kPlate)));
}

TEST(PhraseGrammar, BetweenAGroupOfExactlyTwo) {
  // Placing the apple leaves two fruits.
  EXPECT_EQ(One("between the fruits", "013_apple"),
            Constraint::Relative(Relation::kBetween, {"011_banana", "017_orange"}));
  EXPECT_EQ(One("between the dishes"),
            Constraint::Relative(Relation::kBetween, {"029_plate", "024_bowl"}));
}

// ReadPlacementPhrase returns what ParsePlacementPhrase would throw for words that read as no
// place (the same message), the place for words that do, and still throws every other error.
TEST(PhraseGrammar, ReadingReturnsWhatParsingThrowsForWordsThatAreNoPlace) {
  for (const std::string& text :
       std::vector<std::string>{"quickly please", "blorp", "12 the plate",
                                std::string(3000, 'a'), "next to the \xff plate"}) {
    std::string thrown;
    try {
      Parse(text);
    } catch (const PhraseError& e) {
      thrown = e.what();
    }
    ASSERT_FALSE(thrown.empty()) << text;
    auto read = language::ReadPlacementPhrase(text, Breakfast(), "025_mug");
    ASSERT_TRUE(std::holds_alternative<PhraseError>(read)) << text;
    EXPECT_EQ(std::get<PhraseError>(read).what(), thrown) << text;
  }
  auto read = language::ReadPlacementPhrase("left of the plate", Breakfast(), "025_mug");
  ASSERT_TRUE(std::holds_alternative<ConstraintSet>(read));
  EXPECT_EQ(std::get<ConstraintSet>(read).constraints, Parse("left of the plate").constraints);
  EXPECT_THROW(language::ReadPlacementPhrase("next to the knife", Breakfast(), "025_mug"),
               ReferenceError);
  EXPECT_THROW(language::ReadPlacementPhrase("left of the apple", TwoApples(), "025_mug"),
               ReferenceError);
}

TEST(PhraseGrammar, BetweenNeedsTwoReferences) {
  try {
    Parse("between the fruits");  // three fruits
    FAIL() << "expected a PhraseError";
  } catch (const PhraseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("between needs two references"));
    EXPECT_THAT(e.what(), HasSubstr("011_banana"));
  }
  EXPECT_THROW(Parse("between the plate"), PhraseError);
}

TEST(PhraseGrammar, FrontLeftCornerIsTwoRegions) {
  EXPECT_THAT(Parse("in the front left corner").constraints,
              ElementsAre(Constraint::InRegion(Region::kFrontSide),
                          Constraint::InRegion(Region::kLeftSide)));
  EXPECT_THAT(Parse("at the back-right corner of the table").constraints,
              ElementsAre(Constraint::InRegion(Region::kBackSide),
                          Constraint::InRegion(Region::kRightSide)));
  EXPECT_THROW(Parse("in the corner"), PhraseError);
}

TEST(PhraseGrammar, ClausesJoinedByAndOrCommas) {
  const std::vector<Constraint> expected = {Constraint::Relative(Relation::kLeftOf, kPlate),
                                            Constraint::Relative(Relation::kNear, {"013_apple"})};
  EXPECT_EQ(Parse("left of the plate and near the apple").constraints, expected);
  EXPECT_EQ(Parse("left of the plate, near the apple").constraints, expected);
  EXPECT_EQ(Parse("left of the plate near the apple").constraints, expected);
  EXPECT_THAT(Parse("on the plate; behind the banana, and far from the orange").constraints,
              ElementsAre(Constraint::Relative(Relation::kOnTopOf, kPlate),
                          Constraint::Relative(Relation::kBehind, {"011_banana"}),
                          Constraint::Relative(Relation::kFarFrom, {"017_orange"})));
}

TEST(PhraseGrammar, AnywhereAddsNothingToAnotherConstraint) {
  EXPECT_EQ(One("on the table, near the bowl"), Constraint::Relative(Relation::kNear, kBowl));
  EXPECT_EQ(One("put it down"), Constraint::InRegion(Region::kAnywhere));
}

TEST(PhraseGrammar, OnAContainerMeansInsideAndInASupportMeansOnTop) {
  EXPECT_EQ(One("on the bowl"), Constraint::Relative(Relation::kInside, kBowl));
  EXPECT_EQ(One("onto the bowl"), Constraint::Relative(Relation::kInside, kBowl));
  EXPECT_EQ(One("in the plate"), Constraint::Relative(Relation::kOnTopOf, kPlate));
  EXPECT_EQ(One("into the cracker box"),
            Constraint::Relative(Relation::kOnTopOf, {"003_cracker_box"}));
}

TEST(PhraseGrammar, MiddleOfTheTableASupportOrAContainer) {
  EXPECT_EQ(One("in the middle of the table"), Constraint::InRegion(Region::kCenter));
  EXPECT_EQ(One("in the middle of the plate"), Constraint::Relative(Relation::kOnTopOf, kPlate));
  EXPECT_EQ(One("in the centre of box_a"), Constraint::Relative(Relation::kOnTopOf, {"box_a"}));
  EXPECT_EQ(One("in the middle of the bowl"), Constraint::Relative(Relation::kInside, kBowl));
}

TEST(PhraseGrammar, OnOrInAGroupIsAnError) {
  try {
    Parse("on the dishes");
    FAIL() << "expected a PhraseError";
  } catch (const PhraseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("takes one object"));
  }
}

TEST(PhraseGrammar, OutputIsAValidConstraintSet) {
  const ConstraintSet set = Parse(
      "10 cm to the left of the plate from my side, near the fruits and between the bowl and the "
      "apple");
  ASSERT_EQ(set.constraints.size(), 3u);
  EXPECT_NO_THROW(ValidateConstraintSet(set, Breakfast()));
  EXPECT_EQ(ParseConstraintSet(WriteConstraintSet(set), &Breakfast()), set);
}

TEST(PhraseReferences, IdNameSynonymAndColour) {
  EXPECT_EQ(One("near 024_bowl"), Constraint::Relative(Relation::kNear, kBowl));
  EXPECT_EQ(One("near the banana"), Constraint::Relative(Relation::kNear, {"011_banana"}));
  EXPECT_EQ(One("near the salad bowl"), Constraint::Relative(Relation::kNear, kBowl));
  EXPECT_EQ(One("next to the yellow object"),
            Constraint::Relative(Relation::kNextTo, {"011_banana"}));
  EXPECT_EQ(One("behind the cup", "029_plate", TwoApples()),
            Constraint::Relative(Relation::kBehind, {"025_mug"}));
}

TEST(PhraseReferences, CategoriesAndOtherObjectsAreGroups) {
  EXPECT_EQ(One("near the fruits"),
            Constraint::Relative(Relation::kNear, {"011_banana", "013_apple", "017_orange"}));
  EXPECT_EQ(One("left of the dishes"),
            Constraint::Relative(Relation::kLeftOf, {"029_plate", "024_bowl"}));
  EXPECT_EQ(One("far from the yellow objects", "029_plate", TwoApples()),
            Constraint::Relative(Relation::kFarFrom, {"014_lemon", "011_banana"}));
  EXPECT_EQ(One("near the other objects", "013_apple"),
            Constraint::Relative(Relation::kNear, {"029_plate", "024_bowl", "011_banana",
                                                   "017_orange", "003_cracker_box", "box_a"}));
}

TEST(PhraseReferences, AndJoinsReferencesIntoAGroup) {
  EXPECT_EQ(One("next to the plate and the bowl"),
            Constraint::Relative(Relation::kNextTo, {"029_plate", "024_bowl"}));
}

TEST(PhraseReferences, AndBeforeARelationStartsAClause) {
  // The resolver alone would read "left of the plate" as a plate ("left" selects, "of" is an
  // article).
  EXPECT_THAT(Parse("behind the banana and left of the plate").constraints,
              ElementsAre(Constraint::Relative(Relation::kBehind, {"011_banana"}),
                          Constraint::Relative(Relation::kLeftOf, kPlate)));
}

TEST(PhraseReferences, LeadingMentionEndsBeforeTheFirstRelation) {
  // With the apple placed, "left of the fruits" must not be taken for a mention of the apple.
  try {
    Parse("left of the fruits in its own frame", "013_apple");
    FAIL() << "expected a PhraseError";
  } catch (const PhraseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("needs one reference"));
  }
  EXPECT_EQ(One("the apple near the plate", "013_apple"),
            Constraint::Relative(Relation::kNear, kPlate));
  EXPECT_EQ(One("put the apple down", "013_apple"), Constraint::InRegion(Region::kAnywhere));
}

TEST(PhraseReferences, SelectorsAreLeftToTheResolver) {
  EXPECT_EQ(One("near the leftmost apple", "029_plate", TwoApples()),
            Constraint::Relative(Relation::kNear, {"apple_2"}));
  EXPECT_EQ(One("near the apple on the right", "029_plate", TwoApples()),
            Constraint::Relative(Relation::kNear, {"013_apple"}));
  EXPECT_EQ(One("between the two apples", "029_plate", TwoApples()),
            Constraint::Relative(Relation::kBetween, {"013_apple", "apple_2"}));
}

TEST(PhraseReferences, ThePlacedObjectIsNeverAReference) {
  EXPECT_EQ(One("near the fruits", "011_banana"),
            Constraint::Relative(Relation::kNear, {"013_apple", "017_orange"}));
  const Constraint others = One("far from the other objects", "029_plate");
  EXPECT_THAT(others.reference, ::testing::Not(::testing::Contains("029_plate")));
  EXPECT_EQ(others.reference.size(), 6u);
}

TEST(PhraseReferences, AmbiguousReferenceListsBothCandidates) {
  try {
    Parse("near the apple", "029_plate", TwoApples());
    FAIL() << "expected a ReferenceError";
  } catch (const language::ReferenceError& e) {
    EXPECT_EQ(e.kind(), language::ReferenceError::Kind::kAmbiguous);
    EXPECT_THAT(e.candidates(), UnorderedElementsAre("013_apple", "apple_2"));
  }
  // Also when another clause follows.
  EXPECT_THROW(Parse("left of the plate and near the apple", "025_mug", TwoApples()),
               language::ReferenceError);
}

TEST(PhraseReferences, UnknownReferenceIsNotInTheScene) {
  for (const char* text : {"near the pineapple", "left of the plate and near the pineapple",
                           "between the pineapple and the plate"}) {
    try {
      Parse(text);
      FAIL() << "expected a ReferenceError for " << text;
    } catch (const language::ReferenceError& e) {
      EXPECT_EQ(e.kind(), language::ReferenceError::Kind::kUnknown) << text;
      EXPECT_THAT(e.what(), HasSubstr("not in the scene")) << text;
      EXPECT_THAT(e.phrase(), HasSubstr("pineapple")) << text;
    }
  }
}

TEST(PhraseViewpoint, RobotFrameByDefault) {
  EXPECT_EQ(One("left of the plate").frame, Frame::kRobot);
  EXPECT_EQ(One("to your left"), Constraint::InRegion(Region::kLeftSide, Frame::kRobot));
  for (const char* text :
       {"left of the plate from your side", "left of the plate from your point of view",
        "left of the plate from the robot's side", "from your perspective, left of the plate"}) {
    EXPECT_EQ(One(text), Constraint::Relative(Relation::kLeftOf, kPlate, Frame::kRobot)) << text;
  }
}

TEST(PhraseViewpoint, UserFrame) {
  EXPECT_EQ(One("on my left"), Constraint::InRegion(Region::kLeftSide, Frame::kUser));
  EXPECT_EQ(One("to my left"), Constraint::InRegion(Region::kLeftSide, Frame::kUser));
  for (const char* text :
       {"left of the plate from my side", "left of the plate from my point of view",
        "left of the plate from my perspective", "left of the plate, as I see it",
        "from my side: left of the plate"}) {
    EXPECT_EQ(One(text), Constraint::Relative(Relation::kLeftOf, kPlate, Frame::kUser)) << text;
  }
}

TEST(PhraseViewpoint, ObjectFrameNeedsItsOwnSingleReference) {
  for (const char* text :
       {"behind the plate relative to the plate", "behind the plate in the plate's frame",
        "behind the plate in its own frame", "behind relative to the plate"}) {
    EXPECT_EQ(One(text), Constraint::Relative(Relation::kBehind, kPlate, Frame::kObject)) << text;
  }
  EXPECT_THROW(Parse("left of the dishes in its own frame"), PhraseError);
  EXPECT_THROW(Parse("left of the plate relative to the bowl"), PhraseError);
}

TEST(PhraseViewpoint, PeopleAsReferencesAreTheirSidesOfTheTable) {
  EXPECT_EQ(One("in front of me"), Constraint::InRegion(Region::kFrontSide, Frame::kUser));
  EXPECT_EQ(One("in front of you"), Constraint::InRegion(Region::kFrontSide, Frame::kRobot));
  EXPECT_EQ(One("on my side of the table"), Constraint::InRegion(Region::kFrontSide, Frame::kUser));
  EXPECT_THROW(Parse("behind me"), PhraseError);
}

TEST(PhraseViewpoint, AppliesToDirectionsAndSideRegionsOfThePhrase) {
  const ConstraintSet set = Parse(
      "from my point of view, left of the plate, behind the banana, near the bowl and in the front "
      "left corner");
  EXPECT_THAT(set.constraints,
              ElementsAre(Constraint::Relative(Relation::kLeftOf, kPlate, Frame::kUser),
                          Constraint::Relative(Relation::kBehind, {"011_banana"}, Frame::kUser),
                          Constraint::Relative(Relation::kNear, kBowl, Frame::kRobot),
                          Constraint::InRegion(Region::kFrontSide, Frame::kUser),
                          Constraint::InRegion(Region::kLeftSide, Frame::kUser)));
  EXPECT_EQ(One("in the middle of the table from my side"),
            Constraint::InRegion(Region::kCenter, Frame::kRobot));
}

TEST(PhraseViewpoint, EachClauseMayHaveItsOwn) {
  EXPECT_THAT(
      Parse("left of the plate from my side and behind the bowl from your side").constraints,
      ElementsAre(Constraint::Relative(Relation::kLeftOf, kPlate, Frame::kUser),
                  Constraint::Relative(Relation::kBehind, kBowl, Frame::kRobot)));
  EXPECT_THROW(Parse("from my side, left of the plate, from your side"), PhraseError);
}

void ExpectThresholds(const Constraint& c, std::optional<double> gap, std::optional<double> min_gap,
                      std::optional<double> max_gap) {
  const Thresholds& t = c.thresholds;
  ASSERT_EQ(t.gap.has_value(), gap.has_value());
  ASSERT_EQ(t.min_gap.has_value(), min_gap.has_value());
  ASSERT_EQ(t.max_gap.has_value(), max_gap.has_value());
  if (gap) {
    EXPECT_DOUBLE_EQ(*t.gap, *gap);
  }
  if (min_gap) {
    EXPECT_DOUBLE_EQ(*t.min_gap, *min_gap);
  }
  if (max_gap) {
    EXPECT_DOUBLE_EQ(*t.max_gap, *max_gap);
  }
}

TEST(PhraseDistance, AnExactDistanceHoldsWithinItsTolerance) {
  // The gap must be the distance said, within 10 % and never less than 2 cm either way.
  const Constraint left = One("10 cm to the left of the plate");
  EXPECT_EQ(left.relation, Relation::kLeftOf);
  ExpectThresholds(left, 0.10, 0.08, 0.12);
  ExpectThresholds(One("30 cm behind the plate"), 0.30, 0.27, 0.33);
  ExpectThresholds(One("left of the plate by 10 cm"), 0.10, 0.08, 0.12);
  // "30 cm from the plate": a band around it, whichever way.
  const Constraint from = One("30 cm from the plate");
  EXPECT_EQ(from.relation, Relation::kNear);
  ExpectThresholds(from, 0.30, 0.27, 0.33);
  const Constraint far = One("50 cm away from the plate");
  EXPECT_EQ(far.relation, Relation::kNear);
  ExpectThresholds(far, 0.50, 0.45, 0.55);
}

TEST(PhraseDistance, WithinIsALargestGap) {
  const Constraint c = One("within 20 cm of the bowl");
  EXPECT_EQ(c.relation, Relation::kNear);
  EXPECT_EQ(c.reference, kBowl);
  ExpectThresholds(c, std::nullopt, std::nullopt, 0.20);
  ExpectThresholds(One("no more than 15 cm from the bowl"), std::nullopt, std::nullopt, 0.15);
}

TEST(PhraseDistance, AtLeastIsFarFromWithASmallestGap) {
  for (const char* text : {"at least 40 cm from the bowl", "at least 40 cm away from the bowl"}) {
    const Constraint c = One(text);
    EXPECT_EQ(c.relation, Relation::kFarFrom) << text;
    ExpectThresholds(c, std::nullopt, 0.40, std::nullopt);
  }
}

TEST(PhraseDistance, ContradictionsAndMissingParts) {
  EXPECT_THROW(Parse("10 cm on the plate"), PhraseError);
  EXPECT_THROW(Parse("10 cm to the left"), PhraseError);
  try {
    Parse("10 to the left of the plate");
    FAIL() << "expected a PhraseError";
  } catch (const PhraseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("needs a unit"));
  }
}

TEST(PhraseDistance, ANegativeDistanceIsNamedNotReadWithoutItsSign) {
  for (const std::string text : {"-1", "-10 cm to the left of the plate"}) {
    try {
      Parse(text);
      FAIL() << "expected a PhraseError for " << text;
    } catch (const PhraseError& e) {
      EXPECT_THAT(e.what(), HasSubstr("could not understand \"-1"));
      EXPECT_THAT(e.what(), HasSubstr("never negative"));
    }
  }
}

TEST(PhraseLimits, TextThatReadsAsTooManyWordsIsRefusedBeforeItIsRead) {
  // 51 words between spaces, 101 for the grammar ("&" is "and").
  std::string text = "near the bowl";
  for (int i = 0; i < 49; ++i) text += " &bowl";
  try {
    Parse(text);
    FAIL() << "expected a PhraseError";
  } catch (const PhraseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the location reads as 101 words"));
  }
}

struct UnitCase {
  std::string text;
  double metres;
};

void PrintTo(const UnitCase& c, std::ostream* os) { *os << '"' << c.text << '"'; }

class PhraseUnits : public ::testing::TestWithParam<UnitCase> {};

TEST_P(PhraseUnits, ConvertToMetres) {
  const Constraint c = One(GetParam().text + " to the right of the plate");
  EXPECT_EQ(c.relation, Relation::kRightOf);
  ASSERT_TRUE(c.thresholds.gap.has_value());
  EXPECT_DOUBLE_EQ(*c.thresholds.gap, GetParam().metres);
}

INSTANTIATE_TEST_SUITE_P(
    Units, PhraseUnits,
    ::testing::Values(UnitCase{"12 cm", 0.12}, UnitCase{"12cm", 0.12}, UnitCase{"80 mm", 0.08},
                      UnitCase{"0.15 m", 0.15}, UnitCase{"12 centimetres", 0.12},
                      UnitCase{"12 centimeters", 0.12}, UnitCase{"80 millimetres", 0.08},
                      UnitCase{"0.15 metres", 0.15}, UnitCase{"0.15 meters", 0.15},
                      UnitCase{"4 inches", 0.1016}, UnitCase{"twenty cm", 0.20}),
    [](const auto& info) { return TestName(info.param.text, info.index); });

TEST(PhraseNegation, NotAndExceptNegateTheClause) {
  EXPECT_THAT(Parse("on the table, not in the bowl").constraints,
              ElementsAre(Constraint::Relative(Relation::kInside, kBowl).Not()));
  EXPECT_THAT(Parse("anywhere except the plate").constraints,
              ElementsAre(Constraint::Relative(Relation::kOnTopOf, kPlate).Not()));
  EXPECT_THAT(Parse("anywhere except on the plate").constraints,
              ElementsAre(Constraint::Relative(Relation::kOnTopOf, kPlate).Not()));
  EXPECT_THAT(Parse("near the bowl but not next to the plate").constraints,
              ElementsAre(Constraint::Relative(Relation::kNear, kBowl),
                          Constraint::Relative(Relation::kNextTo, kPlate).Not()));
  EXPECT_THAT(Parse("somewhere other than the bowl").constraints,
              ElementsAre(Constraint::Relative(Relation::kInside, kBowl).Not()));
  // "but" after "anywhere" is an exception, not "and".
  for (const char* text : {"anywhere but on the plate", "anywhere, but on the plate",
                           "anywhere but the plate"}) {
    EXPECT_THAT(Parse(text).constraints,
                ElementsAre(Constraint::Relative(Relation::kOnTopOf, kPlate).Not()))
        << text;
  }
  // Negated directions keep their viewpoint.
  EXPECT_THAT(Parse("not to the left of the plate, from my side").constraints,
              ElementsAre(Constraint::Relative(Relation::kLeftOf, kPlate, Frame::kUser).Not()));
  // "on its left": "it" is the reference said before in the same place.
  EXPECT_THAT(Parse("next to the plate, on its left").constraints,
              ElementsAre(Constraint::Relative(Relation::kNextTo, kPlate),
                          Constraint::Relative(Relation::kLeftOf, kPlate)));
  // "it" after a reference of the same place is that reference.
  EXPECT_THAT(Parse("next to the plate but not on it").constraints,
              ElementsAre(Constraint::Relative(Relation::kNextTo, kPlate),
                          Constraint::Relative(Relation::kOnTopOf, kPlate).Not()));
  // "not far from" is still near, not a negated far_from.
  EXPECT_EQ(One("not far from the bowl").relation, Relation::kNear);
  EXPECT_THROW(Parse("not anywhere"), PhraseError);
}

TEST(PhraseErrors, PlacesOffTheTableSaySo) {
  for (const char* text : {"on the floor", "in the sink", "behind me", "into the fridge"}) {
    try {
      Parse(text);
      FAIL() << "read " << text;
    } catch (const language::OffTableError& e) {
      EXPECT_THAT(e.what(), ::testing::AnyOf(HasSubstr("off the table"), HasSubstr("not on the table")))
          << text;
    }
  }
}

TEST(PhraseErrors, NotALocationQuotesThePartAndGivesAnExample) {
  try {
    Parse("xyzzy");
    FAIL() << "expected a PhraseError";
  } catch (const PhraseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("could not understand \"xyzzy\""));
    EXPECT_THAT(e.what(), HasSubstr("try a location such as \"to the left of the plate\""));
    EXPECT_EQ(e.field(), "where");
  }
  try {
    Parse("left of the plate and frobnicate");
    FAIL() << "expected a PhraseError";
  } catch (const PhraseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("could not understand \"frobnicate\""));
  }
}

TEST(PhraseErrors, EmptyOrNoLocation) {
  for (const char* text : {"", "   ", ",.", "put it", "from my side", "the mug"}) {
    EXPECT_THROW(Parse(text), PhraseError) << '"' << text << '"';
  }
}

TEST(PhraseErrors, RelationWithoutObject) {
  try {
    Parse("near");
    FAIL() << "expected a PhraseError";
  } catch (const PhraseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("needs an object"));
  }
}

TEST(PhraseErrors, ReferenceErrorsAreNotPhraseErrors) {
  // The resolver's error comes through as it is, not wrapped.
  try {
    Parse("on the pineapple");
    FAIL() << "expected a ReferenceError";
  } catch (const PhraseError&) {
    FAIL() << "a ReferenceError became a PhraseError";
  } catch (const language::ReferenceError& e) {
    EXPECT_EQ(e.field(), "reference");
  }
}

}  // namespace
}  // namespace placewise::constraints
