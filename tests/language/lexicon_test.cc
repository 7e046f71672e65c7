// The vocabulary: names of the catalog's classes and categories, colours, verbs from WordNet and
// the hand list, their inflections, the phrase sets the grammars match.
#include <placewise/language/lexicon.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include <placewise/scene/error.h>

namespace placewise::language {
namespace {

using ::testing::ElementsAre;

TEST(Lexicon, SynonymsResolve) {
  const Lexicon& lexicon = Lexicon::Builtin();
  EXPECT_THAT(lexicon.ClassesNamed("spam"), ElementsAre("010_potted_meat_can"));
  EXPECT_THAT(lexicon.ClassesNamed("canned meat"), ElementsAre("010_potted_meat_can"));
  EXPECT_THAT(lexicon.ClassesNamed("mustard"), ElementsAre("006_mustard_bottle"));
  EXPECT_THAT(lexicon.ClassesNamed("cup"), ElementsAre("025_mug"));
  EXPECT_THAT(lexicon.ClassesNamed("banana"), ElementsAre("011_banana"));
  EXPECT_THAT(lexicon.ClassesNamed("011_banana"), ElementsAre("011_banana"));
  EXPECT_THAT(lexicon.ClassesNamed("Spam"), ElementsAre("010_potted_meat_can"));
  EXPECT_TRUE(lexicon.ClassesNamed("pineapple").empty());
  EXPECT_TRUE(lexicon.ClassesNamed("").empty());
  EXPECT_THAT(lexicon.SynonymsOf("025_mug"), ::testing::Contains("coffee cup"));
  EXPECT_TRUE(lexicon.SynonymsOf("nothing").empty());
}

TEST(Lexicon, PluralNamesResolveAndSayTheyArePlural) {
  const Lexicon& lexicon = Lexicon::Builtin();
  bool plural = false;
  EXPECT_THAT(lexicon.ClassesNamed("bananas", &plural), ElementsAre("011_banana"));
  EXPECT_TRUE(plural);
  EXPECT_THAT(lexicon.ClassesNamed("banana", &plural), ElementsAre("011_banana"));
  EXPECT_FALSE(plural);
  EXPECT_THAT(lexicon.ClassesNamed("peaches", &plural), ElementsAre("015_peach"));
  EXPECT_TRUE(plural);
  EXPECT_THAT(lexicon.ClassesNamed("soup cans", &plural), ElementsAre("005_tomato_soup_can"));
  EXPECT_TRUE(plural);
  // "scissors" is its own name, not the plural of "scissor".
  EXPECT_THAT(lexicon.ClassesNamed("scissors", &plural), ElementsAre("037_scissors"));
  EXPECT_FALSE(plural);
}

TEST(Lexicon, CorrectionIsTheOneNearestKnownWord) {
  const Lexicon& lexicon = Lexicon::Builtin();
  EXPECT_EQ(lexicon.Correction("mvoe"), "move");   // a swap
  EXPECT_EQ(lexicon.Correction("nxet"), "next");
  EXPECT_EQ(lexicon.Correction("ot"), "to");       // two letters: a swap only
  EXPECT_EQ(lexicon.Correction("bananna"), "banana");  // longer words: up to two edits
  EXPECT_EQ(lexicon.Correction("move"), std::nullopt);  // known words are not typos
  EXPECT_EQ(lexicon.Correction("xq"), std::nullopt);
  EXPECT_EQ(lexicon.Correction("qzxwv"), std::nullopt);  // nothing within one edit
  EXPECT_EQ(lexicon.Correction("Mvoe"), std::nullopt);  // only lower-case letters are read
  // Asked twice (the second from the cache), the answer is the same.
  EXPECT_EQ(lexicon.Correction("mvoe"), "move");
}

TEST(Lexicon, CategoryNamed) {
  const Lexicon& lexicon = Lexicon::Builtin();
  EXPECT_EQ(lexicon.CategoryNamed("dishes"), "dish");
  EXPECT_EQ(lexicon.CategoryNamed("dish"), "dish");
  EXPECT_EQ(lexicon.CategoryNamed("fruits"), "fruit");
  EXPECT_EQ(lexicon.CategoryNamed("Fruit"), "fruit");
  EXPECT_EQ(lexicon.CategoryNamed("citrus fruits"), "citrus");
  EXPECT_EQ(lexicon.CategoryNamed("drinkware"), "drink ware");
  EXPECT_EQ(lexicon.CategoryNamed("tins"), "canned food");
  EXPECT_EQ(lexicon.CategoryNamed("cleaning supplies"), "cleaning");
  EXPECT_EQ(lexicon.CategoryNamed("tools"), "tool");
  EXPECT_EQ(lexicon.CategoryNamed("pineapple"), std::nullopt);
  EXPECT_EQ(lexicon.CategoryNamed("banana"), std::nullopt);
  // Every category of the catalog has its words.
  for (const std::string& category : lexicon.catalog().category_ids())
    EXPECT_EQ(lexicon.CategoryNamed(category), category) << category;
}

TEST(Lexicon, ColourWords) {
  const Lexicon& lexicon = Lexicon::Builtin();
  EXPECT_EQ(lexicon.ColorNamed("yellow"), "yellow");
  EXPECT_EQ(lexicon.ColorNamed("Gray"), "grey");
  EXPECT_EQ(lexicon.ColorNamed("violet"), "purple");
  EXPECT_EQ(lexicon.ColorNamed("yellowish"), "yellow");
  EXPECT_EQ(lexicon.ColorNamed("banana"), std::nullopt);
  for (const std::string& colour : lexicon.catalog().color_names())
    EXPECT_EQ(lexicon.ColorNamed(colour), colour);
}

TEST(Lexicon, AllNamesHoldsClassNamesSynonymsAndCategoryPhrases) {
  const std::vector<std::string> names = Lexicon::Builtin().AllNames();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
  for (const char* name : {"banana", "canned meat", "dishes", "011_banana", "piece of fruit"}) {
    EXPECT_TRUE(std::binary_search(names.begin(), names.end(), std::string(name))) << name;
  }
}

TEST(Lexicon, Singular) {
  EXPECT_EQ(Singular("dishes"), "dish");
  EXPECT_EQ(Singular("berries"), "berry");
  EXPECT_EQ(Singular("boxes"), "box");
  EXPECT_EQ(Singular("fruits"), "fruit");
  EXPECT_EQ(Singular("peaches"), "peach");
  EXPECT_EQ(Singular("glasses"), "glass");
  EXPECT_EQ(Singular("scissors"), "scissors");
  EXPECT_EQ(Singular("glass"), "glass");
  EXPECT_EQ(Singular("citrus"), "citrus");
  EXPECT_EQ(Singular("apple"), "apple");
}

// The action of the verb at the start of `text`.
std::optional<Action> VerbOf(const std::string& text) {
  const auto match = Lexicon::Builtin().VerbAt(Tokenize(text), 0);
  if (!match) return std::nullopt;
  return match->action;
}

TEST(Lexicon, VerbsComeFromWordNetAndTheHandList) {
  const Lexicon& lexicon = Lexicon::Builtin();
  // Far more than a hand list: WordNet's put / move / take / give senses and their troponyms.
  EXPECT_GT(lexicon.wordnet_verb_count(), 150u);
  EXPECT_GT(lexicon.verb_count(), 300u);
  // Words only WordNet brings (troponyms of put.v.01, move.v.02, set_down.v.01).
  for (const char* word : {"reposition", "perch", "plonk", "deposit", "displace"}) {
    const auto match = lexicon.VerbAt(Tokenize(word), 0);
    ASSERT_TRUE(match) << word;
    EXPECT_EQ(match->action, Action::kPlace) << word;
    EXPECT_FALSE(match->sense.empty()) << word << " has no WordNet sense";
  }
  EXPECT_EQ(VerbOf("hand me the mug"), Action::kGive);
  EXPECT_EQ(VerbOf("fetch the mug"), Action::kGive);
  EXPECT_EQ(VerbOf("grab the mug"), Action::kPick);
  EXPECT_EQ(VerbOf("swap the mug and the plate"), Action::kSwap);
  EXPECT_EQ(VerbOf("hurl the mug"), Action::kUnsupported);
  EXPECT_EQ(VerbOf("pour the water"), Action::kUnsupported);
  EXPECT_EQ(VerbOf("slice the banana"), Action::kUnsupported);
  EXPECT_EQ(VerbOf("shatter the plate"), Action::kUnsafe);
  EXPECT_EQ(VerbOf("demolish the tower"), Action::kUnsafe);
  EXPECT_EQ(VerbOf("tidy up"), Action::kClear);
  EXPECT_EQ(VerbOf("please"), std::nullopt);
  EXPECT_EQ(VerbOf("banana"), std::nullopt);
}

TEST(Lexicon, VerbsInEveryInflectionAndWithParticles) {
  const Lexicon& lexicon = Lexicon::Builtin();
  EXPECT_EQ(lexicon.VerbLemma("placing"), "place");
  EXPECT_EQ(lexicon.VerbLemma("putting"), "put");
  EXPECT_EQ(lexicon.VerbLemma("dropped"), "drop");
  EXPECT_EQ(lexicon.VerbLemma("moves"), "move");
  EXPECT_EQ(lexicon.VerbLemma("carried"), "carry");
  EXPECT_EQ(lexicon.VerbLemma("threw"), "throw");  // WordNet's verb.exc
  EXPECT_EQ(lexicon.VerbLemma("brought"), "bring");
  const auto picked = lexicon.VerbAt(Tokenize("picked up the apple"), 0);
  ASSERT_TRUE(picked);
  EXPECT_EQ(picked->lemma, "pick up");
  EXPECT_EQ(picked->end, 2u);
  const auto let_go = lexicon.VerbAt(Tokenize("let go of it"), 0);
  ASSERT_TRUE(let_go);
  EXPECT_EQ(let_go->action, Action::kRelease);
  EXPECT_EQ(let_go->end, 3u);
}

TEST(Lexicon, ThingNounsAndOtherWords) {
  const Lexicon& lexicon = Lexicon::Builtin();
  for (const char* noun : {"knife", "knives", "fork", "spoon", "pineapple", "glass", "bottles"})
    EXPECT_TRUE(lexicon.IsThingNoun(noun)) << noun;
  for (const char* word : {"gently", "please", "quickly", "the"})
    EXPECT_FALSE(lexicon.IsThingNoun(word)) << word;
  EXPECT_TRUE(lexicon.Knows("banana"));
  EXPECT_TRUE(lexicon.Knows("leftmost"));
  EXPECT_TRUE(lexicon.Knows("putting"));
  EXPECT_TRUE(lexicon.Knows("10"));
  EXPECT_FALSE(lexicon.Knows("bananna"));
  EXPECT_FALSE(lexicon.Knows("zorbly"));
  EXPECT_EQ(lexicon.SizeWord("biggest"), "largest");
  EXPECT_EQ(lexicon.SizeWord("tiny"), "smallest");
  EXPECT_EQ(lexicon.Ordinal("second"), 2);
  EXPECT_EQ(lexicon.Ordinal("last"), -1);
  EXPECT_EQ(lexicon.PronounKind("the other one"), "other");
  EXPECT_EQ(lexicon.PronounKind("them"), "many");
  EXPECT_EQ(lexicon.GenericNoun("thing"), "one");
  EXPECT_EQ(lexicon.QuantityOf("a little"), 0.05);
  EXPECT_EQ(lexicon.RelativeDirectionOf("closer to me"), "user");
  EXPECT_EQ(lexicon.RequestKind("can i have"), "give");
}

TEST(PhraseSet, MatchesTheLongestPhraseAtAPosition) {
  PhraseSet set;
  set.Add("could you");
  set.Add("could you please");
  set.Add("please");
  const Tokens t = Tokenize("Could you please put it down, please");
  EXPECT_EQ(set.LongestAt(t, 0), 3u);
  EXPECT_EQ(set.LongestAt(t, 3), std::nullopt);
  EXPECT_EQ(set.LongestEndingAt(t, 0, t.size()), t.size() - 1);
  EXPECT_EQ(set.LongestAt(t, 6), std::nullopt);  // the comma
  EXPECT_TRUE(set.Contains("Could You"));
  EXPECT_FALSE(set.Contains("would you"));
  const Lexicon& lexicon = Lexicon::Builtin();
  EXPECT_EQ(lexicon.Politeness().LongestAt(Tokenize("would you mind putting"), 0), 3u);
  EXPECT_EQ(lexicon.Closers().LongestEndingAt(Tokenize("on the plate, thank you"), 0, 6), 4u);
}

TEST(Lexicon, MalformedDocumentsAreInputErrors) {
  const scene::Catalog& catalog = scene::Catalog::Builtin();
  EXPECT_THROW(Lexicon("{", "{}", catalog), scene::InputError);
  EXPECT_THROW(Lexicon("{}", "{}", catalog), scene::InputError);
}

}  // namespace
}  // namespace placewise::language
