#include <placewise/language/location.h>
#include "language/location_ast.h"
#include "language/reading_scope.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <placewise/language/text.h>
#include <placewise/scene/limits.h>
#include <placewise/scene/names.h>

// How the grammar reads a phrase.
//
// The text becomes tokens (lower-case words and punctuation). A phrase is a sequence of clauses,
// each a relation form ("to the left of", "on", "between", "in the front left corner") with its
// reference noun phrase, a distance ("10 cm to the left of", "within 20 cm of"), a viewpoint
// ("from my side", "relative to the plate") or a distance on its own ("by 10 cm"). Clauses may be
// joined by "and" or punctuation or simply follow each other.
//
// Where a noun phrase ends is not known in advance: "near the apple on the left" is one clause
// (the resolver reads "the apple on the left" as a selector) while "left of the plate near the
// apple" is two. So the parser backtracks: a reference may end at any later point where another
// clause could start, longer spans first, and scene::ResolveReference decides which spans name
// objects. When no reading works, the error reported is the one that got furthest into the text.
namespace placewise::language {
namespace {

using constraints::Constraint;
using constraints::Frame;
using constraints::Limits;
using constraints::Region;
using constraints::Relation;
using constraints::Thresholds;
using internal::Bound;
using internal::CheckClause;
using internal::Clause;
using internal::LowerLocation;
using internal::LoweringContext;
using internal::Prep;
using internal::Quantity;
using internal::Target;
using internal::TakesDistance;
using internal::Viewpoint;
using WordSet = std::set<std::string, std::less<>>;

// How far a limit is set beyond a distance that was said ("10 cm to the left" still holds at 14).
constexpr double kDistanceSlack = 0.05;
// Noun phrases that name a viewpoint's owner are short ("the robot's", "the red plate's").
constexpr std::size_t kMaxOwnerWords = 5;
// No reference is longer ("the apple and the orange and the big red bowl on the left" is 13);
// the bound keeps long texts linear.
constexpr std::size_t kMaxReferenceWords = 24;

// Words that join clauses.
const WordSet kJoinWords = {"and", "but", "also", "then", "plus", "so"};
// Words before a location that say nothing about it: "please put it", "can you place the mug".
const WordSet kFillerWords = {
    "please", "kindly", "now",   "then",   "ok",    "okay",  "so",      "and",    "hey",     "can",
    "could",  "would",  "will",  "you",    "i",     "i'd",   "i'll",    "we",     "let's",   "let",
    "want",   "wanna",  "like",  "need",   "needs", "put",   "place",   "set",    "move",    "drop",
    "leave",  "lay",    "stand", "pop",    "stick", "bring", "carry",   "it",     "them",    "this",
    "that",   "should", "must",  "go",     "goes",  "be",    "belongs", "belong", "has",     "have",
    "is",     "are",    "down",  "thanks", "thank", "also",  "but",     "plus",   "position"};
// Fillers that may also end a noun phrase ("next to the plate please").
const WordSet kClosingWords = {"please", "kindly", "thanks", "thank"};

const WordSet kTableArticles = {"the", "a",  "an",   "this",  "that",
                                "our", "my", "your", "whole", "entire"};
const WordSet kTableNames = {"table",           "tabletop",
                             "table top",       "table surface",
                             "surface",         "desk",
                             "workspace",       "work surface",
                             "table's surface", "surface of the table",
                             "top of the table"};
const WordSet kUserWords = {"me", "myself", "us", "user", "person", "human", "speaker"};
const WordSet kRobotWords = {"you", "yourself", "robot", "robot arm", "arm"};

// A sequence of words with alternatives and optional words: "to|on the? left hand? side? of".
class Pattern {
 public:
  explicit Pattern(std::string_view spec) {
    std::size_t i = 0;
    while (i < spec.size()) {
      std::size_t j = spec.find(' ', i);
      if (j == std::string_view::npos) j = spec.size();
      if (j > i) {
        std::string element(spec.substr(i, j - i));
        Element e;
        if (element.back() == '?') {
          e.optional = true;
          element.pop_back();
        }
        std::size_t start = 0;
        while (start <= element.size()) {
          std::size_t bar = element.find('|', start);
          if (bar == std::string::npos) bar = element.size();
          e.words.push_back(element.substr(start, bar - start));
          start = bar + 1;
        }
        elements_.push_back(std::move(e));
      }
      i = j + 1;
    }
  }

  // The words a match can start with (every word of the leading optional elements and of the
  // first required one).
  std::vector<std::string> FirstWords() const {
    std::vector<std::string> out;
    for (const Element& e : elements_) {
      out.insert(out.end(), e.words.begin(), e.words.end());
      if (!e.optional) break;
    }
    return out;
  }

  // The end of the longest match starting at `pos`; a match covers at least one token.
  std::optional<std::size_t> Match(const std::vector<Token>& tokens, std::size_t pos) const {
    std::optional<std::size_t> best;
    Extend(tokens, 0, pos, best);
    if (best && *best == pos) return std::nullopt;
    return best;
  }

 private:
  struct Element {
    std::vector<std::string> words;
    bool optional = false;
  };

  void Extend(const std::vector<Token>& tokens, std::size_t element, std::size_t pos,
              std::optional<std::size_t>& best) const {
    if (element == elements_.size()) {
      if (!best || pos > *best) best = pos;
      return;
    }
    const Element& e = elements_[element];
    if (pos < tokens.size() && !tokens[pos].separator &&
        std::find(e.words.begin(), e.words.end(), tokens[pos].text) != e.words.end()) {
      Extend(tokens, element + 1, pos + 1, best);
    }
    if (e.optional) Extend(tokens, element + 1, pos, best);
  }

  std::vector<Element> elements_;
};

// The patterns of a list that can match at a token, in the list's order: a match covers at least
// its first token, which is then one of the pattern's first words, so no other pattern can. A
// parse asks at every token of every phrase it tries, so this is one hash look-up instead of a
// comparison with every pattern's words.
class PatternIndex {
 public:
  template <typename Items, typename PatternOf>
  PatternIndex(const Items& items, PatternOf pattern_of) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      for (const std::string& w : pattern_of(items[i]).FirstWords()) {
        std::vector<std::size_t>& list = by_word_[w];
        if (list.empty() || list.back() != i) list.push_back(i);
      }
    }
  }

  const std::vector<std::size_t>& At(const std::vector<Token>& tokens, std::size_t pos) const {
    static const std::vector<std::size_t> kNone;
    if (pos >= tokens.size() || tokens[pos].separator) return kNone;
    const auto it = by_word_.find(tokens[pos].text);
    return it == by_word_.end() ? kNone : it->second;
  }

 private:
  std::unordered_map<std::string, std::vector<std::size_t>> by_word_;
};

const Pattern& Itself(const Pattern& p) { return p; }
template <typename T>
const Pattern& First(const std::pair<Pattern, T>& p) {
  return p.first;
}

// kIts: the reference is "it", said in the form ("to its left", "on its right side").
enum class RefMode { kNone, kOptional, kRequired, kIts };

struct RelationForm {
  Pattern pattern;
  Prep prep;
  RefMode mode;
  std::optional<Frame> owner;  // "on my left": the viewpoint is part of the words
};

