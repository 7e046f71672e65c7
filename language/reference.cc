#include <placewise/language/reference.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <unordered_map>

#include <placewise/language/text.h>
#include <placewise/scene/names.h>

#include "language/reading_scope.h"

namespace placewise::language {
namespace {

using scene::JoinList;
using scene::Lowercase;
using scene::Object;
using scene::Point2;

const std::set<std::string, std::less<>> kArticles = {
    "the", "a", "an", "this", "that", "my", "your", "our", "its", "their", "some", "any", "of"};
const std::set<std::string, std::less<>> kGroupWords = {"these", "those", "all",
                                                        "both",  "every", "each"};
const std::set<std::string, std::less<>> kOtherWords = {"other", "others", "remaining", "rest",
                                                        "else"};
const std::set<std::string, std::less<>> kGenericSingular = {"object", "thing",     "item",
                                                             "one",    "something", "anything"};
const std::set<std::string, std::less<>> kGenericPlural = {"objects", "things", "items",
                                                           "ones",    "stuff",  "everything"};
enum class Selector {
  kNone,
  kLeftmost,
  kRightmost,
  kFrontmost,
  kBackmost,
  kLargest,
  kSmallest,
  kTallest
};

Selector SelectorWord(std::string_view word) {
  static const std::map<std::string, Selector, std::less<>> words = {
      {"leftmost", Selector::kLeftmost},   {"left", Selector::kLeftmost},
      {"rightmost", Selector::kRightmost}, {"right", Selector::kRightmost},
      {"frontmost", Selector::kFrontmost}, {"front", Selector::kFrontmost},
      {"nearest", Selector::kFrontmost},   {"closest", Selector::kFrontmost},
      {"backmost", Selector::kBackmost},   {"back", Selector::kBackmost},
      {"rear", Selector::kBackmost},       {"farthest", Selector::kBackmost},
      {"furthest", Selector::kBackmost},   {"biggest", Selector::kLargest},
      {"largest", Selector::kLargest},     {"bigger", Selector::kLargest},
      {"larger", Selector::kLargest},      {"smallest", Selector::kSmallest},
      {"smaller", Selector::kSmallest},    {"little", Selector::kSmallest},
      {"tallest", Selector::kTallest},     {"taller", Selector::kTallest},
  };
  const auto it = words.find(word);
  return it == words.end() ? Selector::kNone : it->second;
}

// Trailing positional phrases: "the apple on the left", "the cup in front".
Selector TrailingSelector(std::vector<std::string>& words) {
  static const std::vector<std::pair<std::vector<std::string>, Selector>> phrases = {
      {{"on", "the", "left"}, Selector::kLeftmost},
      {{"to", "the", "left"}, Selector::kLeftmost},
      {{"on", "the", "right"}, Selector::kRightmost},
      {{"to", "the", "right"}, Selector::kRightmost},
      {{"in", "front"}, Selector::kFrontmost},
      {{"at", "the", "front"}, Selector::kFrontmost},
      {{"in", "the", "front"}, Selector::kFrontmost},
      {{"at", "the", "back"}, Selector::kBackmost},
      {{"in", "the", "back"}, Selector::kBackmost},
      {{"in", "the", "back"}, Selector::kBackmost},
      {{"on", "the", "left", "side"}, Selector::kLeftmost},
      {{"on", "the", "right", "side"}, Selector::kRightmost},
  };
  for (const auto& [phrase, selector] : phrases) {
    if (words.size() > phrase.size() &&
        std::equal(phrase.begin(), phrase.end(),
                   words.end() - static_cast<std::ptrdiff_t>(phrase.size()))) {
      words.resize(words.size() - phrase.size());
      return selector;
    }
  }
  return Selector::kNone;
}

std::string Join(const std::vector<std::string>& words, std::size_t begin, std::size_t end,
                 char separator) {
  std::string out;
  for (std::size_t i = begin; i < end; ++i) {
    if (i > begin) out.push_back(separator);
    out += words[i];
  }
  return out;
}

struct HeadMatch {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::vector<std::string> ids;  // scene objects answering to the head (before filters)
  bool group = false;
  bool known = false;  // the words name something, whether or not it is in the scene
  std::string what;    // "bowl", "fruit": for messages
};

}  // namespace

// The id's words, lower case, '_' and '-' as spaces.
std::string IdWords(const Object& object) {
  std::string words = Lowercase(object.id);
  for (char& c : words) {
    if (c == '_' || c == '-' || c == '.') c = ' ';
  }
  return words;
}

// A custom id with a colour or a size word in it.
bool IdSaysAttributes(const Object& object, const Lexicon& lexicon) {
  for (const std::string& w : Words(IdWords(object))) {
    if (lexicon.ColorNamed(w) || lexicon.SizeWord(w)) return true;
  }
  return false;
}

std::string EverydayName(const Object& object, const Lexicon& lexicon) {
  if (!object.is_custom()) return Lowercase(object.name);
  std::string out;
  for (const std::string& w : Words(IdWords(object))) {
    const bool number = std::all_of(w.begin(), w.end(), [](unsigned char c) {
      return std::isdigit(c);
    });
    if (number || w.size() == 1 || lexicon.ColorNamed(w) || lexicon.SizeWord(w)) continue;
    AppendWord(out, w);
  }
  return out.empty() ? Lowercase(object.id) : out;
}

namespace {

// The longest span of words that names an id, a class or a category.
// The last word of each object's everyday name of several words ("clamp" for the extra large
// clamp; "" for a name of one word), in the scene's order.
std::vector<std::string> LastNameWords(const Scene& scene, const Lexicon& lexicon) {
  std::vector<std::string> out;
  for (const Object& object : scene.objects) {
    const std::string name = EverydayName(object, lexicon);
    const std::size_t space = name.rfind(' ');
    // A custom object's name of one word is its head noun too ("cube" for red_cube).
    out.push_back(space == std::string::npos ? (object.is_custom() ? name : "")
                                             : name.substr(space + 1));
  }
  return out;
}

// Adds to `ids`, once each, the objects whose name of several words ends in `noun`.
void AddNamesEndingIn(const Scene& scene, const std::vector<std::string>& last_words,
                      const std::string& noun, std::vector<std::string>& ids) {
  for (std::size_t k = 0; k < last_words.size(); ++k) {
    const std::string& id = scene.objects[k].id;
    if (!last_words[k].empty() && last_words[k] == noun &&
        std::find(ids.begin(), ids.end(), id) == ids.end())
      ids.push_back(id);
  }
}

// Adds the custom objects whose name is a compound headed by `noun` ("box" for toolbox).
void AddCompoundsHeadedBy(const Scene& scene, const std::vector<std::string>& last_words,
                          const std::string& noun, const Lexicon& lexicon,
                          std::vector<std::string>& ids) {
  for (std::size_t k = 0; k < last_words.size(); ++k) {
    const Object& object = scene.objects[k];
    if (!object.is_custom() || last_words[k].empty()) continue;
    if (lexicon.CompoundHead(last_words[k]) == noun &&
        std::find(ids.begin(), ids.end(), object.id) == ids.end())
      ids.push_back(object.id);
  }
}

// Adds the custom objects whose head noun is another word for `noun` ("block" for red_cube).
void AddCustomNamedLike(const Scene& scene, const std::vector<std::string>& last_words,
                        const std::string& noun, const Lexicon& lexicon,
                        std::vector<std::string>& ids) {
  for (std::size_t k = 0; k < last_words.size(); ++k) {
    const Object& object = scene.objects[k];
    if (!object.is_custom() || last_words[k].empty()) continue;
    const std::vector<std::string>& others = lexicon.NounSynonyms(last_words[k]);
    if (std::find(others.begin(), others.end(), noun) != others.end() &&
        std::find(ids.begin(), ids.end(), object.id) == ids.end())
      ids.push_back(object.id);
  }
  AddCompoundsHeadedBy(scene, last_words, noun, lexicon, ids);
}

// What FindHead reads of a scene: each object's id (lower case; empty for a custom id that says
// a colour or a size), everyday name and its last word, every word of them (sorted, once each),
// and the longest span in words that could name anything.
struct SceneNames {
  std::vector<std::string> ids, names, last_words, words;
  std::size_t longest = 0;
  std::vector<std::string> scene_ids;  // as the scene writes them, for errors
  std::string listed;                  // "objects: a, b and c", for errors
  // While a reading scope keeps these names: what each span of words read so far names
  // (SpanNames), by its words; at most kSpansKept of them.
  mutable std::unordered_map<std::string, std::optional<HeadMatch>> spans;
};
constexpr std::size_t kSpansKept = 4096;

SceneNames ReadSceneNames(const Scene& scene, const Lexicon& lexicon) {
  SceneNames out;
  out.last_words = LastNameWords(scene, lexicon);
  out.longest = lexicon.LongestNameWords();
  for (const Object& object : scene.objects) {
    // A custom id that says a colour or a size ("red_cube") is read as those words, so that
    // "the red cube" is every red cube; ResolveReference falls back to the id itself.
    out.ids.push_back(object.is_custom() && IdSaysAttributes(object, lexicon)
                          ? std::string()
                          : Lowercase(object.id));
    out.names.push_back(EverydayName(object, lexicon));
    const std::string& id = out.ids.back();
    const std::string& name = out.names.back();
    out.longest = std::max(out.longest,
                           static_cast<std::size_t>(std::count(id.begin(), id.end(), '_') + 1));
    out.longest = std::max(
        out.longest, static_cast<std::size_t>(std::count(name.begin(), name.end(), ' ') + 1));
  }
  for (std::size_t k = 0; k < out.ids.size(); ++k) {
    for (const auto& [phrase, separator] :
         {std::pair{out.ids[k], '_'}, std::pair{out.names[k], ' '}}) {
      for (std::size_t b = 0; b <= phrase.size();) {
        const std::size_t cut = std::min(phrase.find(separator, b), phrase.size());
        out.words.push_back(phrase.substr(b, cut - b));
        b = cut + 1;
      }
    }
  }
  std::sort(out.words.begin(), out.words.end());
  out.words.erase(std::unique(out.words.begin(), out.words.end()), out.words.end());
  out.scene_ids = scene.ids();
  out.listed = out.scene_ids.empty() ? "the table is empty" : "objects: " + JoinList(out.scene_ids, 30);
  return out;
}

// The SceneNames of the few scenes (and lexicons) read last in the current ReadingScope: a command
// looks up hundreds of phrases in one scene. They depend on the objects' ids, names and classes
// and on the lexicon, and so does the key.
using KeptNames = std::vector<std::pair<std::string, std::shared_ptr<const SceneNames>>>;
thread_local KeptNames kept_names;

void ForgetSceneNames() { KeptNames().swap(kept_names); }  // frees the storage too

std::shared_ptr<const SceneNames> NamesOf(const Scene& scene, const Lexicon& lexicon) {
  constexpr std::size_t kScenesKept = 8;
  if (!internal::ReadingScope::Active()) {
    return std::make_shared<const SceneNames>(ReadSceneNames(scene, lexicon));
  }
  internal::ReadingScope::AtEnd(ForgetSceneNames);
  std::string key = std::to_string(lexicon.serial());
  for (const Object& object : scene.objects) {
    for (const std::string* part : {&object.id, &object.name, &object.class_id}) {
      key += std::to_string(part->size());
      key += ':';
      key += *part;
    }
  }
  for (const auto& [k, names] : kept_names) {
    if (k == key) return names;
  }
  auto names = std::make_shared<const SceneNames>(ReadSceneNames(scene, lexicon));
  if (kept_names.size() == kScenesKept) kept_names.erase(kept_names.begin());  // the oldest
  kept_names.emplace_back(std::move(key), names);
  return names;
}

// What words [begin, end) name, alone: FindHead's test of one span (nothing when they name
// nothing the scene or the lexicon knows).
std::optional<HeadMatch> SpanNames(const Scene& scene, const SceneNames& scene_names,
                                   const std::vector<std::string>& words, std::size_t begin,
                                   std::size_t end, const Lexicon& lexicon) {
  const std::vector<std::string>& ids = scene_names.ids;
  const std::vector<std::string>& names = scene_names.names;
  const std::vector<std::string>& last_words = scene_names.last_words;
  const std::size_t length = end - begin;
  HeadMatch match;  // (its begin and end are the caller's: the same words match anywhere)
  const std::string underscored = Join(words, begin, end, '_');
  const std::string spaced = Join(words, begin, end, ' ');
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (ids[k] == underscored) match.ids.push_back(scene.objects[k].id);
  }
  if (!match.ids.empty()) {
    match.known = true;
    match.what = underscored;
    return match;
  }
  bool plural = false;
  const std::vector<std::string> classes = lexicon.ClassesNamed(spaced, &plural);
  if (!classes.empty()) {
    match.known = true;
    match.group = plural;
    match.what = spaced;
    for (const Object& object : scene.objects) {
      if (std::find(classes.begin(), classes.end(), object.class_id) != classes.end()) {
        match.ids.push_back(object.id);
      }
    }
    // "the clamps": the clamp and the extra large clamp, every name of that head noun; "the
    // clamp" with both there is either.
    if (length == 1) AddNamesEndingIn(scene, last_words, Singular(spaced), match.ids);
    // "the block" with no wood block but a custom cube: the cube.
    if (match.ids.empty() && length == 1)
      AddCustomNamedLike(scene, last_words, Singular(spaced), lexicon, match.ids);
    return match;
  }
  // A custom object's name, or a synonym carried by a scene object.
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == spaced) match.ids.push_back(scene.objects[k].id);
  }
  if (!match.ids.empty()) {
    match.known = true;
    match.what = spaced;
    return match;
  }
  // A head noun of everyday names: "box" for the cracker box and the sugar box, "cans".
  if (length == 1) {
    const std::string noun = Singular(spaced);
    AddNamesEndingIn(scene, last_words, noun, match.ids);
    if (match.ids.empty()) {
      AddCustomNamedLike(scene, last_words, noun, lexicon, match.ids);
    } else {
      AddCompoundsHeadedBy(scene, last_words, noun, lexicon, match.ids);
    }
    if (!match.ids.empty()) {
      match.known = true;
      match.what = spaced;
      match.group = noun != spaced;
      return match;
    }
  }
  if (const auto category = lexicon.CategoryNamed(spaced)) {
    match.known = true;
    match.what = spaced;
    const std::string last = words[end - 1];
    match.group = lexicon.IsMassNoun(spaced) || Singular(last) != last;
    for (const Object& object : scene.objects) {
      if (object.HasCategory(*category)) match.ids.push_back(object.id);
    }
    return match;
  }
  return std::nullopt;
}

