// Text into tokens, the one way every parser of placewise reads English: typographic quotes and
// dashes made plain, lower case, contractions spelt out ("don't" → "do not", "let's" → "let
// us"), words split from punctuation, numbers glued to units split ("10cm" → "10 cm"), direction
// compounds split ("front-left" → "front left"), and sentence ends marked.
//
//   std::vector<Token> tokens = Tokenize("Could you put the mug 10cm left of the plate?");
//   // could you put the mug 10 cm left of the plate ?
//   std::string words = Join(tokens, 3, 5);   // "the mug"
//
// Every token keeps the byte range of the original text it came from, so messages quote what was
// written.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace placewise::language {

struct Token {
  std::string text;       // lower case; a separator holds its character
  std::size_t begin = 0;  // byte range in the original text
  std::size_t end = 0;
  bool separator = false;  // , ; . ! ? :
  // A sentence ends here (. ! ? ;), as opposed to a comma or colon.
  bool ends_sentence() const { return separator && text != "," && text != ":"; }
};

using Tokens = std::vector<Token>;

Tokens Tokenize(std::string_view text);

// The words of `tokens` (separators aside): what limits::kCommandWords bounds once the text is
// read, as it may read as more words than it has spaces ("a+b+c" is "a and b and c", "don't" is
// "do not"). "" when within the limit, else why not, naming `what` ("the command").
std::string TokenLimitProblem(const Tokens& tokens, std::string_view what);
// Every check a command passes before it is read: scene::CommandProblem (UTF-8, bytes, words
// between spaces), then TokenLimitProblem. "" when it passes.
std::string CommandTextProblem(std::string_view command);

// The words of tokens [begin, end) joined by spaces, separators included as written (",").
std::string Join(const Tokens& tokens, std::size_t begin, std::size_t end);
std::string Join(const Tokens& tokens);
// The words of tokens [begin, end) joined by spaces, separators left out.
std::string JoinWords(const Tokens& tokens, std::size_t begin, std::size_t end);

// Words only (no separators), lower case: the shape resolvers and lexicons look words up in.
std::vector<std::string> Words(std::string_view text);
// Whether `text` is already words (lower-case letters, '_' and single spaces): Words(text) is
// then the text split at its spaces.
bool IsPlainWords(std::string_view text);
// Words(text) joined by single spaces: the text itself when it is already of that shape.
std::string JoinedWords(std::string_view text);
// Appends `word` to `words`, after a space unless `words` is empty.
inline void AppendWord(std::string& words, std::string_view word) {
  if (!words.empty()) words += ' ';
  words += word;
}

// A number written with digits ("10", "0.5", "2,5").
bool IsNumber(std::string_view word);
// "seven" → 7, "twenty-five" → 25; nothing for other words.
std::optional<int> NumberWord(std::string_view word);
// Metres in `value` of `unit` ("cm", "centimetres", "mm", "m", "in", "inches", "ft"); nothing for
// other words.
std::optional<double> UnitMetres(std::string_view unit, double value);
bool IsUnitWord(std::string_view word);

// Articles, prepositions, conjunctions, possessives and punctuation: words no noun phrase ends
// in ("the bowl to" names nothing, so a parser need not try it).
bool CannotEndNounPhrase(std::string_view word);

// Edits between two words, a swap of neighbours counting as one ("bwol" → "bowl"): the optimal
// string alignment distance.
int TypoDistance(std::string_view a, std::string_view b);

// The original text of tokens [begin, end).
std::string Quote(std::string_view original, const Tokens& tokens, std::size_t begin,
                  std::size_t end);

}  // namespace placewise::language