const std::vector<RelationForm>& RelationForms() {
  static const std::vector<RelationForm> forms = [] {
    std::vector<RelationForm> out;
    auto add = [&](const std::string& spec, Prep prep, RefMode mode,
                   std::optional<Frame> owner = std::nullopt) {
      out.push_back({Pattern(spec), prep, mode, owner});
    };
    const std::string to = "to|on|at|in|toward|towards";
    const std::string part = "side|part|half|end|edge|area";
    const std::vector<std::pair<std::string, Frame>> owners = {
        {"my|our", Frame::kUser},
        {"your", Frame::kRobot},
        {"the? robot's", Frame::kRobot},
        {"the? user's|person's", Frame::kUser}};
    using M = RefMode;
    for (const auto& [word, prep] :
         {std::pair{"left", Prep::kLeft}, std::pair{"right", Prep::kRight}}) {
      const std::string w(word);
      add(to + " the? far|very|extreme? " + w + " hand? " + part + "? of", prep, M::kRequired);
      add(w + " hand? side? of", prep, M::kRequired);
      // The seed paper's non-native forms: "right to the banana", "left to the red object".
      add(w + " to", prep, M::kRequired);
      // "to its left", "on its right-hand side": of what "it" is.
      add(to + " its far|very? " + w + " hand? " + part + "?", prep, M::kIts);
      add(to + " the? far|very|extreme? " + w + " hand? " + part + "?", prep, M::kNone);
      for (const auto& [owner, frame] : owners) {
        add(to + " " + owner + " far|very? " + w + " hand? " + part + "? of", prep, M::kRequired,
            frame);
        add(to + " " + owner + " far|very? " + w + " hand? " + part + "?", prep, M::kNone, frame);
      }
    }
    const std::string at = "in|at|to|on|toward|towards";
    add("in front of", Prep::kFront, M::kRequired);
    add(at + " the front " + part + "? of", Prep::kFront, M::kRequired);
    // The near and the far end are the speaker's: the near end is the user's side.
    add(at + " the near side|end|edge of", Prep::kFront, M::kRequired, Frame::kUser);
    add("in front", Prep::kFront, M::kNone);
    add(at + " the front " + part + "?", Prep::kFront, M::kNone);
    for (const auto& [owner, frame] : owners) {
      add("on|at|to|toward|towards " + owner + " side|end of", Prep::kFront, M::kRequired, frame);
      add("on|at|to|toward|towards " + owner + " side|end", Prep::kFront, M::kNone, frame);
    }
    add("behind", Prep::kBack, M::kOptional);
    add("beyond", Prep::kBack, M::kRequired);
    add("in back of", Prep::kBack, M::kRequired);
    add(at + " the back|rear " + part + "? of", Prep::kBack, M::kRequired);
    add(at + " the far side|end|edge of", Prep::kBack, M::kRequired, Frame::kUser);
    add("in back", Prep::kBack, M::kNone);
    add(at + " the back|rear " + part + "?", Prep::kBack, M::kNone);
    add(at + " the far side|end|edge", Prep::kBack, M::kNone, Frame::kUser);
    add(at + " the near side|end|edge", Prep::kFront, M::kNone, Frame::kUser);

    for (const char* spec :
         {"next to", "beside", "besides", "by", "alongside", "alongside of", "adjacent to",
          "by|at|to|on the side of", "at|by|on side of", "against", "up against",
          "side by side with", "touching", "in contact with", "so it touches",
          "so that it touches"}) {
      add(spec, Prep::kNextTo, M::kRequired);
    }
    for (const char* spec :
         {"near", "near to", "nearer", "nearer to", "nearby", "nearby to", "close to", "closer to",
          "close by", "not far from", "not too far from", "not far away from", "around",
          "in the vicinity|neighbourhood|neighborhood|proximity of", "among", "amongst"}) {
      add(spec, Prep::kNear, M::kRequired);
    }
    for (const char* spec :
         {"far from", "far away from", "far off from", "as far from", "as far away from",
          "farther|further from",
          "farther|further away from", "away from", "a long way from", "a good distance from",
          "distant from", "at a distance from", "not near", "not near to", "not close to",
          "nowhere near", "well clear of", "clear of"}) {
      add(spec, Prep::kFar, M::kRequired);
    }
    for (const char* spec :
         {"on", "onto", "on to", "upon", "on top of", "onto the top of", "on the top of",
          "to the top of", "atop", "atop of", "up on", "up onto",
          "on top", "on the top"}) {  // "on top the coffee can": a non-native form
      add(spec, Prep::kOn, M::kRequired);
    }
    // "the banana to the plate", "move it over to the bowl": onto a support, into a container,
    // beside anything else.
    for (const char* spec : {"to", "over to", "across to", "back to", "up to", "down to"}) {
      add(spec, Prep::kTo, M::kRequired);
    }
    for (const char* spec : {"in", "into", "in to", "inside", "inside of", "within",
                             "in the inside of", "into the inside of", "in the interior of"}) {
      add(spec, Prep::kIn, M::kRequired);
    }
    for (const char* spec :
         {"between", "in between", "halfway between", "midway between", "in the middle between",
          "in the space between", "in the gap between", "betwixt"}) {
      add(spec, Prep::kBetween, M::kRequired);
    }
    const std::string middle =
        "in|at|to|into|toward|towards the? very|exact|dead? middle|centre|center|central "
        "part|area|region|spot?";
    add(middle + " of", Prep::kMiddle, M::kRequired);
    add("middle|centre|center of", Prep::kMiddle, M::kRequired);
    add(middle, Prep::kMiddle, M::kNone);
    add("centrally|centered|centred", Prep::kMiddle, M::kNone);
    for (const char* spec : {"anywhere", "somewhere", "wherever", "anyplace", "someplace",
                             "any place", "some place"}) {
      add(spec, Prep::kAnywhere, M::kNone);
    }
    const std::string free_spot = "free|empty|clear|open|available|vacant";
    add("in|on|at|into|to a|an|any|some " + free_spot +
            " spot|space|place|area|position|location|slot",
        Prep::kAnywhere, M::kNone);
    return out;
  }();
  return forms;
}

// The forms that can start with a word: a parse tries only those at each token.
const std::vector<const RelationForm*>& FormsStartingWith(const std::string& word) {
  static const std::map<std::string, std::vector<const RelationForm*>, std::less<>> index = [] {
    std::map<std::string, std::vector<const RelationForm*>, std::less<>> out;
    for (const RelationForm& form : RelationForms()) {
      for (const std::string& w : form.pattern.FirstWords()) {
        std::vector<const RelationForm*>& list = out[w];
        if (list.empty() || list.back() != &form) list.push_back(&form);
      }
    }
    return out;
  }();
  static const std::vector<const RelationForm*> kNone;
  const auto it = index.find(word);
  return it == index.end() ? kNone : it->second;
}

// Words that change nothing here: "right next to", "a bit to the left of", "directly behind".
const std::vector<Pattern>& Modifiers() {
  static const std::vector<Pattern> patterns = [] {
    std::vector<Pattern> out;
    for (const char* spec : {"right",         "directly",    "just",          "slightly",
                             "somewhat",      "immediately", "straight",      "exactly",
                             "precisely",     "roughly",     "approximately", "about",
                             "close",         "closely",     "far",           "well",
                             "way",           "further",     "farther",       "down",
                             "over",          "neatly",      "carefully",     "gently",
                             "safely",        "nicely",      "even",          "more",
                             "very",          "quite",       "really",        "a bit|tad|touch",
                             "a little bit?", "just a bit",  "kind|sort of",  "more or less",
                             "all the way"}) {
      out.emplace_back(spec);
    }
    return out;
  }();
  return patterns;
}

// Gaps said without a number: "almost touching", "right up against".
const std::vector<std::pair<Pattern, double>>& TouchingPhrases() {
  static const std::vector<std::pair<Pattern, double>> phrases = [] {
    std::vector<std::pair<Pattern, double>> out;
    out.emplace_back(Pattern("almost|nearly|practically|virtually touching"), 0.03);
    out.emplace_back(Pattern("close to touching"), 0.03);
    out.emplace_back(Pattern("just|barely touching"), 0.015);
    out.emplace_back(Pattern("touching"), 0.01);
    out.emplace_back(Pattern("right|snug up against"), 0.02);
    out.emplace_back(Pattern("flush against|with"), 0.01);
    out.emplace_back(Pattern("with no|little gap"), 0.015);
    out.emplace_back(Pattern("with hardly|barely any gap"), 0.02);
    return out;
  }();
  return phrases;
}