std::optional<HeadMatch> FindHead(const Scene& scene, const SceneNames* scene_names,
                                  const std::vector<std::string>& words, const Lexicon& lexicon) {
  const std::size_t n = words.size();
  const std::size_t longest = scene_names->longest;
  // Which words may be inside a name of several words, and which may end one (a plural too):
  // a longer span with any other word names nothing, so it is not looked up. (A word with '_'
  // or a capital is always looked up.)
  const std::vector<std::string>& scene_words = scene_names->words;
  auto name_word = [&](const std::string& w) {
    return lexicon.IsNameWord(w) || std::binary_search(scene_words.begin(), scene_words.end(), w);
  };
  std::vector<char> inside(n), last(n);
  for (std::size_t i = 0; i < n && longest > 1; ++i) {
    const std::string& w = words[i];
    const bool plain = std::none_of(w.begin(), w.end(), [](char c) {
      return c == '_' || (c >= 'A' && c <= 'Z');
    });
    inside[i] = !plain || name_word(w);
    last[i] = inside[i] || name_word(Singular(w));
  }
  auto may_name = [&](std::size_t begin, std::size_t end) {
    if (end - begin == 1) return true;
    for (std::size_t i = begin; i + 1 < end; ++i) {
      if (!inside[i]) return false;
    }
    return last[end - 1] != 0;
  };
  for (std::size_t length = std::min(n, longest); length >= 1; --length) {
    // Prefer spans that end later: the head noun of an English noun phrase comes last.
    for (std::size_t begin = n - length + 1; begin-- > 0;) {
      const std::size_t end = begin + length;
      if (!may_name(begin, end)) continue;
      std::optional<HeadMatch> named;
      if (internal::ReadingScope::Active()) {
        // The phrases of one command share their words: each span is read once per scene.
        std::string key;  // each word with its length: a word may hold any byte
        for (std::size_t i = begin; i < end; ++i) {
          key += std::to_string(words[i].size());
          key += ':';
          key += words[i];
        }
        auto& spans = scene_names->spans;
        if (const auto hit = spans.find(key); hit != spans.end()) {
          named = hit->second;
        } else {
          named = SpanNames(scene, *scene_names, words, begin, end, lexicon);
          if (spans.size() < kSpansKept) spans.emplace(std::move(key), named);
        }
      } else {
        named = SpanNames(scene, *scene_names, words, begin, end, lexicon);
      }
      if (named) {
        named->begin = begin;
        named->end = end;
        return named;
      }
    }
    if (length == 1) break;
  }
  return std::nullopt;
}

