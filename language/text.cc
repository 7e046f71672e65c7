#include <placewise/language/text.h>
#include <placewise/scene/limits.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <unordered_map>
#include <vector>

#include "language/reading_scope.h"

namespace placewise::language {
namespace {

using WordSet = std::set<std::string, std::less<>>;

const WordSet kUnitWords = {"cm",          "cms", "centimetre", "centimetres", "centimeter",
                            "centimeters", "mm",  "millimetre", "millimetres", "millimeter",
                            "millimeters", "m",   "metre",      "metres",      "meter",
                            "meters",      "in",  "inch",       "inches",      "ft",
                            "foot",        "feet"};
// Hyphenated words made of these are split ("left-hand", "front-left").
const WordSet kDirectionParts = {"left", "right", "front", "back",   "rear",   "hand",  "side",
                                 "near", "far",   "top",   "middle", "centre", "center"};
// A full stop after these ends an abbreviation, not a sentence.
const WordSet kAbbreviations = {"cm", "mm", "m", "in", "ft", "approx", "ca", "min", "max", "e.g",
                                "i.e", "etc"};

// Contractions spelt out. "'s" is left alone: it is a possessive as often as "is".
const std::map<std::string, std::vector<std::string>, std::less<>> kContractions = {
    {"don't", {"do", "not"}},      {"dont", {"do", "not"}},       {"doesn't", {"does", "not"}},
    {"didn't", {"did", "not"}},    {"can't", {"can", "not"}},     {"cannot", {"can", "not"}},
    {"won't", {"will", "not"}},    {"wouldn't", {"would", "not"}}, {"shouldn't", {"should", "not"}},
    {"couldn't", {"could", "not"}}, {"isn't", {"is", "not"}},      {"aren't", {"are", "not"}},
    {"wasn't", {"was", "not"}},    {"mustn't", {"must", "not"}},  {"haven't", {"have", "not"}},
    {"i'd", {"i", "would"}},       {"i'll", {"i", "will"}},       {"i'm", {"i", "am"}},
    {"i've", {"i", "have"}},       {"im", {"i", "am"}},           {"you'd", {"you", "would"}},
    {"you've", {"you", "have"}},   {"we've", {"we", "have"}},     {"they've", {"they", "have"}},
    {"you'll", {"you", "will"}},   {"you're", {"you", "are"}},    {"we'd", {"we", "would"}},
    {"we'll", {"we", "will"}},     {"we're", {"we", "are"}},      {"let's", {"let", "us"}},
    {"lets", {"let", "us"}},       {"it's", {"it", "is"}},        {"that's", {"that", "is"}},
    {"what's", {"what", "is"}},    {"where's", {"where", "is"}},  {"there's", {"there", "is"}},
    {"here's", {"here", "is"}},    {"who's", {"who", "is"}},      {"how's", {"how", "is"}},
    {"gonna", {"going", "to"}},    {"wanna", {"want", "to"}},     {"gotta", {"got", "to"}},
    {"gimme", {"give", "me"}},     {"lemme", {"let", "me"}},      {"y'all", {"you"}},
    // Text-speak: "can u put", "ur left", "thx".
    {"u", {"you"}},                {"ur", {"your"}},              {"thx", {"thanks"}},
    {"ty", {"thank", "you"}},      {"nexto", {"next", "to"}},     {"nextto", {"next", "to"}},
    {"ontop", {"on", "top"}},      {"infront", {"in", "front"}},
};

// "pleeease", "sooo": a letter said three or more times is one letter (English spells none
// three times).
std::string Unstretched(const std::string& word) {
  std::string out;
  for (std::size_t i = 0; i < word.size(); ++i) {
    std::size_t run = 1;
    while (i + run < word.size() && word[i + run] == word[i]) ++run;
    const bool letter = std::isalpha(static_cast<unsigned char>(word[i])) != 0;
    out.append(letter && run >= 3 ? 1 : run, word[i]);
    i += run - 1;
  }
  return out;
}

struct Normalized {
  std::string text;
  std::vector<std::size_t> offset;  // original byte of each byte of `text`, and one past the end
  std::vector<bool> dash;           // the byte was an en or em dash
};

// Typographic apostrophes and quotes become ASCII ones, dashes become commas, no-break spaces
// spaces.
Normalized Normalize(std::string_view text) {
  Normalized out;
  out.text.reserve(text.size());
  out.offset.reserve(text.size() + 1);
  out.dash.reserve(text.size());
  auto put = [&](char c, std::size_t original, bool dash = false) {
    out.text.push_back(c);
    out.offset.push_back(original);
    out.dash.push_back(dash);
  };
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == 0xE2 && i + 2 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0x80) {
      const auto d = static_cast<unsigned char>(text[i + 2]);
      char replacement = 0;
      if (d == 0x98 || d == 0x99) replacement = '\'';
      if (d == 0x9C || d == 0x9D) replacement = '"';
      if (d == 0x93 || d == 0x94) replacement = ',';
      if (d == 0xA6) replacement = '.';  // an ellipsis
      if (replacement != 0) {
        put(replacement, i, d == 0x93 || d == 0x94);
        i += 3;
        continue;
      }
    }
    if (c == 0xC2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0xA0) {
      put(' ', i);
      i += 2;
      continue;
    }
    put(static_cast<char>(c), i);
    ++i;
  }
  out.offset.push_back(text.size());
  return out;
}