const std::vector<std::pair<Pattern, Bound>>& Qualifiers() {
  static const std::vector<std::pair<Pattern, Bound>> qualifiers = [] {
    std::vector<std::pair<Pattern, Bound>> out;
    for (const char* spec : {"within", "at most", "no|not more than", "less than", "under", "up to",
                             "no|not further|farther than", "closer than", "at|a maximum of", "max",
                             "maximum", "at maximum"}) {
      out.emplace_back(Pattern(spec), Bound::kAtMost);
    }
    for (const char* spec :
         {"at least", "more than", "no|not less than", "over", "further|farther than",
          "at|a minimum of", "minimum", "min", "at minimum", "no|not closer than"}) {
      out.emplace_back(Pattern(spec), Bound::kAtLeast);
    }
    for (const char* spec :
         {"about", "around", "roughly", "approximately", "approx", "exactly", "precisely", "some",
          "circa", "ca", "by", "at", "just", "at|with a distance of", "a distance of",
          "with|leaving a gap|spacing of", "a gap of", "spaced"}) {
      out.emplace_back(Pattern(spec), Bound::kExact);
    }
    return out;
  }();
  return qualifiers;
}

std::string Quoted(const std::string& text) { return "\"" + text + "\""; }

class PhraseParser {
 public:
  PhraseParser(std::string_view text, const scene::Scene& scene, std::string_view object,
               const PhraseOptions& options)
      : text_(text),
        scene_(scene),
        object_(object),
        lexicon_(options.lexicon ? *options.lexicon : Lexicon::Builtin()),
        catalog_(lexicon_.catalog()),
        resolve_(options.resolve),
        lookups_(options.lookups),
        tokens_(Tokenize(text)),
        starts_clause_(tokens_.size(), -1) {
    if (const scene::Object* found = scene.Find(object)) {
      placed_ = found;
    } else if (scene.held && scene.held->id == object) {
      placed_ = &*scene.held;
    } else if (catalog_.Find(object)) {
      placed_ = &made_.emplace(scene::MakeObject(std::string(object), object, catalog_));
    }
  }

  // Whether the text can begin a location: the first clause's start (after fillers) is one a
  // clause alternative could take. A superset of what Parse reads, at a fraction of its cost.
  bool MayStart() {
    const std::size_t p = SkipFillers(0);
    if (p >= tokens_.size()) return false;
    if (Is(p, {"not", "never"}) || lexicon_.Exceptions().LongestAt(tokens_, p)) return true;
    for (std::size_t s : ModifierStarts(p)) {
      if (AnyFormAt(s) || ParseQuantity(s).has_value() || MatchCompoundRegion(s).has_value() ||
          !Viewpoints(s, true).empty()) {
        return true;
      }
    }
    return false;
  }

  // The end of the longest viewpoint at the first token, 0 for none.
  std::size_t LeadingViewpoint() {
    std::size_t end = 0;
    for (const auto& [vp, e] : Viewpoints(0, true)) end = std::max(end, e);
    return end;
  }

  // The place; or, when the words read as no location at all, the PhraseError that says so:
  // thrown, or into `unread` when there is one (every other error is thrown).
  ConstraintSet Parse(std::optional<PhraseError>* unread = nullptr) {
    if (std::string problem = TokenLimitProblem(tokens_, "the location"); !problem.empty())
      throw PhraseError(problem);
    const std::size_t n = tokens_.size();
    if (std::none_of(tokens_.begin(), tokens_.end(), [](const Token& t) { return !t.separator; })) {
      throw PhraseError("the location is empty — try a location such as " + Quoted(Example()));
    }
    bool down = false;
    const std::size_t start = SkipFillers(0, &down);
    std::optional<std::vector<Clause>> clauses;
    if (start >= n) {
      if (down) clauses = std::vector<Clause>{AnywhereClause()};  // "put it down"
    } else {
      // "the mug to the left of the plate", said while placing the mug.
      if (placed_) {
        std::size_t limit = start;
        while (limit < HardEnd(start) && limit < start + kMaxReferenceWords && !AnyFormAt(limit))
          ++limit;
        for (std::size_t end = limit; end > start; --end) {
          if (!NamesPlacedObject(start, end)) continue;
          const std::size_t after = SkipFillers(end, &down);
          if (after >= n) {
            if (!down) {
              throw PhraseError(Quoted(std::string(text_)) +
                                " names the object but not where to put it — try " +
                                Quoted(Example()));
            }
            clauses = std::vector<Clause>{AnywhereClause()};
            break;
          }
          clauses = Rest(after);
          const bool locates =
              clauses && std::any_of(clauses->begin(), clauses->end(), [](const Clause& c) {
                return c.kind != Clause::Kind::kDistance && c.kind != Clause::Kind::kViewpoint;
              });
          if (locates) break;
          clauses.reset();
        }
      }
      if (!clauses) clauses = Rest(start);
    }
    if (!clauses) {
      if (!best_not_understood_ && best_error_) std::rethrow_exception(best_error_);
      PhraseError error = best_not_understood_
                              ? CouldNotUnderstand(best_position_)
                              : PhraseError("no location in " + Quoted(std::string(text_)) +
                                            " — try a location such as " + Quoted(Example()));
      if (!unread) throw error;
      unread->emplace(std::move(error));
      return {};
    }
    return LowerLocation(*clauses, Context());
  }

 private:
  struct Alternative {
    Clause clause;
    std::size_t next = 0;
  };

  const std::string& Word(std::size_t i) const {
    static const std::string kNone;
    return i < tokens_.size() && !tokens_[i].separator ? tokens_[i].text : kNone;
  }

  bool Is(std::size_t i, std::initializer_list<std::string_view> words) const {
    const std::string& w = Word(i);
    return !w.empty() && std::find(words.begin(), words.end(), w) != words.end();
  }

  bool In(std::size_t i, const WordSet& words) const {
    const std::string& w = Word(i);
    return !w.empty() && words.count(w) > 0;
  }

  // The text as written from token `b` up to token `e`.
  std::string Quote(std::size_t b, std::size_t e) const {
    if (b >= e || b >= tokens_.size()) return "";
    e = std::min(e, tokens_.size());
    return std::string(text_.substr(tokens_[b].begin, tokens_[e - 1].end - tokens_[b].begin));
  }

  std::string Example() const {
    for (const scene::Object& o : scene_.objects) {
      if (o.id == object_) continue;
      return "to the left of " + (o.is_custom() ? o.id : "the " + o.name);
    }
    return "in the middle of the table";
  }

  // Remembers the failure that got furthest into the text: the one worth reporting.
  void Fail(std::size_t position, std::exception_ptr error) {
    if (!failed_ || position >= best_position_) {
      failed_ = true;
      best_position_ = position;
      best_error_ = std::move(error);
      best_not_understood_ = false;
    }
  }

  // Fail with CouldNotUnderstand(position), written only if it is the error the parse ends with.
  void FailNotUnderstood(std::size_t position) {
    if (!failed_ || position >= best_position_) {
      failed_ = true;
      best_position_ = position;
      best_error_ = nullptr;
      best_not_understood_ = true;
    }
  }

  std::size_t HardEnd(std::size_t pos) const {
    while (pos < tokens_.size() && !tokens_[pos].separator) ++pos;
    return pos;
  }

  // "anywhere but on the plate": "but" after "anywhere" is an exception, not a join.
  bool ExceptionBut(std::size_t p) const {
    if (!Is(p, {"but"})) return false;
    std::size_t before = p;
    while (before > 0 && tokens_[before - 1].separator) --before;
    return before > 0 && Is(before - 1, {"anywhere", "everywhere", "somewhere", "wherever"});
  }

