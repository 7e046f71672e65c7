// Parsing rules (in order):
//
//  1. Line endings: "\r\n" and a lone "\r" become "\n".
//
//  2. Labels: Thought, Action, Action Input, Observation, Final Answer.
//     - At the start of a line a label may be decorated and in any case: leading whitespace, a
//       list or quote marker ("- ", "* ", "+ ", "> ", "1. "), a markdown header ("### "),
//       emphasis ("**Action:**", "*Action*:", "__Action__:"), a number ("Action 1:", as
//       LangChain's `Action\s*\d*\s*:`), the words joined by space, "_", "-" or nothing
//       ("Action_Input", "FinalAnswer"), "Thoughts" for "Thought", and an ASCII or full-width
//       colon. Without a colon it is a label only when nothing else is on the line
//       ("### Thought", "**Action**"); its value then starts on the next line.
//     - Inside a line (LangChain's one-line "Action: x Action Input: y") only Action,
//       Action Input and Final Answer count, capitalised, after a non-word character, with a
//       colon; an inline Action only when an Action Input follows somewhere, an inline
//       Action Input only when an Action precedes it. So "the next action: ..." in a thought
//       is text, and so is "no further Action: needed" before a Final Answer.
//     - A label's value runs to the next label or the end of the (cut) reply.
//
//     - "Question:" at a line start is a label too: before any other label it is the echoed
//       question, whose value is dropped; after one it starts a hallucinated next episode and
//       ends the reply like an Observation (truncated_observation stays false).
//
//  3. Observation: the first Observation label (line start only, like the stop sequence
//     "\nObservation") ends the reply; everything from it on is dropped and
//     truncated_observation is set.
//
//  4. Action: the first Action label whose tool is not empty and not a placeholder ("None",
//     "N/A", "null", "-") is the action; later actions are ignored. Its tool comes from the
//     first non-empty line of its value, trimmed of whitespace, quotes, back-ticks, emphasis
//     and trailing ".,;:*". A call form there names tool and input: `tool(input)`,
//     `tool[input]`, `tool "input"`, `tool {json}`, `tool: input`, `tool(key="input")`, and
//     `snake_case_tool input` (bare, only when the tool name contains "_"). Anything else is
//     the tool name as written, so the unknown-tool Observation shows the model its text.
//
//  5. Action Input: the first Action Input label after the action and before the next Action.
//     Its value, trimmed, with a fence (```lang ... ```) removed, then repeatedly: trailing
//     periods dropped, one pair of matching quotes ("", '', ``, “”, ‘’; not `"a", "b"`),
//     back-tick runs or emphasis stars removed, and a JSON value holding exactly one string
//     (or, with no string, one number) replaced by it ({"object": "banana"}, ["banana"],
//     {'where': 'on the plate'}); a JSON value with no string or number ({}, []) becomes "";
//     JSON with a "relation" or "constraints" key (the constraint language) is kept whole.
//     Inner newlines of a multi-line input are kept. An empty Action Input value falls back to
//     the call form's input. A missing Action Input means the call form's input, or "" (the
//     tools get_object_list and release_object take none).
//
//  6. Final Answer: used only when there is no action (an action wins, unlike LangChain, which
//     rejects the pair). The value of the first Final Answer label, trimmed, an unbalanced
//     fence line at its edge removed; it may be empty.
//
//  7. Thought: the text before the first label and the values of the Thought labels before the
//     chosen Action (or Final Answer; all of them when there is neither), each trimmed, the
//     non-empty ones joined by "\n", without the labels.
//
//  8. Neither action nor final answer: format_error is
//     "Invalid Format: Missing 'Action Input:' after 'Action:'" when an Action label has an
//     empty value and no Action Input follows it (LangChain's second check), otherwise
//     "Invalid Format: Missing 'Action:' after 'Thought:'" (also for an empty reply).
//
// No regex (std::regex recurses per character and can overflow the stack on long replies), no
// <cctype> (undefined for negative chars); everything is linear in the reply's length.
#include <placewise/agent/react_parser.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace placewise::agent {
namespace {

enum class Label { kQuestion, kThought, kAction, kActionInput, kObservation, kFinalAnswer };

struct LabelHit {
  Label label;
  std::size_t begin = 0;  // first character of the label, decoration included
  std::size_t end = 0;    // first character of its value
  bool inline_hit = false;
};

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f'; }
bool IsBlank(char c) { return c == ' ' || c == '\t'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool IsAlnum(char c) { return IsAlpha(c) || IsDigit(c); }
bool IsWordChar(char c) { return IsAlnum(c) || c == '_'; }
bool IsUpper(char c) { return c >= 'A' && c <= 'Z'; }
char ToLower(char c) { return IsUpper(c) ? static_cast<char>(c - 'A' + 'a') : c; }
bool IsEmphasis(char c) { return c == '*' || c == '_'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
  return s;
}

std::string Normalize(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r') {
      out.push_back('\n');
      if (i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else {
      out.push_back(text[i]);
    }
  }
  return out;
}

// Case-insensitive match of the lower-case ASCII `word` at s[p...e); returns the end or npos.
std::size_t MatchWord(std::string_view s, std::size_t p, std::size_t e, std::string_view word) {
  if (e - p < word.size()) return std::string_view::npos;
  for (std::size_t i = 0; i < word.size(); ++i) {
    if (ToLower(s[p + i]) != word[i]) return std::string_view::npos;
  }
  return p + word.size();
}

struct NameMatch {
  Label label;
  std::size_t end;
};

// A label name at s[p...e): one or two words, the second after spaces, "_", "-" or nothing.
std::optional<NameMatch> MatchName(std::string_view s, std::size_t p, std::size_t e) {
  struct Name {
    Label label;
    std::string_view first;
    std::string_view second;
  };
  // Longest first: "Action Input" before "Action", "Thoughts" before "Thought".
  static constexpr Name kNames[] = {
      {Label::kActionInput, "action", "input"}, {Label::kFinalAnswer, "final", "answer"},
      {Label::kObservation, "observation", ""}, {Label::kThought, "thoughts", ""},
      {Label::kThought, "thought", ""},         {Label::kAction, "action", ""},
      {Label::kQuestion, "question", ""},
  };
  for (const Name& name : kNames) {
    std::size_t q = MatchWord(s, p, e, name.first);
    if (q == std::string_view::npos) continue;
    if (!name.second.empty()) {
      std::size_t r = q;
      while (r < e && r - q < 3 && (IsBlank(s[r]) || s[r] == '_' || s[r] == '-')) ++r;
      q = MatchWord(s, r, e, name.second);
      if (q == std::string_view::npos) continue;
    }
    if (q < e && IsAlnum(s[q])) continue;  // "Actions", "Thoughtful", "Observational"
    return NameMatch{name.label, q};
  }
  return std::nullopt;
}

std::size_t SkipBlanks(std::string_view s, std::size_t p, std::size_t e) {
  while (p < e && IsBlank(s[p])) ++p;
  return p;
}

std::size_t SkipEmphasis(std::string_view s, std::size_t p, std::size_t e) {
  std::size_t q = p;
  while (q < e && q - p < 3 && IsEmphasis(s[q])) ++q;
  return q;
}

// ":" or the full-width "：" (U+FF1A) some models write; returns the end or npos.
std::size_t MatchColon(std::string_view s, std::size_t p, std::size_t e) {
  if (p < e && s[p] == ':') return p + 1;
  if (e - p >= 3 && s.substr(p, 3) == "\xEF\xBC\x9A") return p + 3;
  return std::string_view::npos;
}

// After the name: an optional number, closing emphasis, then a colon (or, when `allow_bare`,
// nothing else on the line). Returns where the value starts, or npos.
std::size_t MatchLabelTail(std::string_view s, std::size_t p, std::size_t e, bool allow_bare) {
  std::size_t q = SkipBlanks(s, p, e);
  if (q < e && IsDigit(s[q])) {
    while (q < e && IsDigit(s[q])) ++q;
    p = q;
  }
  p = SkipBlanks(s, SkipEmphasis(s, p, e), e);
  std::size_t colon = MatchColon(s, p, e);
  if (colon != std::string_view::npos) return SkipEmphasis(s, colon, e);
  if (allow_bare && SkipBlanks(s, p, e) == e) return e;
  return std::string_view::npos;
}

std::optional<LabelHit> MatchLineStartLabel(std::string_view s, std::size_t b, std::size_t e) {
  std::size_t p = SkipBlanks(s, b, e);
  if (p < e && s[p] == '>') p = SkipBlanks(s, p + 1, e);
  if (p + 1 < e && (s[p] == '-' || s[p] == '*' || s[p] == '+') && IsBlank(s[p + 1])) {
    p = SkipBlanks(s, p + 1, e);
  } else if (p < e && IsDigit(s[p])) {
    std::size_t q = p;
    while (q < e && q - p < 3 && IsDigit(s[q])) ++q;
    if (q + 1 < e && (s[q] == '.' || s[q] == ')') && IsBlank(s[q + 1])) {
      p = SkipBlanks(s, q + 1, e);
    }
  }
  if (p < e && s[p] == '#') {
    while (p < e && s[p] == '#') ++p;
    p = SkipBlanks(s, p, e);
  }
  p = SkipEmphasis(s, p, e);
  std::optional<NameMatch> name = MatchName(s, p, e);
  if (!name) return std::nullopt;
  std::size_t value = MatchLabelTail(s, name->end, e, /*allow_bare=*/true);
  if (value == std::string_view::npos) return std::nullopt;
  return LabelHit{name->label, b, value, false};
}

// Inline labels start with a capital after a non-word character; emphasis stars before it
// belong to the label. `from` is where the line's text (after a line-start label) begins.
std::optional<LabelHit> MatchInlineLabel(std::string_view s, std::size_t from, std::size_t p,
                                         std::size_t e) {
  if (s[p] != 'A' && s[p] != 'F') return std::nullopt;
  std::size_t begin = p;
  while (begin > from && s[begin - 1] == '*') --begin;
  if (begin > from && IsWordChar(s[begin - 1])) return std::nullopt;
  std::optional<NameMatch> name = MatchName(s, p, e);
  if (!name || (name->label != Label::kAction && name->label != Label::kActionInput &&
                name->label != Label::kFinalAnswer)) {
    return std::nullopt;
  }
  std::size_t value = MatchLabelTail(s, name->end, e, /*allow_bare=*/false);
  if (value == std::string_view::npos) return std::nullopt;
  return LabelHit{name->label, begin, value, true};
}

struct Scan {
  std::vector<LabelHit> hits;
  std::size_t cut;  // the end of the usable reply
  bool truncated_observation = false;
};

Scan ScanLabels(std::string_view s) {
  Scan scan{{}, s.size()};
  std::size_t b = 0;
  while (b < s.size()) {
    std::size_t e = s.find('\n', b);
    if (e == std::string_view::npos) e = s.size();
    std::size_t from = b;
    if (std::optional<LabelHit> hit = MatchLineStartLabel(s, b, e)) {
      if (hit->label == Label::kObservation) {
        scan.cut = b;
        scan.truncated_observation = true;
        break;
      }
      if (hit->label == Label::kQuestion && !scan.hits.empty()) {
        scan.cut = b;
        break;
      }
      scan.hits.push_back(*hit);
      from = hit->end;
    }
    for (std::size_t p = from; p < e; ++p) {
      if (std::optional<LabelHit> hit = MatchInlineLabel(s, from, p, e)) {
        scan.hits.push_back(*hit);
        p = hit->end - 1;
      }
    }
    b = e + 1;
  }
  // Inline Action needs a later Action Input, inline Action Input an earlier Action.
  bool action_before = false;
  std::vector<bool> input_after(scan.hits.size() + 1, false);
  for (std::size_t i = scan.hits.size(); i-- > 0;) {
    input_after[i] = input_after[i + 1] || scan.hits[i].label == Label::kActionInput;
  }
  std::vector<LabelHit> kept;
  kept.reserve(scan.hits.size());
  for (std::size_t i = 0; i < scan.hits.size(); ++i) {
    const LabelHit& hit = scan.hits[i];
    bool keep = !hit.inline_hit || hit.label == Label::kFinalAnswer ||
                (hit.label == Label::kAction && input_after[i + 1]) ||
                (hit.label == Label::kActionInput && action_before);
    if (hit.label == Label::kAction) action_before = true;
    if (keep) kept.push_back(hit);
  }
  scan.hits = std::move(kept);
  return scan;
}

std::vector<std::string_view> Lines(std::string_view s) {
  std::vector<std::string_view> lines;
  std::size_t b = 0;
  while (true) {
    std::size_t e = s.find('\n', b);
    if (e == std::string_view::npos) {
      lines.push_back(s.substr(b));
      return lines;
    }
    lines.push_back(s.substr(b, e - b));
    b = e + 1;
  }
}

// "```" or "```json" alone on a line.
bool IsFenceLine(std::string_view line) {
  line = Trim(line);
  if (line.substr(0, 3) != "```") return false;
  for (char c : line.substr(3)) {
    if (!IsAlnum(c) && c != '_' && c != '-' && c != '+') return false;
  }
  return true;
}

std::string_view JoinedRange(std::string_view s, const std::vector<std::string_view>& lines,
                             std::size_t first, std::size_t last) {
  if (first >= last) return {};
  std::size_t b = static_cast<std::size_t>(lines[first].data() - s.data());
  std::size_t e =
      static_cast<std::size_t>(lines[last - 1].data() - s.data()) + lines[last - 1].size();
  return Trim(s.substr(b, e - b));
}

// Drops the fence line at an edge when the fences do not pair up (a reply wrapped in ``` whose
// other fence lies in another label's value).
std::string_view TrimUnbalancedFence(std::string_view s) {
  s = Trim(s);
  if (s.find("```") == std::string_view::npos) return s;
  std::vector<std::string_view> lines = Lines(s);
  std::size_t fences = 0;
  for (std::string_view line : lines) fences += IsFenceLine(line) ? 1 : 0;
  if (fences % 2 == 0) return s;
  if (IsFenceLine(lines.back())) return JoinedRange(s, lines, 0, lines.size() - 1);
  if (IsFenceLine(lines.front())) return JoinedRange(s, lines, 1, lines.size());
  return s;
}

// The inside of a fenced block that starts the value (up to its closing fence), else the value
// with an unbalanced edge fence dropped.
std::string_view StripFence(std::string_view s) {
  s = Trim(s);
  std::vector<std::string_view> lines = Lines(s);
  if (lines.size() >= 2 && IsFenceLine(lines.front())) {
    for (std::size_t i = 1; i < lines.size(); ++i) {
      if (Trim(lines[i]) == "```") return JoinedRange(s, lines, 1, i);
    }
    return JoinedRange(s, lines, 1, lines.size());
  }
  return TrimUnbalancedFence(s);
}

// A small JSON (or Python-literal) reader that collects the scalar leaves of a value.
class JsonLeaves {
 public:
  explicit JsonLeaves(std::string_view s) : s_(s) {}

  // The single string leaf (or, with no string, the single number; with no leaf at all, "") of a
  // value that is the whole of the text; nullopt for anything else.
  std::optional<std::string> Single() {
    if (!Value(0)) return std::nullopt;
    SkipSpace();
    if (p_ != s_.size()) return std::nullopt;
    if (strings_.size() == 1) return strings_.front();
    if (strings_.empty() && numbers_.size() == 1) return numbers_.front();
    if (strings_.empty() && numbers_.empty()) return std::string();  // {} or [] or null
    return std::nullopt;
  }

 private:
  static constexpr int kMaxDepth = 16;

  void SkipSpace() {
    while (p_ < s_.size() && IsSpace(s_[p_])) ++p_;
  }

  bool Value(int depth) {
    if (depth > kMaxDepth) return false;
    SkipSpace();
    if (p_ >= s_.size()) return false;
    char c = s_[p_];
    if (c == '{') return Object(depth);
    if (c == '[') return Array(depth);
    if (c == '"' || c == '\'') {
      std::string str;
      if (!String(&str)) return false;
      strings_.push_back(std::move(str));
      return true;
    }
    if (c == '-' || IsDigit(c)) {
      std::size_t b = p_++;
      while (p_ < s_.size() &&
             (IsAlnum(s_[p_]) || s_[p_] == '.' || s_[p_] == '-' || s_[p_] == '+')) {
        ++p_;
      }
      numbers_.emplace_back(s_.substr(b, p_ - b));
      return true;
    }
    for (std::string_view word : {"true", "false", "null", "True", "False", "None"}) {
      if (s_.substr(p_, word.size()) == word) {
        p_ += word.size();
        return true;
      }
    }
    return false;
  }

  bool Object(int depth) {
    ++p_;
    SkipSpace();
    if (p_ < s_.size() && s_[p_] == '}') return ++p_, true;
    while (true) {
      SkipSpace();
      if (p_ >= s_.size()) return false;
      if (s_[p_] == '"' || s_[p_] == '\'') {
        std::string key;
        if (!String(&key)) return false;
      } else if (IsAlpha(s_[p_]) || s_[p_] == '_') {
        while (p_ < s_.size() && IsWordChar(s_[p_])) ++p_;
      } else {
        return false;
      }
      SkipSpace();
      if (p_ >= s_.size() || s_[p_] != ':') return false;
      ++p_;
      if (!Value(depth + 1)) return false;
      SkipSpace();
      if (p_ >= s_.size()) return false;
      if (s_[p_] == '}') return ++p_, true;
      if (s_[p_] != ',') return false;
      ++p_;
    }
  }

  bool Array(int depth) {
    ++p_;
    SkipSpace();
    if (p_ < s_.size() && s_[p_] == ']') return ++p_, true;
    while (true) {
      if (!Value(depth + 1)) return false;
      SkipSpace();
      if (p_ >= s_.size()) return false;
      if (s_[p_] == ']') return ++p_, true;
      if (s_[p_] != ',') return false;
      ++p_;
    }
  }

  static void AppendUtf8(std::uint32_t cp, std::string* out) {
    if (cp < 0x80) {
      out->push_back(static_cast<char>(cp));
    } else if (cp < 0x800) {
      out->push_back(static_cast<char>(0xC0 | (cp >> 6)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else if (cp < 0x10000) {
      out->push_back(static_cast<char>(0xE0 | (cp >> 12)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else {
      out->push_back(static_cast<char>(0xF0 | (cp >> 18)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    }
  }

  bool Hex4(std::uint32_t* cp) {
    if (s_.size() - p_ < 4) return false;
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      char c = s_[p_++];
      v <<= 4;
      if (IsDigit(c)) {
        v |= static_cast<std::uint32_t>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        v |= static_cast<std::uint32_t>(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        v |= static_cast<std::uint32_t>(c - 'A' + 10);
      } else {
        return false;
      }
    }
    *cp = v;
    return true;
  }

  bool String(std::string* out) {
    char quote = s_[p_++];
    while (p_ < s_.size()) {
      char c = s_[p_++];
      if (c == quote) return true;
      if (c != '\\') {
        out->push_back(c);
        continue;
      }
      if (p_ >= s_.size()) return false;
      char esc = s_[p_++];
      switch (esc) {
        case 'n':
          out->push_back('\n');
          break;
        case 't':
          out->push_back('\t');
          break;
        case 'r':
          out->push_back('\r');
          break;
        case 'b':
          out->push_back('\b');
          break;
        case 'f':
          out->push_back('\f');
          break;
        case 'u': {
          std::uint32_t cp = 0;
          if (!Hex4(&cp)) return false;
          if (cp >= 0xD800 && cp < 0xDC00 && s_.substr(p_, 2) == "\\u") {
            p_ += 2;
            std::uint32_t low = 0;
            if (!Hex4(&low) || low < 0xDC00 || low >= 0xE000) return false;
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          AppendUtf8(cp, out);
          break;
        }
        default:
          out->push_back(esc);
          break;  // \" \' \\ \/
      }
    }
    return false;
  }

  std::string_view s_;
  std::size_t p_ = 0;
  std::vector<std::string> strings_;
  std::vector<std::string> numbers_;
};

// `"banana", "plate"` starts and ends with a quote but is two strings: inside one quoted
// string a straight quote may appear only as an apostrophe ("the mug's left").
bool EnclosedByOneQuotePair(std::string_view inner, std::string_view quote) {
  if (quote != "\"" && quote != "'") return true;
  for (std::size_t i = 0; i < inner.size(); ++i) {
    if (inner[i] != quote[0]) continue;
    bool apostrophe = quote == "'" && i > 0 && i + 1 < inner.size() && IsAlpha(inner[i - 1]) &&
                      IsAlpha(inner[i + 1]);
    if (!apostrophe) return false;
  }
  return true;
}

// Removes one layer of matching quotes, back-tick runs or emphasis stars around `s`.
bool StripQuotePair(std::string_view* s) {
  static constexpr std::pair<std::string_view, std::string_view> kPairs[] = {
      {"\xE2\x80\x9C", "\xE2\x80\x9D"},  // “ ”
      {"\xE2\x80\x98", "\xE2\x80\x99"},  // ‘ ’
      {"\"", "\""},
      {"'", "'"},
  };
  for (const auto& [open, close] : kPairs) {
    if (s->size() >= open.size() + close.size() && s->substr(0, open.size()) == open &&
        s->substr(s->size() - close.size()) == close) {
      std::string_view inner = s->substr(open.size(), s->size() - open.size() - close.size());
      if (!EnclosedByOneQuotePair(inner, open)) return false;
      *s = inner;
      return true;
    }
  }
  for (char mark : {'`', '*'}) {
    std::size_t lead = 0;
    while (lead < s->size() && (*s)[lead] == mark) ++lead;
    std::size_t trail = 0;
    while (trail < s->size() - lead && (*s)[s->size() - 1 - trail] == mark) ++trail;
    std::size_t n = lead < trail ? lead : trail;
    if (n > 0) {
      *s = s->substr(n, s->size() - 2 * n);
      return true;
    }
  }
  return false;
}

std::string CleanInput(std::string_view value) {
  std::string s(StripFence(value));
  for (int round = 0; round < 8; ++round) {
    std::string_view v = Trim(s);
    while (!v.empty() && v.back() == '.') v = Trim(v.substr(0, v.size() - 1));
    StripQuotePair(&v);
    v = Trim(v);
    std::string next(v);
    // JSON of the constraint language stays as it is ("[{\"relation\": \"at\", ...}]").
    const bool constraints = next.find("\"relation\"") != std::string::npos ||
                             next.find("\"constraints\"") != std::string::npos;
    if (!next.empty() && (next.front() == '{' || next.front() == '[') && !constraints) {
      if (std::optional<std::string> leaf = JsonLeaves(next).Single()) next = *leaf;
    }
    if (next == s) break;
    s = std::move(next);
  }
  return s;
}

// The inside of `tool(...)`: a Python keyword argument `key="value"` gives its value.
std::string CleanCallArgument(std::string_view inner) {
  inner = Trim(inner);
  std::size_t p = 0;
  if (p < inner.size() && (IsAlpha(inner[p]) || inner[p] == '_')) {
    while (p < inner.size() && IsWordChar(inner[p])) ++p;
    std::size_t q = p;
    while (q < inner.size() && IsBlank(inner[q])) ++q;
    if (q < inner.size() && inner[q] == '=' && (q + 1 >= inner.size() || inner[q + 1] != '=')) {
      inner = inner.substr(q + 1);
    }
  }
  return CleanInput(inner);
}

struct ToolCall {
  std::string tool;
  std::optional<std::string> input;  // from a call form in the Action line
};

std::string_view StripActionDecoration(std::string_view t) {
  for (int round = 0; round < 8; ++round) {
    std::string_view before = t;
    t = Trim(t);
    StripQuotePair(&t);
    t = Trim(t);
    while (!t.empty() && (t.back() == '.' || t.back() == ',' || t.back() == ';' ||
                          t.back() == ':' || t.back() == '*')) {
      t = Trim(t.substr(0, t.size() - 1));
    }
    if (t == before) break;
  }
  return t;
}

ToolCall ParseActionValue(std::string_view value) {
  std::string_view line;
  for (std::string_view candidate : Lines(value)) {
    if (!Trim(candidate).empty() && !IsFenceLine(candidate)) {
      line = candidate;
      break;
    }
  }
  std::string_view t = StripActionDecoration(line);
  std::size_t n = 0;
  if (n < t.size() && (IsAlpha(t[n]) || t[n] == '_')) {
    while (n < t.size() && (IsWordChar(t[n]) || t[n] == '-')) ++n;
  }
  if (n == 0) return {std::string(t), std::nullopt};
  std::string tool(t.substr(0, n));
  std::string_view rest = Trim(t.substr(n));
  if (rest.empty()) return {tool, std::nullopt};
  char open = rest.front();
  char close = rest.back();
  if ((open == '(' && close == ')') || (open == '[' && close == ']')) {
    return {tool, CleanCallArgument(rest.substr(1, rest.size() - 2))};
  }
  if (open == ':') return {tool, CleanInput(rest.substr(1))};
  if (open == '"' || open == '\'' || open == '`' || open == '{' ||
      rest.substr(0, 3) == "\xE2\x80\x9C") {
    return {tool, CleanInput(rest)};
  }
  if (tool.find('_') != std::string::npos && IsBlank(t[n])) return {tool, CleanInput(rest)};
  return {std::string(t), std::nullopt};
}

bool IsPlaceholderTool(std::string_view tool) {
  std::string lower;
  for (char c : tool) lower.push_back(ToLower(c));
  return lower == "none" || lower == "n/a" || lower == "na" || lower == "null" || lower == "-";
}

}  // namespace

ReActReply ParseReActReply(std::string_view text) {
  const std::string s = Normalize(text);
  const std::string_view sv = s;
  Scan scan = ScanLabels(sv);
  const std::vector<LabelHit>& hits = scan.hits;
  auto value_of = [&](std::size_t i) {
    std::size_t e = i + 1 < hits.size() ? hits[i + 1].begin : scan.cut;
    return sv.substr(hits[i].end, e - hits[i].end);
  };

  ReActReply reply;
  reply.truncated_observation = scan.truncated_observation;

  std::size_t chosen = hits.size();  // the Action or Final Answer label that decides the reply
  bool empty_action_without_input = false;
  for (std::size_t i = 0; i < hits.size() && !reply.action; ++i) {
    if (hits[i].label != Label::kAction) continue;
    std::optional<std::size_t> input_label;
    for (std::size_t j = i + 1; j < hits.size() && hits[j].label != Label::kAction; ++j) {
      if (hits[j].label == Label::kActionInput) {
        input_label = j;
        break;
      }
    }
    ToolCall call = ParseActionValue(value_of(i));
    if (call.tool.empty()) {
      if (!input_label) empty_action_without_input = true;
      continue;
    }
    if (IsPlaceholderTool(call.tool)) continue;
    reply.action = std::move(call.tool);
    if (input_label) reply.action_input = CleanInput(value_of(*input_label));
    if (reply.action_input.empty() && call.input) reply.action_input = std::move(*call.input);
    chosen = i;
  }
  if (!reply.action) {
    for (std::size_t i = 0; i < hits.size(); ++i) {
      if (hits[i].label == Label::kFinalAnswer) {
        reply.final_answer = std::string(TrimUnbalancedFence(value_of(i)));
        chosen = i;
        break;
      }
    }
  }

  std::string_view preamble = sv.substr(0, hits.empty() ? scan.cut : hits.front().begin);
  std::vector<std::string_view> thoughts = {TrimUnbalancedFence(preamble)};
  for (std::size_t i = 0; i < chosen && i < hits.size(); ++i) {
    if (hits[i].label == Label::kThought) thoughts.push_back(TrimUnbalancedFence(value_of(i)));
  }
  for (std::string_view thought : thoughts) {
    if (thought.empty()) continue;
    if (!reply.thought.empty()) reply.thought.push_back('\n');
    reply.thought.append(thought);
  }

  if (!reply.action && !reply.final_answer) {
    reply.format_error = empty_action_without_input ? std::string(kMissingActionInputObservation)
                                                    : std::string(kMissingActionObservation);
  }
  return reply;
}

std::string UnknownToolObservation(std::string_view action, const std::vector<std::string>& tools) {
  std::string out = "`";
  out.append(action);
  out.append("` is not a valid tool, try one of [");
  for (std::size_t i = 0; i < tools.size(); ++i) {
    if (i > 0) out.append(", ");
    out.append(tools[i]);
  }
  out.append("].");
  return out;
}

}  // namespace placewise::agent