bool IsWordChar(unsigned char c) {
  return std::isalnum(c) || c == '_' || c == '-' || c == '\'' || c >= 0x80;
}

}  // namespace

bool IsNumber(std::string_view word) {
  bool digit = false;
  int points = 0;
  for (char c : word) {
    if (std::isdigit(static_cast<unsigned char>(c))) {
      digit = true;
    } else if (c == '.') {
      ++points;
    } else {
      return false;
    }
  }
  return digit && points <= 1;
}

bool IsUnitWord(std::string_view word) { return kUnitWords.count(word) > 0; }

bool CannotEndNounPhrase(std::string_view word) {
  static const std::set<std::string, std::less<>> words = {
      "the",  "a",   "an",    "to",    "of",   "in",   "on",   "at",    "into", "onto", "from",
      "with", "by",  "and",   "or",    "but",  "its",  "their", "his",  "her",  "my",   "your",
      "our",  "then", "than", "next",  "close", "near", ",",    ":",    ";"};
  return words.count(word) > 0;
}

std::optional<double> UnitMetres(std::string_view unit, double value) {
  static const std::map<std::string, double, std::less<>> divisors = {
      {"cm", 100.0},          {"cms", 100.0},          {"centimetre", 100.0},
      {"centimetres", 100.0}, {"centimeter", 100.0},   {"centimeters", 100.0},
      {"mm", 1000.0},         {"millimetre", 1000.0},  {"millimetres", 1000.0},
      {"millimeter", 1000.0}, {"millimeters", 1000.0}, {"m", 1.0},
      {"metre", 1.0},         {"metres", 1.0},         {"meter", 1.0},
      {"meters", 1.0}};
  static const std::map<std::string, double, std::less<>> factors = {
      {"in", 0.0254}, {"inch", 0.0254}, {"inches", 0.0254},
      {"ft", 0.3048}, {"foot", 0.3048}, {"feet", 0.3048}};
  // Divisors keep the metric units exact: 10 cm is 0.1, not 0.1000000001.
  if (const auto it = divisors.find(unit); it != divisors.end()) return value / it->second;
  if (const auto it = factors.find(unit); it != factors.end()) return value * it->second;
  return std::nullopt;
}

std::optional<int> NumberWord(std::string_view word) {
  static const std::map<std::string, int, std::less<>> numbers = {
      {"zero", 0},     {"one", 1},      {"two", 2},        {"three", 3},     {"four", 4},
      {"five", 5},     {"six", 6},      {"seven", 7},      {"eight", 8},     {"nine", 9},
      {"ten", 10},     {"eleven", 11},  {"twelve", 12},    {"thirteen", 13}, {"fourteen", 14},
      {"fifteen", 15}, {"sixteen", 16}, {"seventeen", 17}, {"eighteen", 18}, {"nineteen", 19},
      {"twenty", 20},  {"thirty", 30},  {"forty", 40},     {"fifty", 50},    {"sixty", 60},
      {"seventy", 70}, {"eighty", 80},  {"ninety", 90},    {"hundred", 100}};
  if (const auto it = numbers.find(word); it != numbers.end()) return it->second;
  const std::size_t dash = word.find('-');
  if (dash != std::string_view::npos) {
    const auto tens = NumberWord(word.substr(0, dash));
    const auto ones = NumberWord(word.substr(dash + 1));
    if (tens && ones && *tens >= 20 && *tens % 10 == 0 && *ones < 10) return *tens + *ones;
  }
  return std::nullopt;
}