  std::size_t SkipFillers(std::size_t p, bool* down = nullptr) const {
    while (p < tokens_.size()) {
      if (ExceptionBut(p)) break;
      // "it has to go on ...", "put it back on the plate".
      const bool skipped =
          tokens_[p].separator || In(p, kJoinWords) ||
          (Is(p, {"to"}) && Is(p + 1, {"go", "be", "put", "place", "sit", "stand"})) ||
          (Is(p, {"back"}) && !Is(p + 1, {"of"}) && AnyFormAt(p + 1));
      if (skipped) {
        ++p;
      } else if (In(p, kFillerWords) &&
                 // "the red can next to the pitcher": a can, unless someone is asked.
                 !(Is(p, {"can"}) && !Is(p + 1, {"you", "i", "we", "someone", "somebody"}))) {
        if (down && Is(p, {"down"})) *down = true;
        ++p;
      } else {
        break;
      }
    }
    return p;
  }

  std::vector<std::size_t> ModifierStarts(std::size_t p) const {
    std::vector<std::size_t> starts = {p};
    std::size_t q = p;
    while (q < tokens_.size()) {
      std::optional<std::size_t> best;
      static const PatternIndex index(Modifiers(), Itself);
      for (std::size_t k : index.At(tokens_, q)) {
        const auto end = Modifiers()[k].Match(tokens_, q);
        if (end && (!best || *end > *best)) best = end;
      }
      if (!best) break;
      q = *best;
      starts.push_back(q);
    }
    return starts;
  }

  bool AnyFormAt(std::size_t s) const {
    if (s >= tokens_.size() || tokens_[s].separator) return false;
    for (const RelationForm* form : FormsStartingWith(tokens_[s].text)) {
      if (form->pattern.Match(tokens_, s)) return true;
    }
    return false;
  }

  bool LongFormAt(std::size_t s) const {
    if (s >= tokens_.size() || tokens_[s].separator) return false;
    for (const RelationForm* form : FormsStartingWith(tokens_[s].text)) {
      const auto end = form->pattern.Match(tokens_, s);
      if (end && *end >= s + 2) return true;
    }
    return false;
  }

  // Where a noun phrase may end: a place where something else could begin.
  bool IsSoftBoundary(std::size_t q) {
    if (q >= tokens_.size() || tokens_[q].separator) return true;
    return In(q, kJoinWords) || In(q, kClosingWords) || StartsClause(q);
  }

  // A relation, distance, region or viewpoint could start here (after modifiers).
  bool StartsClause(std::size_t q) {
    if (q >= tokens_.size() || tokens_[q].separator) return false;
    if (starts_clause_[q] >= 0) return starts_clause_[q] == 1;
    bool starts = false;
    for (std::size_t s : ModifierStarts(q)) {
      starts = AnyFormAt(s) || ParseQuantity(s).has_value() || MatchCompoundRegion(s).has_value() ||
               !Viewpoints(s, false).empty();
      if (starts) break;
    }
    starts_clause_[q] = starts ? 1 : 0;
    return starts;
  }

  // Candidate ends of a noun phrase starting at `start`, longest first.
  std::vector<std::size_t> SlotEnds(std::size_t start) {
    const std::size_t hard = HardEnd(start);
    std::vector<std::size_t> ends;
    if (start >= hard) return ends;
    if (hard - start <= kMaxReferenceWords) ends.push_back(hard);
    for (std::size_t q = std::min(hard, start + kMaxReferenceWords + 1) - 1; q > start; --q) {
      if (IsSoftBoundary(q)) ends.push_back(q);
    }
    return ends;
  }

  std::optional<std::pair<double, std::size_t>> ParseNumber(std::size_t i) const {
    const std::string& w = Word(i);
    if (w.empty()) return std::nullopt;
    if (IsNumber(w)) return std::pair{std::strtod(w.c_str(), nullptr), i + 1};
    if (w == "a" || w == "an") return std::pair{1.0, i + 1};
    if (w == "half") return std::pair{0.5, Is(i + 1, {"a", "an"}) ? i + 2 : i + 1};
    if (const auto number = NumberWord(w)) {
      const auto ones = NumberWord(Word(i + 1));
      if (*number >= 20 && *number % 10 == 0 && *number < 100 && ones && *ones > 0 && *ones < 10) {
        return std::pair{static_cast<double>(*number + *ones), i + 2};  // "twenty five"
      }
      return std::pair{static_cast<double>(*number), i + 1};
    }
    return std::nullopt;
  }

  std::optional<Quantity> ParseQuantity(std::size_t s) const {
    Quantity q;
    q.begin = s;
    std::size_t i = s;
    static const PatternIndex qualifiers(Qualifiers(), First<Bound>);
    for (std::size_t k : qualifiers.At(tokens_, s)) {
      const auto& [pattern, bound] = Qualifiers()[k];
      const auto end = pattern.Match(tokens_, s);
      if (end && *end > i) {
        i = *end;
        q.bound = bound;
      }
    }
    if (i == s) {
      static const PatternIndex touching(TouchingPhrases(), First<double>);
      for (std::size_t k : touching.At(tokens_, s)) {
        const auto& [pattern, gap] = TouchingPhrases()[k];
        if (const auto end = pattern.Match(tokens_, s)) {
          q.bound = Bound::kAtMost;
          q.metres = gap;
          q.end = *end;
          return q;
        }
      }
    }
    const auto number = ParseNumber(i);
    if (!number) return std::nullopt;
    const std::size_t u = number->second;
    const std::string& unit = Word(u);
    // "10 in front of" is no distance in inches; "5 in to the left of" is.
    if (unit == "in" && LongFormAt(u)) return std::nullopt;
    const auto metres = UnitMetres(unit, number->first);
    if (!metres || !std::isfinite(*metres)) return std::nullopt;
    q.metres = *metres;
    q.end = u + 1;
    return q;
  }

