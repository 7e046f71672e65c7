// The one tokenizer: case, punctuation, curly quotes, dashes, contractions, numbers and units,
// sentence ends, and the byte ranges that let messages quote what was written.
#include <placewise/language/text.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "language/reading_scope.h"

namespace placewise::language {
namespace {

std::vector<std::string> Texts(const Tokens& tokens) {
  std::vector<std::string> out;
  for (const Token& t : tokens) out.push_back(t.text);
  return out;
}

using ::testing::ElementsAre;

std::size_t CountTokensForTest(const std::string& text) {
  std::size_t words = 0;
  for (const Token& t : Tokenize(text)) words += t.separator ? 0 : 1;
  return words;
}

TEST(Tokenize, LowerCaseWordsAndPunctuation) {
  EXPECT_THAT(Texts(Tokenize("PUT the Mug, please!")),
              ElementsAre("put", "the", "mug", ",", "please", "!"));
  const Tokens t = Tokenize("Put it. Then the plum; thanks");
  EXPECT_TRUE(t[2].ends_sentence());
  EXPECT_TRUE(t[6].ends_sentence());
  EXPECT_FALSE(Tokenize("a, b")[1].ends_sentence());
}

TEST(Tokenize, ContractionsAreSpeltOut) {
  EXPECT_THAT(Texts(Tokenize("don't touch it")), ElementsAre("do", "not", "touch", "it"));
  EXPECT_THAT(Texts(Tokenize("I'd like the mug")), ElementsAre("i", "would", "like", "the", "mug"));
  EXPECT_THAT(Texts(Tokenize("let's go")), ElementsAre("let", "us", "go"));
  EXPECT_THAT(Texts(Tokenize("can't")), ElementsAre("can", "not"));
  // A possessive stays: "the plate's left".
  EXPECT_THAT(Texts(Tokenize("the plate's left")), ElementsAre("the", "plate's", "left"));
  // Curly apostrophes too.
  EXPECT_THAT(Texts(Tokenize("don\u2019t")), ElementsAre("do", "not"));
}

TEST(Tokenize, TypographyNumbersAndUnits) {
  EXPECT_THAT(Texts(Tokenize("10cm left\u2014of the \u201cplate\u201d")),
              ElementsAre("10", "cm", "left", ",", "of", "the", "plate"));
  // A dash between spaces introduces what the words before it mean, as a colon does.
  EXPECT_THAT(Texts(Tokenize("tidy up \u2014 the mug")), ElementsAre("tidy", "up", ":", "the", "mug"));
  EXPECT_THAT(Texts(Tokenize("tidy up - the mug")), ElementsAre("tidy", "up", ":", "the", "mug"));
  EXPECT_THAT(Texts(Tokenize("0.5m or 2,5 cm")), ElementsAre("0.5", "m", "or", "2.5", "cm"));
  EXPECT_THAT(Texts(Tokenize("the front-left corner")),
              ElementsAre("the", "front", "left", "corner"));
  EXPECT_THAT(Texts(Tokenize("cheez-it box")), ElementsAre("cheez-it", "box"));
  EXPECT_THAT(Texts(Tokenize("10 cm. then")), ElementsAre("10", "cm", "then"));
  EXPECT_THAT(Texts(Tokenize("apple & pear")), ElementsAre("apple", "and", "pear"));
  // Text-speak and stretched words.
  EXPECT_THAT(Texts(Tokenize("can u put it nexto ur mug pleeease")),
              ElementsAre("can", "you", "put", "it", "next", "to", "your", "mug", "please"));
  EXPECT_TRUE(IsNumber("0.25"));
  EXPECT_FALSE(IsNumber("0.2.5"));
  EXPECT_EQ(NumberWord("twenty-five"), 25);
  EXPECT_EQ(NumberWord("seven"), 7);
  EXPECT_EQ(UnitMetres("cm", 10.0), 0.1);
  EXPECT_DOUBLE_EQ(*UnitMetres("inches", 2.0), 0.0508);
  EXPECT_FALSE(UnitMetres("apples", 2.0));
}

TEST(Tokenize, AMinusSignStaysWithItsNumber) {
  // A dash at the edge of a word is punctuation, but before a digit it is a sign: "-5 cm" must
  // never read as 5 cm.
  EXPECT_THAT(Texts(Tokenize("move it -5 cm")), ElementsAre("move", "it", "-5", "cm"));
  EXPECT_THAT(Texts(Tokenize("-left- of it")), ElementsAre("left", "of", "it"));
  EXPECT_FALSE(IsNumber("-5"));
}

TEST(Tokenize, ARunOfAndIsOneTokenQuotingAllOfIt) {
  const std::string text = "apple and and pear ++ & plum, and kiwi";
  const Tokens t = Tokenize(text);
  EXPECT_THAT(Texts(t), ElementsAre("apple", "and", "pear", "and", "plum", ",", "and", "kiwi"));
  EXPECT_EQ(Quote(text, t, 1, 2), "and and");
  EXPECT_EQ(Quote(text, t, 3, 4), "++ &");
  EXPECT_EQ(CountTokensForTest(std::string(500, '+')), 1u);
}

// A run of one punctuation mark is one mark (the fuzzer's ",,,,": every comma of a run was tried
// as the end of a clause, and the readings of a command multiplied with each).
TEST(Tokenize, ARunOfOneMarkIsOneMarkQuotingAllOfIt) {
  const std::string text = "the apple,,, the pear , , the plum!!! ok?!";
  const Tokens t = Tokenize(text);
  EXPECT_THAT(Texts(t), ElementsAre("the", "apple", ",", "the", "pear", ",", "the", "plum", "!",
                                    "ok", "?", "!"));
  EXPECT_EQ(Quote(text, t, 2, 3), ",,,");
  EXPECT_EQ(Quote(text, t, 5, 6), ", ,");
  EXPECT_EQ(Quote(text, t, 8, 9), "!!!");
  EXPECT_TRUE(t[8].ends_sentence());
}

// Within a ReadingScope tokens are kept up to a bound: texts said again read the same, texts past
// the bound (which clears what is kept) read as they did the first time, and the offsets are
// each text's; after the scope, the same.
TEST(Tokenize, TextsSaidAgainReadTheSameAfterTheCacheFillsAndClears) {
  std::optional<internal::ReadingScope> scope(std::in_place);
  std::vector<std::string> texts;
  for (int i = 0; i < 30000; ++i) {
    texts.push_back("put the apple " + std::to_string(i) + " cm left of the plate, don't tip it");
  }
  std::vector<Tokens> first;
  for (const std::string& text : texts) first.push_back(Tokenize(text));
  for (std::size_t i = texts.size(); i-- > 0;) {
    const Tokens again = Tokenize(texts[i]);
    ASSERT_EQ(again.size(), first[i].size()) << texts[i];
    for (std::size_t k = 0; k < again.size(); ++k) {
      EXPECT_EQ(again[k].text, first[i][k].text);
      EXPECT_EQ(again[k].begin, first[i][k].begin);
      EXPECT_EQ(again[k].end, first[i][k].end);
    }
  }
  EXPECT_THAT(Texts(first[123]), ElementsAre("put", "the", "apple", "123", "cm", "left", "of",
                                             "the", "plate", ",", "do", "not", "tip", "it"));
  // A returned copy is the caller's: changing it changes nothing kept.
  Tokens changed = Tokenize("the red mug");
  changed[1].text = "blue";
  EXPECT_THAT(Texts(Tokenize("the red mug")), ElementsAre("the", "red", "mug"));
  scope.reset();
  EXPECT_FALSE(internal::ReadingScope::Active());
  EXPECT_THAT(Texts(Tokenize(texts[7])), ElementsAre("put", "the", "apple", "7", "cm", "left",
                                                     "of", "the", "plate", ",", "do", "not", "tip",
                                                     "it"));
}

TEST(TokenLimit, CountsWordsAsTheGrammarReadsThem) {
  // 60 words between spaces, but every "+" is an "and": 119 words for the grammar.
  std::string plus = "apple";
  for (int i = 0; i < 59; ++i) plus += " +apple";
  EXPECT_EQ(CountTokensForTest(plus), 119u);
  EXPECT_THAT(TokenLimitProblem(Tokenize(plus), "the command"),
              ::testing::HasSubstr("the command reads as 119 words"));
  EXPECT_THAT(CommandTextProblem(plus), ::testing::HasSubstr("more than the limit of 100"));
  EXPECT_EQ(CommandTextProblem("put the apple & the pear in the bowl"), "");
  // The checks of every command come first: bytes and encoding.
  EXPECT_THAT(CommandTextProblem("put \xff"), ::testing::HasSubstr("not UTF-8"));
}

TEST(Tokenize, TokensQuoteTheOriginalText) {
  const std::string text = "Put  the \u201cBIG\u201d mug";
  const Tokens t = Tokenize(text);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(Quote(text, t, 1, 4), "the \u201cBIG\u201d mug");
  EXPECT_EQ(Join(t, 1, 4), "the big mug");
  EXPECT_THAT(Words("Hello, World!"), ElementsAre("hello", "world"));
}

TEST(CannotEndNounPhrase, FunctionWordsAndPunctuation) {
  for (const char* word : {"the", "to", "of", "and", "its", ",", "next"})
    EXPECT_TRUE(CannotEndNounPhrase(word)) << word;
  for (const char* word : {"bowl", "one", "apples", "left", "everything", "it"})
    EXPECT_FALSE(CannotEndNounPhrase(word)) << word;
}

}  // namespace
}  // namespace placewise::language
