#include <placewise/language/reference.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <variant>
#include <vector>

#include <placewise/scene/scene.h>

#include "language/reading_scope.h"

namespace placewise::language {
namespace {

using namespace placewise::scene;  // NOLINT: the scene's types are this test's vocabulary

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using Ids = std::vector<std::string>;

Object At(Object object, double x, double y) {
  object.position = Eigen::Vector3d(x, y, 0.0);
  return object;
}

// Robot's view: left = +y, front = −x.
Scene Breakfast() {
  Scene scene;
  scene.objects.push_back(At(MakeObject("029_plate", "029_plate"), 0.1, 0.0));
  scene.objects.push_back(At(MakeObject("013_apple", "013_apple"), -0.1, 0.2));
  scene.objects.push_back(At(MakeObject("apple_2", "013_apple"), -0.05, -0.2));
  scene.objects.push_back(At(MakeObject("011_banana", "011_banana"), 0.25, 0.2));
  scene.objects.push_back(At(MakeObject("017_orange", "017_orange"), -0.25, 0.0));
  scene.objects.push_back(At(MakeObject("025_mug", "025_mug"), 0.3, -0.2));
  return scene;
}

Ids Resolve(const Scene& scene, const std::string& phrase, const Ids& exclude = {}) {
  ResolveOptions options;
  options.exclude = exclude;
  return ResolveReference(scene, phrase, options).ids;
}

// The ReferenceError that resolving `phrase` throws.
ReferenceError ResolveError(const Scene& scene, const std::string& phrase,
                            const Ids& exclude = {}) {
  ResolveOptions options;
  options.exclude = exclude;
  try {
    const ReferenceMatch match = ResolveReference(scene, phrase, options);
    ADD_FAILURE() << "'" << phrase << "' resolved to " << ::testing::PrintToString(match.ids);
  } catch (const ReferenceError& e) {
    return e;
  }
  return ReferenceError(ReferenceError::Kind::kUnknown, "", {}, "");
}

TEST(ResolveReference, Id) {
  const Scene scene = Breakfast();
  const ReferenceMatch match = ResolveReference(scene, "011_banana");
  EXPECT_THAT(match.ids, ElementsAre("011_banana"));
  EXPECT_FALSE(match.group);
  EXPECT_EQ(match.phrase, "011_banana");
  EXPECT_THAT(Resolve(scene, "apple_2"), ElementsAre("apple_2"));
  EXPECT_THAT(Resolve(scene, "the Apple_2"), ElementsAre("apple_2"));
}

TEST(ResolveReference, IdWrittenAsWords) {
  Scene scene;
  scene.objects.push_back(At(MakeCustomObject("box_a", Shape::Box(0.1, 0.1, 0.1)), 0.0, 0.0));
  EXPECT_THAT(Resolve(scene, "the box a"), ElementsAre("box_a"));
  EXPECT_THAT(Resolve(scene, "box_a"), ElementsAre("box_a"));
}

TEST(ResolveReference, ClassName) {
  const Scene scene = Breakfast();
  EXPECT_THAT(Resolve(scene, "the banana"), ElementsAre("011_banana"));
  EXPECT_THAT(Resolve(scene, "the plate"), ElementsAre("029_plate"));
  EXPECT_THAT(Resolve(scene, "The Mug"), ElementsAre("025_mug"));
  EXPECT_THAT(Resolve(scene, "a banana"), ElementsAre("011_banana"));
}

TEST(ResolveReference, Synonym) {
  const Scene scene = Breakfast();
  EXPECT_THAT(Resolve(scene, "the cup"), ElementsAre("025_mug"));
  EXPECT_THAT(Resolve(scene, "the coffee mug"), ElementsAre("025_mug"));
  EXPECT_THAT(Resolve(scene, "the dinner plate"), ElementsAre("029_plate"));
  Scene pantry;
  pantry.objects.push_back(At(MakeObject("010_potted_meat_can", "010_potted_meat_can"), 0, 0));
  EXPECT_THAT(Resolve(pantry, "the spam"), ElementsAre("010_potted_meat_can"));
  EXPECT_THAT(Resolve(pantry, "canned meat"), ElementsAre("010_potted_meat_can"));
}

TEST(ResolveReference, CustomObjectByName) {
  Scene scene = Breakfast();
  scene.objects.push_back(At(MakeCustomObject("crate", Shape::Box(0.1, 0.1, 0.1)), 0.0, -0.1));
  EXPECT_THAT(Resolve(scene, "the crate"), ElementsAre("crate"));
}

TEST(ResolveReference, PluralNamesAGroup) {
  const ReferenceMatch match = ResolveReference(Breakfast(), "the apples");
  EXPECT_THAT(match.ids, ElementsAre("013_apple", "apple_2"));
  EXPECT_TRUE(match.group);
  EXPECT_THAT(Resolve(Breakfast(), "both apples"), ElementsAre("013_apple", "apple_2"));
}

// "the clamps": every object whose everyday name ends in the noun, beside the class named so;
// "the clamp" is still the one called so.
TEST(ResolveReference, APluralHeadNounNamesEveryNameEndingInIt) {
  Scene scene;
  scene.objects.push_back(At(MakeObject("051_large_clamp", "051_large_clamp"), 0.1, 0.0));
  scene.objects.push_back(At(MakeObject("052_extra_large_clamp", "052_extra_large_clamp"), -0.1, 0.2));
  scene.objects.push_back(At(MakeObject("037_scissors", "037_scissors"), -0.2, -0.2));
  EXPECT_THAT(Resolve(scene, "both clamps"), ElementsAre("051_large_clamp", "052_extra_large_clamp"));
  EXPECT_THAT(Resolve(scene, "the clamps"), ElementsAre("051_large_clamp", "052_extra_large_clamp"));
  // "the clamp" with a clamp and an extra large clamp: either is a clamp, so which?
  EXPECT_THROW(Resolve(scene, "the clamp"), ReferenceError);
  EXPECT_THAT(Resolve(scene, "the extra large clamp"), ElementsAre("052_extra_large_clamp"));
}

// "the closest bowl" is closest to ResolveOptions::nearest_to when it is set, else to the front.
TEST(ResolveReference, ClosestToTheObjectPlaced) {
  Scene scene = Breakfast();
  ResolveOptions options;
  options.nearest_to = "011_banana";  // at the back left
  EXPECT_THAT(ResolveReference(scene, "the closest apple", options).ids, ElementsAre("013_apple"));
  options.nearest_to = "025_mug";  // at the back right
  EXPECT_THAT(ResolveReference(scene, "the nearest apple", options).ids, ElementsAre("apple_2"));
}

TEST(ResolveReference, CategoryNamesAGroupWithoutTheExcludedObject) {
  const Scene scene = Breakfast();
  ResolveOptions options;
  options.exclude = {"011_banana"};
  const ReferenceMatch match = ResolveReference(scene, "the fruits", options);
  EXPECT_THAT(match.ids, ElementsAre("013_apple", "apple_2", "017_orange"));
  EXPECT_TRUE(match.group);
  EXPECT_THAT(Resolve(scene, "the fruits"),
              ElementsAre("013_apple", "apple_2", "011_banana", "017_orange"));
  // "fruit" is a mass noun: a group even in the singular.
  const ReferenceMatch fruit = ResolveReference(scene, "the fruit");
  EXPECT_TRUE(fruit.group);
  EXPECT_EQ(fruit.ids.size(), 4u);
  EXPECT_THAT(Resolve(scene, "the citrus fruits"), ElementsAre("017_orange"));
  EXPECT_THAT(Resolve(scene, "the dishes"), ElementsAre("029_plate"));
  EXPECT_THAT(Resolve(scene, "the drinkware"), ElementsAre("025_mug"));
  EXPECT_THAT(Resolve(scene, "the other fruits", {"011_banana"}),
              ElementsAre("013_apple", "apple_2", "017_orange"));
}

TEST(ResolveReference, SingularCategoryMustBeUnique) {
  Scene scene = Breakfast();
  EXPECT_THAT(Resolve(scene, "the dish"), ElementsAre("029_plate"));
  scene.objects.push_back(At(MakeObject("024_bowl", "024_bowl"), 0.0, -0.1));
  const ReferenceError e = ResolveError(scene, "the dish");
  EXPECT_EQ(e.kind(), ReferenceError::Kind::kAmbiguous);
  EXPECT_THAT(e.candidates(), ElementsAre("029_plate", "024_bowl"));
  EXPECT_THAT(Resolve(scene, "the containers"), ElementsAre("025_mug", "024_bowl"));
}

TEST(ResolveReference, Colour) {
  const Scene scene = Breakfast();
  EXPECT_THAT(Resolve(scene, "the yellow object"), ElementsAre("011_banana"));
  EXPECT_THAT(Resolve(scene, "the yellow thing"), ElementsAre("011_banana"));
  const ReferenceMatch red = ResolveReference(scene, "the red objects");
  EXPECT_THAT(red.ids, ElementsAre("029_plate", "013_apple", "apple_2", "025_mug"));
  EXPECT_TRUE(red.group);
  EXPECT_THAT(Resolve(scene, "the red fruits"), ElementsAre("013_apple", "apple_2"));
  EXPECT_THAT(Resolve(scene, "the yellow fruit"), ElementsAre("011_banana"));
}

TEST(ResolveReference, OrangeTheFruitAndOrangeTheColour) {
  Scene scene;
  scene.objects.push_back(At(MakeObject("017_orange", "017_orange"), 0.0, 0.2));
  Object crate = At(MakeCustomObject("crate", Shape::Box(0.1, 0.1, 0.1)), 0.0, -0.2);
  crate.color = "orange";
  scene.objects.push_back(crate);
  scene.objects.push_back(At(MakeObject("011_banana", "011_banana"), 0.2, 0.0));

  EXPECT_THAT(Resolve(scene, "the orange"), ElementsAre("017_orange"));
  const ReferenceError e = ResolveError(scene, "the orange object");
  EXPECT_EQ(e.kind(), ReferenceError::Kind::kAmbiguous);
  EXPECT_THAT(e.candidates(), ElementsAre("017_orange", "crate"));
  EXPECT_THAT(Resolve(scene, "the orange objects"), ElementsAre("017_orange", "crate"));
  EXPECT_THAT(Resolve(scene, "the orange object", {"017_orange"}), ElementsAre("crate"));
}

TEST(ResolveReference, OrangeObjectWithoutAnOrange) {
  Scene scene;
  scene.objects.push_back(At(MakeObject("015_peach", "015_peach"), 0.0, 0.2));
  scene.objects.push_back(At(MakeObject("011_banana", "011_banana"), 0.2, 0.0));
  EXPECT_THAT(Resolve(scene, "the orange object"), ElementsAre("015_peach"));
  const ReferenceError e = ResolveError(scene, "the orange");
  EXPECT_EQ(e.kind(), ReferenceError::Kind::kUnknown);
  EXPECT_THAT(e.what(), HasSubstr("there is no orange"));
}

TEST(ResolveReference, TheOtherObjects) {
  const Scene scene = Breakfast();
  const ReferenceMatch match =
      ResolveReference(scene, "the other objects", [] {
        ResolveOptions options;
        options.exclude = {"011_banana"};
        return options;
      }());
  EXPECT_THAT(match.ids, ElementsAre("029_plate", "013_apple", "apple_2", "017_orange", "025_mug"));
  EXPECT_TRUE(match.group);
  EXPECT_THAT(Resolve(scene, "the others", {"011_banana", "025_mug"}),
              ElementsAre("029_plate", "013_apple", "apple_2", "017_orange"));
}

TEST(ResolveReference, Tags) {
  EXPECT_THAT(Resolve(Breakfast(), "the sweet things"),
              ElementsAre("013_apple", "apple_2", "011_banana", "017_orange"));
}

TEST(ResolveReference, Selectors) {
  const Scene scene = Breakfast();
  EXPECT_THAT(Resolve(scene, "the leftmost apple"), ElementsAre("013_apple"));
  EXPECT_THAT(Resolve(scene, "the rightmost apple"), ElementsAre("apple_2"));
  EXPECT_THAT(Resolve(scene, "the apple on the right"), ElementsAre("apple_2"));
  EXPECT_THAT(Resolve(scene, "the apple on the left"), ElementsAre("013_apple"));
  EXPECT_THAT(Resolve(scene, "the apple in front"), ElementsAre("013_apple"));
  EXPECT_THAT(Resolve(scene, "the apple at the back"), ElementsAre("apple_2"));
  EXPECT_THAT(Resolve(scene, "the nearest fruit"), ElementsAre("017_orange"));
  EXPECT_THAT(Resolve(scene, "the biggest fruit"), ElementsAre("011_banana"));
  EXPECT_THAT(Resolve(scene, "the smallest fruit"), ElementsAre("017_orange"));
  EXPECT_THAT(Resolve(scene, "the tallest object"), ElementsAre("025_mug"));
  const ReferenceMatch match = ResolveReference(scene, "the leftmost apple");
  EXPECT_FALSE(match.group);
  // The selector applies after exclusion.
  EXPECT_THAT(Resolve(scene, "the leftmost apple", {"013_apple"}), ElementsAre("apple_2"));
}

TEST(ResolveReference, AmbiguousSingular) {
  const Scene scene = Breakfast();
  const ReferenceError e = ResolveError(scene, "the apple");
  EXPECT_EQ(e.kind(), ReferenceError::Kind::kAmbiguous);
  EXPECT_THAT(e.candidates(), ElementsAre("013_apple", "apple_2"));
  EXPECT_EQ(e.phrase(), "the apple");
  EXPECT_EQ(e.field(), "reference");
  EXPECT_THAT(e.what(), HasSubstr("ambiguous"));
  EXPECT_THAT(e.what(), HasSubstr("013_apple"));
  EXPECT_THAT(e.what(), HasSubstr("apple_2"));
  // Not ambiguous once one of them is the object being placed.
  EXPECT_THAT(Resolve(scene, "the apple", {"apple_2"}), ElementsAre("013_apple"));
  // A ReferenceError is an InputError.
  EXPECT_THROW((void)ResolveReference(scene, "the red object"), InputError);
}

// The non-throwing form gives the same answer and the same error as the throwing one.
TEST(LookUpReference, ReturnsWhatResolveReferenceThrows) {
  const Scene scene = Breakfast();
  const OrError<ReferenceMatch> found = LookUpReference(scene, "the banana");
  ASSERT_TRUE(std::holds_alternative<ReferenceMatch>(found));
  EXPECT_THAT(std::get<ReferenceMatch>(found).ids, ElementsAre("011_banana"));
  for (const std::string phrase : {"the apple", "the pineapple", "the bowl"}) {
    const OrError<ReferenceMatch> failed = LookUpReference(scene, phrase);
    ASSERT_TRUE(std::holds_alternative<ReferenceError>(failed)) << phrase;
    const ReferenceError thrown = ResolveError(scene, phrase);
    EXPECT_EQ(std::get<ReferenceError>(failed).kind(), thrown.kind()) << phrase;
    EXPECT_STREQ(std::get<ReferenceError>(failed).what(), thrown.what()) << phrase;
    EXPECT_EQ(std::get<ReferenceError>(failed).candidates(), thrown.candidates()) << phrase;
  }
  EXPECT_THROW((void)ValueOrThrow(LookUpReference(scene, "the apple")), ReferenceError);
}

// Custom objects are called by the words of their ids: "cube" for red_cube, with the colour and
// size the scene gives them, and WordNet's other words for the same thing ("block").
TEST(ResolveReference, CustomObjectsByTheWordsOfTheirIds) {
  Scene scene;
  auto cube = [](const std::string& id, double side, const std::string& colour, double x) {
    Object o = MakeCustomObject(id, Shape::Box(side, side, side));
    o.color = colour;
    o.position = Eigen::Vector3d(x, 0.0, 0.0);
    return o;
  };
  scene.objects.push_back(cube("red_cube", 0.05, "red", 0.0));
  scene.objects.push_back(cube("small_red_cube", 0.035, "red", 0.1));
  scene.objects.push_back(cube("cube_3", 0.05, "green", -0.1));
  EXPECT_EQ(EverydayName(scene.objects[0]), "cube");
  EXPECT_EQ(EverydayName(scene.objects[2]), "cube");
  EXPECT_EQ(ResolveError(scene, "the cube").candidates(), scene.ids());
  EXPECT_THAT(ResolveError(scene, "the red cube").candidates(),
              ElementsAre("red_cube", "small_red_cube"));
  EXPECT_THAT(Resolve(scene, "the big red cube"), ElementsAre("red_cube"));
  EXPECT_THAT(Resolve(scene, "the small red cube"), ElementsAre("small_red_cube"));
  EXPECT_THAT(Resolve(scene, "the green block"), ElementsAre("cube_3"));
  EXPECT_THAT(Resolve(scene, "cube_3"), ElementsAre("cube_3"));
  // An id that says a colour the scene does not give still names its object.
  scene.objects[2].color = "";
  scene.objects[2].id = "blue_cube";
  EXPECT_THAT(Resolve(scene, "the blue cube"), ElementsAre("blue_cube"));
}

// A superlative with a tie is no answer: which of the two alike?
TEST(ResolveReference, ASuperlativeWithATieIsAmbiguous) {
  Scene scene;
  scene.objects.push_back(At(MakeObject("clamp_a", "051_large_clamp"), -0.2, 0.15));
  scene.objects.push_back(At(MakeObject("clamp_b", "051_large_clamp"), 0.1, -0.15));
  scene.objects.push_back(At(MakeObject("052_extra_large_clamp", "052_extra_large_clamp"), 0.2,
                             0.2));
  const ReferenceError e = ResolveError(scene, "the smaller clamp");
  EXPECT_EQ(e.kind(), ReferenceError::Kind::kAmbiguous);
  EXPECT_THAT(e.candidates(), ElementsAre("clamp_a", "clamp_b"));
  EXPECT_THAT(Resolve(scene, "the biggest clamp"), ElementsAre("052_extra_large_clamp"));
  EXPECT_THAT(Resolve(scene, "the leftmost clamp"), ElementsAre("052_extra_large_clamp"));
}

TEST(ResolveReference, UnknownObject) {
  const Scene scene = Breakfast();
  const ReferenceError e = ResolveError(scene, "the pineapple");
  EXPECT_EQ(e.kind(), ReferenceError::Kind::kUnknown);
  EXPECT_EQ(e.phrase(), "the pineapple");
  EXPECT_THAT(e.what(), HasSubstr("not in the scene"));
  for (const std::string& id : scene.ids()) EXPECT_THAT(e.what(), HasSubstr(id));
  EXPECT_EQ(e.candidates(), scene.ids());
}

TEST(ResolveReference, KnownClassAbsentFromTheScene) {
  const ReferenceError e = ResolveError(Breakfast(), "the bowl");
  EXPECT_EQ(e.kind(), ReferenceError::Kind::kUnknown);
  EXPECT_THAT(e.what(), HasSubstr("not in the scene"));
  EXPECT_THAT(e.what(), HasSubstr("there is no bowl"));
  EXPECT_EQ(ResolveError(Breakfast(), "the tools").kind(), ReferenceError::Kind::kUnknown);
}

TEST(ResolveReference, OnlyMatchIsTheExcludedObject) {
  const ReferenceError e = ResolveError(Breakfast(), "the banana", {"011_banana"});
  EXPECT_EQ(e.kind(), ReferenceError::Kind::kUnknown);
  EXPECT_THAT(e.what(), HasSubstr("the object being placed"));
  EXPECT_EQ(ResolveError(Breakfast(), "011_banana", {"011_banana"}).kind(),
            ReferenceError::Kind::kUnknown);
}

TEST(ResolveReference, WordsThatFitNothing) {
  const Scene scene = Breakfast();
  // Words the resolver knows that fit nothing here: a missing object.
  const ReferenceError purple = ResolveError(scene, "the purple banana");
  EXPECT_EQ(purple.kind(), ReferenceError::Kind::kMissing);
  EXPECT_THAT(purple.what(), HasSubstr("no purple banana on the table"));
  EXPECT_EQ(ResolveError(scene, "the green one").kind(), ReferenceError::Kind::kMissing);
  const ReferenceError shiny = ResolveError(scene, "the shiny apple");
  EXPECT_EQ(shiny.kind(), ReferenceError::Kind::kUnknown);
  EXPECT_THAT(shiny.what(), HasSubstr("shiny"));
  EXPECT_EQ(ResolveError(scene, "").kind(), ReferenceError::Kind::kUnknown);
  EXPECT_EQ(ResolveError(scene, "the").kind(), ReferenceError::Kind::kUnknown);
  EXPECT_THAT(ResolveError(Scene{}, "the apple").what(), HasSubstr("the table is empty"));
}

TEST(Words, LowerCaseWordsWithoutPunctuation) {
  EXPECT_THAT(Words("Place the MUG, next to 'the plate's rim'."),
              ElementsAre("place", "the", "mug", "next", "to", "the", "plate's", "rim"));
  EXPECT_THAT(Words("put 029_plate left-of the extra-large clamp"),
              ElementsAre("put", "029_plate", "left-of", "the", "extra-large", "clamp"));
  EXPECT_THAT(Words("\t3 apples\n"), ElementsAre("3", "apples"));
  EXPECT_THAT(Words("-dash- 'quoted' \"double\""), ElementsAre("dash", "quoted", "double"));
  EXPECT_TRUE(Words("").empty());
  EXPECT_TRUE(Words(" ,;!? ").empty());
  EXPECT_TRUE(Words("'' -- '").empty());
}

TEST(IsReferenceWord, KnowsDeterminersNamesColoursAndSelectors) {
  for (const char* word : {"the", "those", "other", "object", "things", "leftmost", "yellow",
                           "apple", "bananas", "fruits", "spam"}) {
    EXPECT_TRUE(IsReferenceWord(word)) << word;
  }
  for (const char* word : {"quickly", "place", "between", "pineapple"}) {
    EXPECT_FALSE(IsReferenceWord(word)) << word;
  }
}

// What a scene's names are is kept between look-ups: a scene whose objects change (the same ids,
// another class; a custom object renamed) is read anew, never by what was kept of it.
TEST(ResolveReference, AChangedSceneIsReadByItsNewNames) {
  Scene scene = Breakfast();
  EXPECT_THAT(Resolve(scene, "the mug"), ElementsAre("025_mug"));
  scene.objects.back() = At(MakeObject("025_mug", "024_bowl"), 0.3, -0.2);  // now a bowl
  EXPECT_THAT(Resolve(scene, "the bowl"), ElementsAre("025_mug"));
  EXPECT_EQ(ResolveError(scene, "the mug").kind(), ReferenceError::Kind::kUnknown);
  Scene custom;
  custom.objects.push_back(At(MakeCustomObject("tray", Shape::Box(0.3, 0.2, 0.02)), 0.0, 0.0));
  EXPECT_THAT(Resolve(custom, "the tray"), ElementsAre("tray"));
  custom.objects.front().id = "crate";
  EXPECT_THAT(Resolve(custom, "the crate"), ElementsAre("crate"));
  EXPECT_EQ(ResolveError(custom, "the tray").kind(), ReferenceError::Kind::kUnknown);
}

// Within one reading scope (one command) what each span of words names is kept per scene: the
// same words in a changed scene are read by its new names, and a scene read again by its own.
TEST(ResolveReference, KeptSpansBelongToTheirScene) {
  const internal::ReadingScope scope;
  Scene scene = Breakfast();
  Scene changed = scene;
  changed.objects.back() = At(MakeObject("025_mug", "024_bowl"), 0.3, -0.2);  // now a bowl
  for (int pass = 0; pass < 2; ++pass) {
    EXPECT_THAT(Resolve(scene, "the mug"), ElementsAre("025_mug"));
    EXPECT_EQ(ResolveError(changed, "the mug").kind(), ReferenceError::Kind::kUnknown);
    EXPECT_THAT(Resolve(changed, "the bowl"), ElementsAre("025_mug"));
    EXPECT_THAT(Resolve(scene, "the mug on the left"), ElementsAre("025_mug"));
  }
}

// The cache answers with what it keeps: the same answer, not a copy, each time it is asked.
TEST(LookUpCache, AnswersWithTheAnswerItKeeps) {
  const Scene scene = Breakfast();
  LookUpCache cache;
  const OrError<ReferenceMatch>& first = cache.LookUp(scene, "the plate");
  const OrError<ReferenceMatch>& nothing = cache.LookUp(scene, "the knife");
  EXPECT_EQ(&first, &cache.LookUp(scene, "the plate"));
  EXPECT_EQ(&nothing, &cache.LookUp(scene, "the knife"));
  ASSERT_TRUE(std::holds_alternative<ReferenceMatch>(first));
  EXPECT_THAT(std::get<ReferenceMatch>(first).ids, ElementsAre("029_plate"));
  ASSERT_TRUE(std::holds_alternative<ReferenceError>(nothing));
  EXPECT_EQ(std::get<ReferenceError>(nothing).kind(), ReferenceError::Kind::kUnknown);
  // Other options are another question.
  ResolveOptions without_plate;
  without_plate.exclude = {"029_plate"};
  EXPECT_NE(&first, &cache.LookUp(scene, "the plate", without_plate));
}

// A copied error says what the original says.
TEST(ReferenceError, ACopySaysWhatTheOriginalSays) {
  const ReferenceError original(ReferenceError::Kind::kAmbiguous, "the apple",
                                {"013_apple", "apple_2"}, "which apple?");
  const ReferenceError copy = original;  // NOLINT(performance-unnecessary-copy-initialization)
  EXPECT_EQ(copy.kind(), ReferenceError::Kind::kAmbiguous);
  EXPECT_EQ(copy.phrase(), "the apple");
  EXPECT_THAT(copy.candidates(), ElementsAre("013_apple", "apple_2"));
  EXPECT_EQ(copy.field(), "reference");
  EXPECT_EQ(copy.message(), "which apple?");
  EXPECT_STREQ(copy.what(), original.what());
}

}  // namespace
}  // namespace placewise::language