  // "me", "you", "the table", or objects of the scene. Records a failure and returns nothing when
  // the words name nothing.
  std::optional<Target> ResolveSlot(std::size_t b, std::size_t e, bool allow_list,
                                    bool possessive = false) {
    if (b >= e) return std::nullopt;
    std::vector<std::string> words;
    for (std::size_t i = b; i < e; ++i) words.push_back(Word(i));
    std::string raw = Quote(b, e);
    if (possessive) {
      std::string& last = words.back();
      if (last.size() > 2 && last.compare(last.size() - 2, 2, "'s") == 0)
        last.resize(last.size() - 2);
      if (raw.size() > 2 && raw.compare(raw.size() - 2, 2, "'s") == 0) {
        raw.resize(raw.size() - 2);
      } else if (raw.size() > 4 && raw.compare(raw.size() - 4, 4, "\xE2\x80\x99s") == 0) {
        raw.resize(raw.size() - 4);
      }
    }
    Target target;
    target.phrase = Quote(b, e);
    auto joined = [&](std::size_t from, const WordSet& skip) {
      while (from < words.size() && skip.count(words[from])) ++from;
      std::string out;
      for (std::size_t i = from; i < words.size(); ++i) AppendWord(out, words[i]);
      return out;
    };
    const std::string table = joined(0, kTableArticles);
    if (kTableNames.count(table)) {
      target.kind = Target::Kind::kTable;
      return target;
    }
    const std::string person = joined(0, {"the"});
    if (kUserWords.count(person) || kRobotWords.count(person)) {
      target.kind = Target::Kind::kPerson;
      target.person = kUserWords.count(person) ? Frame::kUser : Frame::kRobot;
      return target;
    }
    // "the floor", "the sink": places that are not the table.
    if (lexicon_.OffTable().Contains(joined(0, kTableArticles))) {
      Fail(e, std::make_exception_ptr(OffTableError(
                  Quoted(target.phrase) + " is not on the table: I can only put things on it")));
      return std::nullopt;
    }
    // "the apple and the orange": one group.
    std::vector<std::pair<std::size_t, std::size_t>> conjuncts;
    std::size_t from = b;
    for (std::size_t i = b; i < e && allow_list; ++i) {
      if (Is(i, {"and"})) {
        conjuncts.emplace_back(from, i);
        from = i + 1;
      }
    }
    conjuncts.emplace_back(from, e);
    for (const auto& [cb, ce] : conjuncts) {
      if (cb >= ce) {
        Fail(ce,
             std::make_exception_ptr(PhraseError("\"" + target.phrase + "\" has an empty part")));
        return std::nullopt;
      }
      // "behind the banana and left of the plate" is two clauses, though the resolver would read
      // "left of the plate" as a plate.
      if (cb > b && StartsClause(cb)) return std::nullopt;
    }
    for (const auto& [cb, ce] : conjuncts) {
      std::string phrase = conjuncts.size() == 1 ? raw : Quote(cb, ce);
      // "the two apples": the count is checked, the resolver reads the rest.
      std::optional<int> count;
      std::size_t k = cb;
      while (k < ce && Is(k, {"the", "these", "those", "all", "both"})) ++k;
      if (k + 1 < ce) {
        const std::string& w = Word(k);
        std::optional<int> number = NumberWord(w);
        if (!number && IsNumber(w) && w.find('.') == std::string::npos)
          number = std::atoi(w.c_str());
        if (number && *number >= 2) {
          count = number;
          phrase = (k > cb ? Quote(cb, k) + " " : std::string()) + Quote(k + 1, ce);
        }
      }
      const auto [match, error] = ResolvePhrase(phrase);
      if (error) {
        Fail(cb, error);
        return std::nullopt;
      }
      if (match.ids.size() == 1) last_single_ = match.ids.front();
      if (count && static_cast<std::size_t>(*count) != match.ids.size()) {
        Fail(ce, std::make_exception_ptr(PhraseError(
                     Quoted(Quote(cb, ce)) + " names " + std::to_string(match.ids.size()) +
                     " object" + (match.ids.size() == 1 ? "" : "s") + " (" +
                     scene::JoinList(match.ids) + "), not " + std::to_string(*count))));
        return std::nullopt;
      }
      for (const std::string& id : match.ids) {
        if (std::find(target.ids.begin(), target.ids.end(), id) == target.ids.end())
          target.ids.push_back(id);
      }
    }
    return target;
  }

  // "it" as a form's own reference ("to its left"): what the command means by it, or the last
  // object this place named.
  std::optional<Target> ResolveIt(std::size_t at) {
    const auto [match, error] = ResolvePhrase("it");
    if (error) {
      Fail(at, error);
      return std::nullopt;
    }
    if (match.ids.size() != 1) return std::nullopt;
    Target target;
    target.phrase = "it";
    target.ids = match.ids;
    return target;
  }

  // What a reference phrase names, or the error resolving it: the command's resolver when there
  // is one, else "it" as the last object this place named ("away from the mug but not behind
  // it"), else the scene's names. Remembered per phrase, but for that "it", which changes as
  // the place is read.
  std::pair<ReferenceMatch, std::exception_ptr> ResolvePhrase(const std::string& phrase) {
    if (!resolve_ && !last_single_.empty() &&
        (phrase == "it" || phrase == "that" || phrase == "that one" || phrase == "this one")) {
      ReferenceMatch match;
      match.ids = {last_single_};
      match.phrase = phrase;
      return {match, nullptr};
    }
    auto cached = resolved_.find(phrase);
    if (cached == resolved_.end()) {
      std::pair<ReferenceMatch, std::exception_ptr> result;
      ResolveOptions options;
      options.exclude = {object_};
      options.lexicon = &lexicon_;
      OrError<ReferenceMatch> outcome =
          resolve_   ? resolve_(phrase, {object_})
          : lookups_ ? lookups_->LookUp(scene_, phrase, options)
                     : LookUpReference(scene_, phrase, options);
      if (auto* match = std::get_if<ReferenceMatch>(&outcome)) {
        result.first = std::move(*match);
      } else {
        result.second = std::make_exception_ptr(std::get<ReferenceError>(std::move(outcome)));
      }
      cached = resolved_.emplace(phrase, std::move(result)).first;
    }
    return cached->second;
  }

  // A noun phrase at the start that names the object being placed. The resolver alone would
  // accept "left of the fruits" for a fruit ("left" selects, "of" is an article), so the caller
  // ends the phrase before the first relation.
  bool NamesPlacedObject(std::size_t b, std::size_t e) {
    if (!alone_) {
      alone_.emplace();
      alone_->table = scene_.table;
      alone_->objects.push_back(*placed_);
    }
    ResolveOptions options;
    options.lexicon = &lexicon_;
    // The readings of a command try the same starts in many places: through the cache, tagged
    // as this object's own scene.
    auto names_it = [&](const OrError<ReferenceMatch>& outcome) {
      const auto* match = std::get_if<ReferenceMatch>(&outcome);
      return match && match->ids.size() == 1 && match->ids.front() == object_;
    };
    return lookups_ ? names_it(lookups_->LookUp(*alone_, Quote(b, e), options, "alone:" + object_))
                    : names_it(LookUpReference(*alone_, Quote(b, e), options));
  }

  Viewpoint ViewpointOf(const Target& target, const std::string& said) const {
    Viewpoint vp;
    vp.said = said;
    switch (target.kind) {
      case Target::Kind::kTable:
        vp.frame = Frame::kRobot;
        break;
      case Target::Kind::kPerson:
        vp.frame = target.person;
        break;
      case Target::Kind::kObjects:
        if (target.ids.size() != 1) {
          throw PhraseError(Quoted(said) + ": an object's frame needs one object, but " +
                            Quoted(target.phrase) + " names " + scene::JoinList(target.ids));
        }
        vp.frame = Frame::kObject;
        vp.object_id = target.ids.front();
        break;
    }
    return vp;
  }