namespace {

Tokens TokenizeAnew(std::string_view original) {
  const Normalized norm = Normalize(original);
  const std::string& s = norm.text;
  Tokens tokens;
  // About one token per space or mark: most texts then fill it without growing it.
  tokens.reserve(1 + static_cast<std::size_t>(std::count_if(s.begin(), s.end(), [](char c) {
                   return !std::isalnum(static_cast<unsigned char>(c));
                 })));
  auto push_text = [&](std::string text, std::size_t b, std::size_t e, bool separator) {
    Token token;
    token.begin = norm.offset[b];
    token.end = norm.offset[e];
    token.separator = separator;
    token.text = std::move(text);
    tokens.push_back(std::move(token));
  };
  auto push = [&](std::size_t b, std::size_t e, bool separator) {
    std::string text;
    for (std::size_t i = b; i < e; ++i) {
      const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(s[i])));
      text.push_back(!separator && c == ',' ? '.' : c);  // a decimal comma inside a number
    }
    push_text(std::move(text), b, e, separator);
  };
  auto push_word = [&](std::size_t b, std::size_t e) {
    // Quotes and dashes at the edges are punctuation ("'plate'", "apples'"), but for a minus
    // sign ("-5"): a negative number is read as one, never as the number without its sign.
    auto minus = [&](std::size_t i) {
      return s[i] == '-' && i + 1 < e && std::isdigit(static_cast<unsigned char>(s[i + 1]));
    };
    while (b < e && (s[b] == '\'' || (s[b] == '-' && !minus(b)))) ++b;
    while (e > b && (s[e - 1] == '\'' || s[e - 1] == '-')) --e;
    if (b == e) return;
    std::string lower;
    for (std::size_t i = b; i < e; ++i)
      lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(s[i]))));
    if (std::string plain = Unstretched(lower); plain != lower) {
      push_text(std::move(plain), b, e, false);
      return;
    }
    // "the left-hand plate", "your right-hand side": left and right.
    if (lower == "left-hand" || lower == "lefthand" || lower == "right-hand" ||
        lower == "righthand") {
      push_text(lower.rfind("left", 0) == 0 ? "left" : "right", b, e, false);
      return;
    }
    if (const auto it = kContractions.find(lower); it != kContractions.end()) {
      for (const std::string& word : it->second) push_text(word, b, e, false);
      return;
    }
    // "10cm", "0.5m", "10-cm": a number glued to its unit.
    std::size_t digits = 0;
    while (digits < lower.size() && (std::isdigit(static_cast<unsigned char>(lower[digits])) ||
                                     lower[digits] == '.' || lower[digits] == ',')) {
      ++digits;
    }
    if (digits > 0 && digits < lower.size()) {
      const std::size_t unit = lower[digits] == '-' ? digits + 1 : digits;
      if (kUnitWords.count(lower.substr(unit)) > 0) {
        push(b, b + digits, false);
        push(b + unit, e, false);
        return;
      }
    }
    // "left-hand", "front-left": words of the grammar, not names.
    if (lower.find('-') != std::string::npos) {
      std::vector<std::pair<std::size_t, std::size_t>> parts;
      std::size_t start = 0;
      bool all_directions = true;
      while (start <= lower.size()) {
        std::size_t dash = lower.find('-', start);
        if (dash == std::string::npos) dash = lower.size();
        if (kDirectionParts.count(lower.substr(start, dash - start)) == 0) all_directions = false;
        parts.emplace_back(start, dash);
        start = dash + 1;
      }
      // "orange-coloured", "blue-colored": a colour and the word for it.
      const std::string last = lower.substr(parts.back().first);
      const bool coloured = parts.size() == 2 && (last == "coloured" || last == "colored");
      if (all_directions || coloured) {
        for (const auto& [pb, pe] : parts) push(b + pb, b + pe, false);
        return;
      }
    }
    push(b, e, false);
  };

  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if ((c == '-' || (c == ',' && norm.dash[i])) && i > 0 && s[i - 1] == ' ' &&
        i + 1 < s.size() && s[i + 1] == ' ') {
      // "tidy up the tools - the scissors go by the drill": a dash between spaces introduces
      // what the words before it mean, as a colon does.
      push_text(":", i, i + 1, true);
      ++i;
    } else if (IsWordChar(c)) {
      std::size_t j = i;
      while (j < s.size()) {
        const auto d = static_cast<unsigned char>(s[j]);
        if (IsWordChar(d)) {
          ++j;
          continue;
        }
        const bool decimal = (d == '.' || d == ',') && j > i && j + 1 < s.size() &&
                             std::isdigit(static_cast<unsigned char>(s[j - 1])) &&
                             std::isdigit(static_cast<unsigned char>(s[j + 1]));
        if (!decimal) break;
        ++j;
      }
      push_word(i, j);
      i = j;
    } else if (c == '&' || c == '+') {
      push(i, i + 1, false);
      tokens.back().text = "and";
      ++i;
    } else if (c == ',' || c == ';' || c == '.' || c == '!' || c == '?' || c == ':') {
      const bool abbreviation = c == '.' && !tokens.empty() && !tokens.back().separator &&
                                kAbbreviations.count(tokens.back().text) > 0;
      if (!abbreviation) push(i, i + 1, true);
      ++i;
    } else {
      ++i;  // spaces, quotes, brackets
    }
  }
  // "the apple and and the pear", "apple ++ pear": an "and" said again at once adds nothing, and
  // a run of them (found by the fuzzer: 66 "+" in a row) made every reading of the command try
  // each as the end of a list. A run is one "and", quoting all of it.
  // So is a run of one punctuation mark (",,,,", "!!!", found by the fuzzer: every comma of a
  // run was tried as the end of a clause): one mark, quoting all of it.
  std::size_t kept = 0;
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const bool again = kept > 0 && tokens[k].separator == tokens[kept - 1].separator &&
                       tokens[k].text == tokens[kept - 1].text &&
                       (tokens[k].separator || tokens[k].text == "and");
    if (again) {
      tokens[kept - 1].end = tokens[k].end;
      continue;
    }
    if (kept != k) tokens[kept] = std::move(tokens[k]);
    ++kept;
  }
  tokens.resize(kept);
  return tokens;
}

}  // namespace