std::vector<std::string> ApplySelector(const Scene& scene, const std::vector<std::string>& ids,
                                       Selector selector) {
  if (selector == Selector::kNone || ids.size() <= 1) return ids;
  auto key = [&](const std::string& id) {
    const Object& object = *scene.Find(id);
    const Point2 c = object.FootprintCentroid();
    switch (selector) {
      case Selector::kLeftmost:
        return c.y();
      case Selector::kRightmost:
        return -c.y();
      case Selector::kFrontmost:
        return -c.x();
      case Selector::kBackmost:
        return c.x();
      // Big and small as people see them: how much of it there is (footprint × height), so a
      // tuna can is a smaller can than a soup can though wider.
      case Selector::kLargest:
        return scene::Area(object.model->footprint) * object.height();
      case Selector::kSmallest:
        return -scene::Area(object.model->footprint) * object.height();
      case Selector::kTallest:
        return object.height();
      case Selector::kNone:
        break;
    }
    return 0.0;
  };
  const auto best =
      std::max_element(ids.begin(), ids.end(),
                       [&](const std::string& a, const std::string& b) { return key(a) < key(b); });
  // A tie is no answer: "the smaller clamp" of two alike (sizes within 5 %, places within 5 mm)
  // is either, so every one of them is returned and the caller asks.
  const bool size = selector == Selector::kLargest || selector == Selector::kSmallest ||
                    selector == Selector::kTallest;
  const double top = key(*best);
  const double tolerance = size ? 0.05 * std::abs(top) : 0.005;
  std::vector<std::string> tied;
  for (const std::string& id : ids) {
    if (top - key(id) <= tolerance) tied.push_back(id);
  }
  return tied;
}


}  // namespace