  // Viewpoints starting at `s`, with where each ends. Without `resolve` only the shape is checked
  // (for telling where noun phrases may end) and nothing is recorded.
  std::vector<std::pair<Viewpoint, std::size_t>> Viewpoints(std::size_t s, bool resolve) {
    std::vector<std::pair<Viewpoint, std::size_t>> out;
    if (s >= tokens_.size() || tokens_[s].separator) return out;
    static const std::vector<std::pair<Pattern, Frame>> fixed = [] {
      std::vector<std::pair<Pattern, Frame>> v;
      for (const char* spec :
           {"as you see it|them|things", "the way you see it", "as the robot sees it",
            "from where you are|stand|sit|standing|sitting", "from where you are standing|sitting",
            "for you", "from your end", "as you look at it", "the way you look at it",
            "as? seen|viewed from where you are? sitting|standing|sit|stand",
            "as? seen|viewed from your side|end|position", "as? seen by you"}) {
        v.emplace_back(Pattern(spec), Frame::kRobot);
      }
      for (const char* spec :
           {"as i see it|them|things", "the way i see it",
            "from where i am|stand|sit|standing|sitting", "from where i'm standing|sitting",
            "from where i am standing|sitting", "from where we are|stand|sit|standing|sitting",
            "from where we are standing|sitting", "from my end", "on my end", "as i look at it",
            "looking from my side", "the way i look at it", "as i face it", "facing me",
            "for me", "from here", "from over here",
            "as? seen|viewed from where i am? sitting|standing|seated|sit|stand",
            "as? seen|viewed from where i am", "as? seen|viewed from here|me",
            "as? seen|viewed from my side|end|seat|position|chair", "as? seen by me",
            "from my seat|chair|position"}) {
        v.emplace_back(Pattern(spec), Frame::kUser);
      }
      return v;
    }();
    static const PatternIndex fixed_index(fixed, First<Frame>);
    for (std::size_t k : fixed_index.At(tokens_, s)) {
      const auto& [pattern, frame] = fixed[k];
      if (const auto end = pattern.Match(tokens_, s)) {
        Viewpoint vp;
        vp.frame = frame;
        vp.said = Quote(s, *end);
        out.emplace_back(vp, *end);
      }
    }
    // "from my side", "from the robot's point of view", "in the plate's frame", "in its own frame".
    static const std::vector<Pattern> frame_nouns = [] {
      std::vector<Pattern> v;
      for (const char* spec :
           {"view|viewpoint|perspective|frame|axes|axis|coordinates|orientation|pov",
            "point of view", "frame of reference", "reference frame", "coordinate frame|system",
            "side|end|standpoint|position|angle", "vantage point"}) {
        v.emplace_back(spec);
      }
      return v;
    }();
    std::size_t owner_begin = 0;
    bool from = false;
    if (Is(s, {"from"})) {
      owner_begin = s + 1;
      from = true;
    } else if (Is(s, {"in"})) {
      owner_begin = s + 1;
    } else if (Is(s, {"seen", "viewed", "looking"}) && Is(s + 1, {"from"})) {
      owner_begin = s + 2;
      from = true;
    }
    if (owner_begin > 0) {
      const std::size_t hard = HardEnd(owner_begin);
      for (std::size_t owner_end = owner_begin + 1;
           owner_end <= std::min(hard, owner_begin + kMaxOwnerWords); ++owner_end) {
        if (Is(owner_end - 1, {"own"})) continue;
        const std::size_t last = owner_end;
        std::size_t noun = owner_end;
        if (Is(noun, {"own"})) ++noun;
        static const PatternIndex nouns(frame_nouns, Itself);
        for (std::size_t k : nouns.At(tokens_, noun)) {
          // Only the first patterns read well after "in": "in my view", not "in my side".
          if (!from && k >= frame_nouns.size() - 2) continue;
          const auto end = frame_nouns[k].Match(tokens_, noun);
          if (!end) continue;
          const std::string said = Quote(s, *end);
          if (!resolve) {
            out.emplace_back(Viewpoint{}, *end);
            continue;
          }
          Viewpoint vp;
          vp.said = said;
          if (last == owner_begin + 1 && Is(owner_begin, {"my", "our"})) {
            vp.frame = Frame::kUser;
          } else if (last == owner_begin + 1 && Is(owner_begin, {"your"})) {
            vp.frame = Frame::kRobot;
          } else if (last == owner_begin + 1 && Is(owner_begin, {"its", "it's", "their"})) {
            vp.frame = Frame::kObject;
            vp.own = true;
          } else {
            const auto target = ResolveSlot(owner_begin, last, false, true);
            if (!target) continue;
            try {
              vp = ViewpointOf(*target, said);
            } catch (const PhraseError&) {
              Fail(*end, std::current_exception());
              continue;
            }
          }
          out.emplace_back(vp, *end);
        }
      }
    }
    // "relative to the plate", "with respect to me", "in the frame of the bowl".
    static const std::vector<Pattern> relative = [] {
      std::vector<Pattern> v;
      for (const char* spec :
           {"relative to", "with respect|regard to", "in relation to",
            "in the frame|axes|coordinates|orientation of", "in the coordinate frame|system of",
            "in the reference frame of", "from the perspective|viewpoint|standpoint of",
            "from the point of view of", "as seen from|by", "seen from|by"}) {
        v.emplace_back(spec);
      }
      return v;
    }();
    static const PatternIndex relative_index(relative, Itself);
    for (std::size_t k : relative_index.At(tokens_, s)) {
      const Pattern& pattern = relative[k];
      const auto start = pattern.Match(tokens_, s);
      if (!start) continue;
      if (!resolve) {
        out.emplace_back(Viewpoint{}, *start);
        continue;
      }
      for (std::size_t end : SlotEnds(*start)) {
        const std::string said = Quote(s, end);
        Viewpoint vp;
        vp.said = said;
        if (Is(*start, {"itself", "it", "its", "it's"})) {
          bool own_words = true;
          for (std::size_t i = *start + 1; i < end; ++i) {
            own_words =
                own_words && Is(i, {"own", "frame", "axes", "axis", "orientation", "coordinates"});
          }
          if (!own_words) continue;
          vp.frame = Frame::kObject;
          vp.own = true;
        } else {
          const auto target = ResolveSlot(*start, end, false);
          if (!target) continue;
          try {
            vp = ViewpointOf(*target, said);
          } catch (const PhraseError&) {
            Fail(end, std::current_exception());
            continue;
          }
        }
        out.emplace_back(vp, end);
      }
    }
    return out;
  }

  struct CompoundRegion {
    std::vector<Region> regions;
    std::optional<Frame> owner;
    bool corner = false;
    std::size_t end = 0;
  };

  // "in the front left corner", "at the back right", "on my front-left side".
  std::optional<CompoundRegion> MatchCompoundRegion(std::size_t s) const {
    std::size_t i = s;
    if (Is(i, {"in", "at", "on", "into", "to", "toward", "towards"})) ++i;
    CompoundRegion out;
    if (Is(i, {"the", "a"})) {
      ++i;
    } else if (Is(i, {"my", "our"})) {
      out.owner = Frame::kUser;
      ++i;
    } else if (Is(i, {"your"})) {
      out.owner = Frame::kRobot;
      ++i;
    }
    std::optional<Region> depth;
    std::optional<Region> width;
    const std::size_t words_begin = i;
    bool conflict = false;
    auto set = [&](std::optional<Region>& slot, Region region) {
      if (slot && *slot != region) conflict = true;
      slot = region;
    };
    while (i < words_begin + 3) {
      if (Is(i, {"front", "near"})) {
        set(depth, Region::kFrontSide);
      } else if (Is(i, {"back", "rear", "far"})) {
        set(depth, Region::kBackSide);
      } else if (Is(i, {"left"})) {
        set(width, Region::kLeftSide);
      } else if (Is(i, {"right"})) {
        set(width, Region::kRightSide);
      } else {
        break;
      }
      ++i;
    }
    if (conflict) return std::nullopt;
    out.corner = Is(i, {"corner"});
    // "near" and "far" are sides of the table only in front of "corner" ("on the far left").
    const bool near_far = [&] {
      for (std::size_t k = words_begin; k < i; ++k) {
        if (Is(k, {"near", "far"})) return true;
      }
      return false;
    }();
    if (near_far && !out.corner) return std::nullopt;
    if (out.corner ||
        Is(i, {"side", "part", "area", "quarter", "half", "edge", "end", "section", "region"})) {
      ++i;
    }
    if (!out.corner && !(depth && width)) return std::nullopt;
    if (depth) out.regions.push_back(*depth);
    if (width) out.regions.push_back(*width);
    out.end = i;
    return out;
  }

  Clause AnywhereClause() const {
    Clause clause;
    clause.kind = Clause::Kind::kAnywhere;
    return clause;
  }

  LoweringContext Context() const {
    LoweringContext context;
    context.scene = &scene_;
    context.object = object_;
    context.quote = [this](std::size_t b, std::size_t e) { return Quote(b, e); };
    context.text = std::string(text_);
    context.example = Example();
    return context;
  }

  // A clause that makes sense on its own becomes an alternative; one that does not is a failure
  // worth reporting.
  void Offer(Clause clause, std::size_t end, std::vector<Alternative>& out) {
    try {
      CheckClause(clause, Context());
    } catch (const PhraseError&) {
      Fail(end, std::current_exception());
      return;
    }
    Attach(std::move(clause), end, out);
  }