namespace internal {
namespace {

struct ScopeState {
  int depth = 0;
  std::vector<void (*)()> forget;
};
thread_local ScopeState scope_state;

}  // namespace

ReadingScope::ReadingScope() { ++scope_state.depth; }

ReadingScope::~ReadingScope() {
  if (--scope_state.depth > 0) return;
  for (void (*forget)() : scope_state.forget) forget();
}

bool ReadingScope::Active() { return scope_state.depth > 0; }

void ReadingScope::AtEnd(void (*forget)()) {
  if (std::find(scope_state.forget.begin(), scope_state.forget.end(), forget) ==
      scope_state.forget.end())
    scope_state.forget.push_back(forget);
}

}  // namespace internal

namespace {

// The tokens of the texts read in the current ReadingScope (texts up to 256 bytes; about 1 MiB
// in all, past which they are cleared). Tokenizing is a pure function of the text, so what is
// kept changes no answer: it saves the work and the allocations, which dominate under ASan.
struct TokenMemo {
  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  std::unordered_map<std::string, Tokens, Hash, std::equal_to<>> tokens;
  std::size_t bytes = 0;
};
thread_local TokenMemo token_memo;

void ForgetTokens() { token_memo = TokenMemo(); }  // frees the buckets too

// Calls `use` with the tokens of `text`: the memo's own while a reading scope keeps them (no
// copy), else tokenized for the call.
template <typename Use>
void WithTokens(std::string_view text, Use&& use) {
  constexpr std::size_t kLongest = 256;         // longer texts are tokenized each time
  constexpr std::size_t kMostBytes = 1u << 20;  // texts and tokens kept, about
  if (text.size() > kLongest || !internal::ReadingScope::Active()) {
    use(TokenizeAnew(text));
    return;
  }
  internal::ReadingScope::AtEnd(ForgetTokens);
  if (const auto hit = token_memo.tokens.find(text); hit != token_memo.tokens.end()) {
    use(hit->second);
    return;
  }
  Tokens tokens = TokenizeAnew(text);
  const std::size_t bytes = 2 * text.size() + tokens.size() * sizeof(Token) + 64;
  if (token_memo.bytes + bytes > kMostBytes) ForgetTokens();
  token_memo.bytes += bytes;
  use(token_memo.tokens.emplace(std::string(text), std::move(tokens)).first->second);
}

}  // namespace