bool IsReferenceWord(std::string_view word, const Lexicon& lexicon) {
  const std::string w(word);
  return kArticles.count(w) || kGroupWords.count(w) || kOtherWords.count(w) ||
         kGenericSingular.count(w) || kGenericPlural.count(w) ||
         SelectorWord(w) != Selector::kNone || lexicon.ColorNamed(w) ||
         !lexicon.ClassesNamed(w).empty() || lexicon.CategoryNamed(w);
}

OrError<ReferenceMatch> LookUpReference(const Scene& scene, std::string_view phrase,
                                        const ResolveOptions& options) {
  const internal::ReadingScope scope;
  const Lexicon& lexicon = *options.lexicon;
  // The scene's names once, lower case; and the longest span that could name anything.
  const std::shared_ptr<const SceneNames> scene_names = NamesOf(scene, lexicon);
  std::vector<std::string> words = Words(phrase);
  const std::string shown = std::string(phrase);
  // "the orange-coloured fruit", "the blue coloured one": the colour.
  for (std::size_t i = 1; i < words.size();) {
    if ((words[i] == "coloured" || words[i] == "colored") && lexicon.ColorNamed(words[i - 1])) {
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
  auto unknown = [&](const std::string& detail) {
    return ReferenceError(
        ReferenceError::Kind::kUnknown, shown, scene_names->scene_ids,
        "reference '" + shown + "' is not in the scene" + detail + " (" + scene_names->listed + ")");
  };
  if (words.empty()) return unknown(": no object named");

  Selector selector = TrailingSelector(words);
  bool group = false;
  bool others = false;
  bool nearest = false;  // "the closest bowl"
  bool generic = false;
  std::vector<std::string> colors;
  std::vector<std::string> tags;
  std::vector<std::string> leftover;

  std::optional<HeadMatch> head = FindHead(scene, scene_names.get(), words, lexicon);
  // "the orange object": a colour that is also a fruit is a colour before a generic noun.
  if (head && head->end == head->begin + 1 && lexicon.ColorNamed(words[head->begin])) {
    const bool generic_follows = std::any_of(words.begin(), words.end(), [](const std::string& w) {
      return kGenericSingular.count(w) || kGenericPlural.count(w);
    });
    if (generic_follows) head.reset();
  }
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (head && i >= head->begin && i < head->end) continue;
    const std::string& w = words[i];
    if (kArticles.count(w)) continue;
    if (kGroupWords.count(w)) {
      group = true;
    } else if (kOtherWords.count(w)) {
      others = true;
      group = true;
    } else if (kGenericSingular.count(w)) {
      generic = true;
    } else if (kGenericPlural.count(w)) {
      generic = true;
      group = true;
    } else if (const auto color = lexicon.ColorNamed(w)) {
      colors.push_back(*color);
    } else if (SelectorWord(w) != Selector::kNone) {
      selector = SelectorWord(w);
      nearest = w == "closest" || w == "nearest";
    } else if (const auto size = lexicon.SizeWord(w)) {
      // "the big red cube": the biggest of the red cubes.
      selector = *size == "largest"    ? Selector::kLargest
                 : *size == "smallest" ? Selector::kSmallest
                 : *size == "tallest"  ? Selector::kTallest
                                       : Selector::kNone;
      if (selector == Selector::kNone) leftover.push_back(w);
    } else {
      bool is_tag = false;
      for (const Object& object : scene.objects) {
        if (std::find(object.tags.begin(), object.tags.end(), w) != object.tags.end())
          is_tag = true;
      }
      if (is_tag) {
        tags.push_back(w);
      } else {
        leftover.push_back(w);
      }
    }
  }
  if (!leftover.empty()) {
    return unknown(
        head ? ": no object is " + Join(leftover, 0, leftover.size(), ' ') + " " + head->what : "");
  }
  std::vector<std::string> candidates;
  std::string what;
  if (head) {
    candidates = head->ids;
    group = group || head->group;
    what = head->what;
    // "the bigger clamp": a comparison among everything of that head noun (the clamp and the
    // extra large clamp), not only the class called so.
    if (selector != Selector::kNone && head->end == head->begin + 1)
      AddNamesEndingIn(scene, scene_names->last_words, Singular(words[head->begin]),
                       candidates);
  } else if (generic || !colors.empty() || !tags.empty() || others) {
    candidates = scene_names->scene_ids;
    what = "object";
  } else {
    return unknown("");
  }
  auto excluded = [&](const std::string& id) {
    return std::find(options.exclude.begin(), options.exclude.end(), id) != options.exclude.end();
  };
  const bool had_excluded_only =
      !candidates.empty() && std::all_of(candidates.begin(), candidates.end(), excluded);
  std::vector<std::string> filtered;
  for (const std::string& id : candidates) {
    if (excluded(id)) continue;
    const Object& object = *scene.Find(id);
    if (!colors.empty() && std::find(colors.begin(), colors.end(), object.color) == colors.end())
      continue;
    bool tagged = true;
    for (const std::string& tag : tags) {
      if (std::find(object.tags.begin(), object.tags.end(), tag) == object.tags.end())
        tagged = false;
    }
    if (!tagged) continue;
    filtered.push_back(id);
  }
  if (filtered.empty()) {
    // "the red cube" for red_cube when the scene gives it another colour: its id said so.
    std::string said;
    for (const std::string& w : words) {
      if (!kArticles.count(w)) AppendWord(said, w);
    }
    for (const Object& object : scene.objects) {
      if (object.is_custom() && IdWords(object) == said && !excluded(object.id)) {
        ReferenceMatch match;
        match.ids = {object.id};
        match.phrase = shown;
        return match;
      }
    }
    if (had_excluded_only) return unknown(": the only " + what + " is the object being placed");
    std::string description = Join(colors, 0, colors.size(), ' ');
    if (!tags.empty())
      AppendWord(description, Join(tags, 0, tags.size(), ' '));
    AppendWord(description, what);
    // "the green one" with nothing green: a missing object, not words that fit nothing.
    const bool colour_as_thing = !head && !generic && !words.empty() &&
                                 lexicon.ColorNamed(words.back()) &&
                                 lexicon.IsThingNoun(words.back());  // "the lime"
    if ((!colors.empty() || !tags.empty()) && !colour_as_thing) {
      return ReferenceError(ReferenceError::Kind::kMissing, shown, scene_names->scene_ids,
                           "there is no " + description + " on the table");
    }
    return unknown(": there is no " + description);
  }
  const Object* to = options.nearest_to.empty() ? nullptr : scene.Find(options.nearest_to);
  if (nearest && to && filtered.size() > 1) {
    const Point2 from = to->FootprintCentroid();
    filtered = {*std::min_element(filtered.begin(), filtered.end(),
                                  [&](const std::string& a, const std::string& b) {
                                    return (scene.Find(a)->FootprintCentroid() - from).norm() <
                                           (scene.Find(b)->FootprintCentroid() - from).norm();
                                  })};
    group = false;
  } else if (selector != Selector::kNone) {
    filtered = ApplySelector(scene, filtered, selector);
    group = false;
  }
  if (!group && filtered.size() > 1) {
    return ReferenceError(ReferenceError::Kind::kAmbiguous, shown, filtered,
                         "reference '" + shown + "' is ambiguous: it could be " +
                             JoinList(filtered) + " (name one by id, or say e.g. 'the leftmost " +
                             what + "')");
  }
  ReferenceMatch match;
  match.ids = std::move(filtered);
  match.group = group && match.ids.size() > 1;
  match.phrase = shown;
  return match;
}

const OrError<ReferenceMatch>& LookUpCache::LookUp(const Scene& scene, std::string_view phrase,
                                                    const ResolveOptions& options,
                                                    std::string_view scene_tag) {
  // Each part with its length: a phrase may hold any byte.
  std::string key;
  key.reserve(phrase.size() + 64);
  auto add = [&](std::string_view part) {
    key += std::to_string(part.size());
    key += ':';
    key += part;
  };
  add(phrase);
  for (const std::string& id : options.exclude) add(id);
  key += '|';
  add(options.nearest_to);
  add(scene_tag);
  add(std::to_string(reinterpret_cast<std::uintptr_t>(options.lexicon)));
  auto hit = answers_.find(key);
  if (hit == answers_.end())
    hit = answers_.emplace(key, LookUpReference(scene, phrase, options)).first;
  return hit->second;
}

ReferenceMatch ResolveReference(const Scene& scene, std::string_view phrase,
                                const ResolveOptions& options) {
  return ValueOrThrow(LookUpReference(scene, phrase, options));
}

}  // namespace placewise::language