  // Viewpoints said right after a clause belong to it ("left of the plate from my side").
  void Attach(Clause clause, std::size_t end, std::vector<Alternative>& out) {
    for (auto& [vp, vp_end] : Viewpoints(end, true)) {
      Clause with = clause;
      with.viewpoint = vp;
      out.push_back({std::move(with), vp_end});
    }
    out.push_back({std::move(clause), end});
  }

  // "between the apple and the orange", or "between the fruits" when they are two.
  void AddBetween(std::size_t s, std::size_t begin, std::vector<Alternative>& out) {
    const std::size_t hard = HardEnd(s);
    std::vector<std::pair<std::size_t, std::size_t>> splits;  // (end of B, start of C)
    for (std::size_t a = s + 1; a < hard; ++a) {
      if (Is(a, {"and"})) splits.emplace_back(a, a + 1);
    }
    if (hard < tokens_.size() && tokens_[hard].text == "," && Is(hard + 1, {"and"}) && hard > s) {
      splits.emplace_back(hard, hard + 2);  // "between the apple, and the orange"
    }
    for (const auto& [b_end, c_begin] : splits) {
      const auto first = ResolveSlot(s, b_end, false);
      if (!first) continue;
      for (std::size_t end : SlotEnds(c_begin)) {
        const auto second = ResolveSlot(c_begin, end, false);
        if (!second) continue;
        Clause clause;
        clause.kind = Clause::Kind::kBetween;
        clause.target = *first;
        clause.second = *second;
        clause.begin = begin;
        clause.end = end;
        Offer(std::move(clause), end, out);
      }
    }
    for (std::size_t end : SlotEnds(s)) {
      const auto group = ResolveSlot(s, end, false);
      if (!group) continue;
      Clause clause;
      clause.kind = Clause::Kind::kBetween;
      clause.target = *group;
      clause.begin = begin;
      clause.end = end;
      Offer(std::move(clause), end, out);
    }
  }

  void AddForms(std::size_t s, const std::optional<Quantity>& q, std::size_t begin,
                std::vector<Alternative>& out) {
    struct Hit {
      const RelationForm* form;
      std::size_t end;
    };
    std::vector<Hit> hits;
    if (s < tokens_.size() && !tokens_[s].separator) {
      for (const RelationForm* form : FormsStartingWith(tokens_[s].text)) {
        if (const auto end = form->pattern.Match(tokens_, s)) hits.push_back({form, *end});
      }
    }
    std::stable_sort(hits.begin(), hits.end(),
                     [](const Hit& a, const Hit& b) { return a.end > b.end; });
    for (const Hit& hit : hits) {
      const RelationForm& form = *hit.form;
      auto build = [&](const Target* target, std::size_t end) {
        Clause clause;
        clause.prep = form.prep;
        if (target) clause.target = *target;
        clause.owner = form.owner;
        clause.distance = q;
        clause.begin = begin;
        clause.end = end;
        Offer(std::move(clause), end, out);
      };
      if (q && !TakesDistance(form.prep)) {
        Fail(hit.end,
             std::make_exception_ptr(PhraseError(Quoted(Quote(q->begin, q->end)) +
                                                 " does not apply to " + Quoted(Quote(s, hit.end)) +
                                                 ": distances go with directions and nearness, "
                                                 "e.g. \"10 cm to the left of the plate\"")));
        continue;
      }
      const bool has_slot = hit.end < tokens_.size() && !IsSoftBoundary(hit.end);
      switch (form.mode) {
        case RefMode::kIts:
          if (const auto target = ResolveIt(hit.end)) build(&*target, hit.end);
          break;
        case RefMode::kNone:
          if (Is(hit.end, {"of"})) break;  // "to the left" of something: the longer form reads it
          build(nullptr, hit.end);
          break;
        case RefMode::kOptional:
        case RefMode::kRequired: {
          if (form.mode == RefMode::kOptional && !has_slot) {
            build(nullptr, hit.end);
            break;
          }
          if (form.prep == Prep::kBetween) {
            AddBetween(hit.end, begin, out);
            break;
          }
          const std::vector<std::size_t> ends = SlotEnds(hit.end);
          if (ends.empty() && HardEnd(hit.end) > hit.end) {
            Fail(hit.end,
                 std::make_exception_ptr(PhraseError(
                     Quoted(Quote(begin, HardEnd(hit.end))) + ": the reference is longer than " +
                     std::to_string(kMaxReferenceWords) + " words")));
          } else if (ends.empty()) {
            Fail(hit.end, std::make_exception_ptr(PhraseError(
                              Quoted(Quote(begin, hit.end)) + " needs an object — e.g. " +
                              Quoted(Quote(s, hit.end) + " the plate"))));
          }
          for (std::size_t end : ends) {
            const auto target = ResolveSlot(hit.end, end, true);
            if (target) build(&*target, end);
          }
          break;
        }
      }
    }
  }

  // "10 cm to the left of the plate", "within 20 cm of the bowl", "at least 40 cm away from X",
  // and a distance on its own ("by 10 cm", "10 cm away").
  void AddQuantity(std::size_t s, std::size_t begin, std::vector<Alternative>& out) {
    const auto q = ParseQuantity(s);
    if (!q) return;
    std::size_t t = q->end;
    if (Is(t, {"away", "off", "out"})) ++t;
    if (Is(t, {"from", "of"})) {
      for (std::size_t end : SlotEnds(t + 1)) {
        const auto target = ResolveSlot(t + 1, end, true);
        if (!target) continue;
        Clause clause;
        clause.kind = Clause::Kind::kDistanceFrom;
        clause.target = *target;
        clause.distance = q;
        clause.begin = begin;
        clause.end = end;
        Offer(std::move(clause), end, out);
      }
    }
    AddForms(t, q, begin, out);
    std::size_t u = t;
    if (Is(u, {"apart"})) ++u;
    if (u >= tokens_.size() || IsSoftBoundary(u)) {
      Clause clause;
      clause.kind = Clause::Kind::kDistance;
      clause.begin = begin;
      clause.end = u;
      clause.distance = q;
      out.push_back({std::move(clause), u});
    }
  }

  void AddCompoundRegion(std::size_t s, std::size_t begin, std::vector<Alternative>& out) {
    const auto region = MatchCompoundRegion(s);
    if (!region) return;
    if (region->regions.empty()) {
      Fail(region->end, std::make_exception_ptr(
                            PhraseError(Quoted(Quote(begin, region->end)) +
                                        ": which corner? — try \"in the front left corner\"")));
      return;
    }
    auto make = [&](std::size_t end) {
      Clause clause;
      clause.kind = Clause::Kind::kRegions;
      clause.regions = region->regions;
      clause.owner = region->owner;
      clause.begin = begin;
      clause.end = end;
      return clause;
    };
    if (!Is(region->end, {"of"})) {
      Attach(make(region->end), region->end, out);
      return;
    }
    for (std::size_t end : SlotEnds(region->end + 1)) {
      const auto target = ResolveSlot(region->end + 1, end, false);
      if (!target) continue;
      if (target->kind != Target::Kind::kTable) {
        Fail(end, std::make_exception_ptr(PhraseError(
                      Quoted(Quote(begin, end)) +
                      ": corners are parts of the table — try e.g. \"to the left of " +
                      target->phrase + "\" and \"in front of " + target->phrase + "\"")));
        continue;
      }
      Attach(make(end), end, out);
    }
  }

  std::vector<Alternative> ClauseAlternatives(std::size_t p) {
    std::vector<Alternative> out;
    for (std::size_t s : ModifierStarts(p)) {
      AddQuantity(s, p, out);
      AddCompoundRegion(s, p, out);
      AddForms(s, std::nullopt, p, out);
      for (auto& [vp, end] : Viewpoints(s, true)) {
        Clause clause;
        clause.kind = Clause::Kind::kViewpoint;
        clause.begin = p;
        clause.end = end;
        clause.viewpoint = vp;
        out.push_back({std::move(clause), end});
      }
    }
    AddNegation(p, out);
    return out;
  }