Tokens Tokenize(std::string_view text) {
  Tokens out;
  WithTokens(text, [&](const Tokens& tokens) { out = tokens; });
  return out;
}

std::string TokenLimitProblem(const Tokens& tokens, std::string_view what) {
  const auto words = static_cast<std::size_t>(
      std::count_if(tokens.begin(), tokens.end(), [](const Token& t) { return !t.separator; }));
  if (words <= scene::limits::kCommandWords) return "";
  return std::string(what) + " reads as " + std::to_string(words) +
         " words (\"&\" and \"+\" are each \"and\", \"don't\" is two), more than the limit of " +
         std::to_string(scene::limits::kCommandWords);
}

std::string CommandTextProblem(std::string_view command) {
  std::string problem = scene::CommandProblem(command);
  if (problem.empty()) problem = TokenLimitProblem(Tokenize(command), "the command");
  return problem;
}

std::string Join(const Tokens& tokens, std::size_t begin, std::size_t end) {
  std::string out;
  for (std::size_t i = begin; i < end && i < tokens.size(); ++i) {
    if (!out.empty() && !tokens[i].separator) out += ' ';
    out += tokens[i].text;
  }
  return out;
}

std::string Join(const Tokens& tokens) { return Join(tokens, 0, tokens.size()); }

int TypoDistance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  // One flat table (words are short: no allocation up to 32 letters each).
  constexpr std::size_t kSmall = 33;
  int small[kSmall * kSmall];
  std::vector<int> large;
  int* d = small;
  if (n + 1 > kSmall || m + 1 > kSmall) {
    large.assign((n + 1) * (m + 1), 0);
    d = large.data();
  }
  const std::size_t w = m + 1;
  auto at = [&](std::size_t i, std::size_t j) -> int& { return d[i * w + j]; };
  for (std::size_t i = 0; i <= n; ++i) at(i, 0) = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) at(0, j) = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
    }
  }
  return at(n, m);
}

// Resolvers look up such phrases thousands of times per command: they are not tokenized.
bool IsPlainWords(std::string_view text) {
  return !text.empty() && text.front() != ' ' && text.back() != ' ' &&
         std::all_of(text.begin(), text.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || c == '_' || c == ' '; }) &&
         text.find("  ") == std::string_view::npos;
}

std::string JoinWords(const Tokens& tokens, std::size_t begin, std::size_t end) {
  end = std::min(end, tokens.size());
  std::size_t size = 0;
  for (std::size_t i = begin; i < end; ++i) {
    if (!tokens[i].separator) size += tokens[i].text.size() + 1;
  }
  std::string out;
  out.reserve(size);
  for (std::size_t i = begin; i < end; ++i) {
    if (!tokens[i].separator) AppendWord(out, tokens[i].text);
  }
  return out;
}

std::string JoinedWords(std::string_view text) {
  if (IsPlainWords(text)) return std::string(text);
  std::string out;
  out.reserve(text.size());
  WithTokens(text, [&](const Tokens& tokens) {
    for (const Token& t : tokens) {
      if (!t.separator) AppendWord(out, t.text);
    }
  });
  return out;
}

std::vector<std::string> Words(std::string_view text) {
  std::vector<std::string> out;
  if (IsPlainWords(text)) {
    for (std::size_t at = 0; at <= text.size();) {
      const std::size_t space = std::min(text.find(' ', at), text.size());
      out.emplace_back(text.substr(at, space - at));
      at = space + 1;
    }
    return out;
  }
  WithTokens(text, [&](const Tokens& tokens) {
    for (const Token& t : tokens) {
      if (!t.separator) out.push_back(t.text);
    }
  });
  return out;
}

std::string Quote(std::string_view original, const Tokens& tokens, std::size_t begin,
                  std::size_t end) {
  if (begin >= end || begin >= tokens.size()) return "";
  end = std::min(end, tokens.size());
  const std::size_t from = tokens[begin].begin;
  const std::size_t to = std::max(from, tokens[end - 1].end);
  return std::string(original.substr(from, to - from));
}

}  // namespace placewise::language