  // "not in the bowl", "never next to the mug", "except (for) the plate", "but not near the
  // apple": the clause that follows, negated; after an exception a bare object is the place on
  // or in it ("anywhere except the plate").
  void AddNegation(std::size_t p, std::vector<Alternative>& out) {
    std::size_t q = p;
    bool exception = false;
    if (Is(p, {"not", "never"})) {
      q = p + 1;
    } else if (const auto end = lexicon_.Exceptions().LongestAt(tokens_, p)) {
      q = *end;
      exception = true;
      if (Is(q, {"on", "in", "inside", "at"}) && !AnyFormAt(q)) ++q;
    } else if (ExceptionBut(p)) {
      q = p + 1;
      exception = true;
      if (Is(q, {"on", "in", "inside", "at"}) && !AnyFormAt(q)) ++q;
    } else {
      return;
    }
    if (q >= tokens_.size() || tokens_[q].separator) return;
    for (Alternative& alternative : ClauseAlternatives(q)) {
      Clause& clause = alternative.clause;
      if (clause.kind == Clause::Kind::kDistance || clause.kind == Clause::Kind::kViewpoint ||
          clause.negated) {
        continue;
      }
      clause.negated = true;
      clause.begin = p;
      Offer(std::move(clause), alternative.next, out);
    }
    if (!exception) return;
    for (std::size_t end : SlotEnds(q)) {
      const auto target = ResolveSlot(q, end, true);
      if (!target || target->kind != Target::Kind::kObjects) continue;
      Clause clause;
      clause.prep = Prep::kOn;
      clause.target = *target;
      clause.negated = true;
      clause.begin = p;
      clause.end = end;
      Offer(std::move(clause), end, out);
    }
  }

  PhraseError CouldNotUnderstand(std::size_t p) {
    std::size_t e = p + 1;
    while (e < tokens_.size() && !IsSoftBoundary(e)) ++e;
    const std::string part = Quote(p, e);
    std::string message = "could not understand " + Quoted(part);
    ResolveOptions options;
    options.exclude = {object_};
    options.lexicon = &lexicon_;
    auto names = [](const OrError<ReferenceMatch>& named) {
      return std::holds_alternative<ReferenceMatch>(named)
                 ? !std::get<ReferenceMatch>(named).ids.empty()
                 : std::get<ReferenceError>(named).kind() == ReferenceError::Kind::kAmbiguous;
    };
    const bool names_object = lookups_ ? names(lookups_->LookUp(scene_, part, options))
                                       : names(LookUpReference(scene_, part, options));
    const std::string& first = Word(p);
    if (first.size() > 1 && first[0] == '-' && IsNumber(std::string_view(first).substr(1))) {
      message += ": a distance is never negative — say the direction instead, e.g. \"10 cm to "
                 "the left of the plate\"";
    } else if (ParseNumber(p) && !ParseQuantity(p)) {
      message +=
          ": a distance needs a unit (cm, mm, m or inches), e.g. \"10 cm to the left of the "
          "plate\"";
    } else if (names_object) {
      message += ": it names an object but no place for " + object_ + " — try e.g. " +
                 Quoted("near " + part);
    } else {
      message += " — try a location such as " + Quoted(Example());
    }
    return PhraseError(message);
  }

  // The clauses from `p` to the end of the text, or nothing when they cannot be read.
  std::optional<std::vector<Clause>> Rest(std::size_t p) {
    p = SkipFillers(p);
    if (p >= tokens_.size()) return std::vector<Clause>{};
    if (const auto it = memo_.find(p); it != memo_.end()) return it->second;
    memo_[p] = std::nullopt;
    std::vector<Alternative> alternatives = ClauseAlternatives(p);
    if (alternatives.empty()) FailNotUnderstood(p);
    for (Alternative& alternative : alternatives) {
      if (alternative.next <= p) continue;
      if (auto rest = Rest(alternative.next)) {
        std::vector<Clause> clauses;
        clauses.push_back(std::move(alternative.clause));
        clauses.insert(clauses.end(), std::make_move_iterator(rest->begin()),
                       std::make_move_iterator(rest->end()));
        memo_[p] = clauses;
        return clauses;
      }
    }
    return std::nullopt;
  }

  std::string_view text_;
  const scene::Scene& scene_;
  std::string object_;
  const Lexicon& lexicon_;
  const scene::Catalog& catalog_;
  std::function<OrError<ReferenceMatch>(std::string_view, const std::vector<std::string>&)>
      resolve_;
  LookUpCache* lookups_;
  std::string last_single_;  // the last reference read that named one object ("it" after it)
  std::vector<Token> tokens_;
  PhraseParser(const PhraseParser&) = delete;  // placed_ may point into made_
  PhraseParser& operator=(const PhraseParser&) = delete;
  const scene::Object* placed_ = nullptr;  // in the scene, or made_
  std::optional<scene::Object> made_;     // an object of the catalog the scene does not hold
  std::optional<scene::Scene> alone_;  // placed_ on the table alone, once needed
  std::vector<signed char> starts_clause_;  // StartsClause, once computed
  // ResolveReference by phrase: a match, or the error it threw.
  std::map<std::string, std::pair<ReferenceMatch, std::exception_ptr>, std::less<>> resolved_;
  std::map<std::size_t, std::optional<std::vector<Clause>>> memo_;
  // The error the parse ends with, when it fails: the one furthest in, the last of those.
  bool failed_ = false;
  std::exception_ptr best_error_;
  bool best_not_understood_ = false;  // CouldNotUnderstand(best_position_), not yet written
  std::size_t best_position_ = 0;
};

}  // namespace

std::variant<ConstraintSet, PhraseError> ReadPlacementPhrase(std::string_view text,
                                                            const scene::Scene& scene,
                                                            std::string_view object,
                                                            const PhraseOptions& options) {
  const internal::ReadingScope scope;
  if (const std::size_t at = scene::InvalidUtf8At(text); at != std::string_view::npos)
    return PhraseError("the location is not UTF-8 text (byte " + std::to_string(at) + ")");
  if (text.size() > scene::limits::kCommandBytes) {
    return PhraseError("the location is " + std::to_string(text.size()) +
                       " bytes, more than the limit of " +
                       std::to_string(scene::limits::kCommandBytes));
  }
  if (const std::size_t words = scene::CountWords(text); words > scene::limits::kCommandWords) {
    return PhraseError("the location has " + std::to_string(words) +
                       " words, more than the limit of " +
                       std::to_string(scene::limits::kCommandWords));
  }
  PhraseParser parser(text, scene, object, options);
  std::optional<PhraseError> unread;
  ConstraintSet set = parser.Parse(&unread);
  if (unread) return *std::move(unread);
  return set;
}

ConstraintSet ParsePlacementPhrase(std::string_view text, const scene::Scene& scene,
                                   std::string_view object, const PhraseOptions& options) {
  auto outcome = ReadPlacementPhrase(text, scene, object, options);
  if (auto* error = std::get_if<PhraseError>(&outcome)) throw std::move(*error);
  return std::get<ConstraintSet>(std::move(outcome));
}

bool MayStartPlacePhrase(std::string_view text, const scene::Scene& scene,
                         const PhraseOptions& options) {
  PhraseParser parser(text, scene, "", options);
  return parser.MayStart();
}

std::size_t LeadingViewpointLength(std::string_view text, const scene::Scene& scene,
                                   const PhraseOptions& options) {
  PhraseParser parser(text, scene, "", options);
  return parser.LeadingViewpoint();
}

}  // namespace placewise::language
