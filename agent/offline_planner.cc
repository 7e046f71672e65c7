#include "agent/offline_planner.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <set>

#include "language/location.h"
#include "constraints/placement_problem.h"
#include "scene/names.h"
#include "language/reference.h"

// How the offline planner reads a command.
//
// The text becomes lower-case tokens, punctuation kept. It is cut into clauses at strong
// separators ("then", "after that", ";", ".") and at "and" / "," when a new verb or task
// follows, so "between the apple and the orange" stays whole; "but first X" moves X before the
// clause it follows. A clause is a task of the library ("make a bowl of fruits") or a verb with
// an object and maybe a location: "put the banana on the plate" is read by trying every split
// of the words after the verb into an object phrase (resolved in the scene) and a location (the
// phrase grammar), shortest object first. Object phrases go through language::ResolveReference,
// plus three forms it does not know: pronouns ("it"), similarity ("an object similar to the
// banana in colour") and spatial descriptions ("the object to the right of the banana"), which
// are checked with the constraint predicates on the objects where they stand. Plural phrases
// ("the fruits") become one move per object.
//
// While acting, each intent becomes the next tool call from the state of the world (pick what
// is not held, place what is), and each task's goals are recomputed from the scene after every
// step, so the plan follows what really happened.
namespace placewise::agent {
namespace {

// The intent index of a move that makes room (not one of the command's intents).
constexpr std::size_t kDetour = static_cast<std::size_t>(-1);

using Tokens = std::vector<std::string>;

// ---- Tokens -------------------------------------------------------------------------------

Tokens Tokenize(const std::string& text) {
  Tokens out;
  std::string word;
  auto flush = [&] {
    if (!word.empty()) out.push_back(word);
    word.clear();
  };
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '_' || c == '\'' || c == '-' ||
        static_cast<unsigned char>(c) >= 0x80) {
      word.push_back(static_cast<char>(std::tolower(u)));
    } else {
      flush();
      if (c == ',' || c == ';' || c == '.' || c == '!' || c == '?')
        out.emplace_back(1, c == '!' || c == '?' ? '.' : c);
    }
  }
  flush();
  return out;
}

std::string Join(const Tokens& tokens, std::size_t begin, std::size_t end) {
  std::string out;
  for (std::size_t i = begin; i < end && i < tokens.size(); ++i) {
    if (!out.empty()) out += ' ';
    out += tokens[i];
  }
  return out;
}

bool Has(const Tokens& t, std::initializer_list<const char*> words) {
  for (const std::string& token : t) {
    for (const char* w : words) {
      if (token == w) return true;
    }
  }
  return false;
}

// Index of the phrase (space-separated words) in t at or after `from`, or npos.
std::size_t Find(const Tokens& t, const std::string& phrase, std::size_t from = 0) {
  const Tokens words = Tokenize(phrase);
  if (words.empty() || t.size() < words.size()) return std::string::npos;
  for (std::size_t i = from; i + words.size() <= t.size(); ++i) {
    if (std::equal(words.begin(), words.end(), t.begin() + static_cast<std::ptrdiff_t>(i)))
      return i;
  }
  return std::string::npos;
}

bool StartsWith(const Tokens& t, std::size_t at, const std::string& phrase) {
  return Find(t, phrase, at) == at;
}

// ---- Verbs and tasks ------------------------------------------------------------------------

enum class Verb { kNone, kPick, kMove, kGive, kRelease };

struct VerbForm {
  const char* words;
  Verb verb;
};

// Longest forms first.
const std::vector<VerbForm>& VerbForms() {
  static const std::vector<VerbForm> forms = {
      {"pick up", Verb::kPick},     {"lift up", Verb::kPick},     {"let go of", Verb::kRelease},
      {"put down", Verb::kRelease}, {"set down", Verb::kRelease}, {"place down", Verb::kRelease},
      {"pick", Verb::kPick},        {"grab", Verb::kPick},        {"grasp", Verb::kPick},
      {"take", Verb::kPick},        {"lift", Verb::kPick},        {"get", Verb::kPick},
      {"place", Verb::kMove},       {"put", Verb::kMove},         {"move", Verb::kMove},
      {"set", Verb::kMove},         {"bring", Verb::kMove},       {"position", Verb::kMove},
      {"transfer", Verb::kMove},    {"relocate", Verb::kMove},    {"stack", Verb::kMove},
      {"lay", Verb::kMove},         {"slide", Verb::kMove},       {"shift", Verb::kMove},
      {"drop", Verb::kMove},        {"give", Verb::kGive},        {"hand", Verb::kGive},
      {"pass", Verb::kGive},        {"release", Verb::kRelease},
  };
  return forms;
}

// Words before a command that say nothing: "please", "could you", "robot".
const std::vector<const char*>& Politeness() {
  static const std::vector<const char*> words = {"please",
                                                 "could you",
                                                 "can you",
                                                 "would you",
                                                 "will you",
                                                 "i want you to",
                                                 "i'd like you to",
                                                 "i would like you to",
                                                 "you should",
                                                 "robot",
                                                 "hey",
                                                 "now",
                                                 "kindly",
                                                 "go ahead and",
                                                 "just",
                                                 "also"};
  return words;
}

std::size_t SkipPoliteness(const Tokens& t, std::size_t at) {
  bool moved = true;
  while (moved && at < t.size()) {
    moved = false;
    if (t[at] == "," || t[at] == ".") {
      ++at;
      moved = true;
      continue;
    }
    for (const char* phrase : Politeness()) {
      if (StartsWith(t, at, phrase)) {
        at += Tokenize(phrase).size();
        moved = true;
        break;
      }
    }
  }
  return at;
}

std::pair<Verb, std::size_t> VerbAt(const Tokens& t, std::size_t at) {
  for (const VerbForm& form : VerbForms()) {
    if (StartsWith(t, at, form.words)) return {form.verb, at + Tokenize(form.words).size()};
  }
  return {Verb::kNone, at};
}

// The tasks, with what a clause must say to name them.
struct TaskMatcher {
  TaskSpec spec;
  std::function<bool(const Tokens&)> matches;
};

bool HasAny(const Tokens& t, std::initializer_list<const char*> words) { return Has(t, words); }

const std::vector<TaskMatcher>& TaskMatchers() {
  static const std::vector<TaskMatcher> matchers = {
      {{"make a bowl of fruits", "make a bowl of fruits"},
       [](const Tokens& t) {
         return (Find(t, "bowl of fruit") != std::string::npos ||
                 Find(t, "bowl of fruits") != std::string::npos ||
                 Find(t, "fruit bowl") != std::string::npos) &&
                !HasAny(t, {"clear"});
       }},
      {{"create a citrus display", "create a citrus display"},
       [](const Tokens& t) {
         return HasAny(t, {"citrus"}) &&
                HasAny(t, {"display", "show", "showcase", "arrange", "arrangement"});
       }},
      {{"prepare breakfast", "prepare breakfast"},
       [](const Tokens& t) { return HasAny(t, {"breakfast"}); }},
      {{"set the table", "set the table"},
       [](const Tokens& t) {
         return Find(t, "set the table") != std::string::npos ||
                Find(t, "lay the table") != std::string::npos ||
                Find(t, "set up the table") != std::string::npos ||
                Find(t, "table setting") != std::string::npos;
       }},
      {{"stack up the dishes", "stack up the dishes"},
       [](const Tokens& t) {
         return HasAny(t, {"stack", "pile"}) &&
                HasAny(t, {"dishes", "dish", "plates", "crockery", "tableware"});
       }},
      {{"make a salty snack", "make a salty snack"},
       [](const Tokens& t) {
         return HasAny(t, {"salty", "savoury", "savory"}) && HasAny(t, {"snack", "snacks"});
       }},
      {{"clear the table", "clear the table of fruits"},
       [](const Tokens& t) {
         return HasAny(t, {"clear", "tidy"});
       }},
      {{"put everything away to one side", "put everything away to one side"},
       [](const Tokens& t) {
         return HasAny(t, {"everything", "all"}) && HasAny(t, {"side", "aside", "away"}) &&
                !HasAny(t, {"clear"});
       }},
  };
  return matchers;
}

// ---- Object phrases -----------------------------------------------------------------------

struct ObjectRef {
  std::vector<std::string> ids;
  bool group = false;
};

const std::set<std::string> kPronouns = {"it",    "that", "this",     "them",    "those",
                                         "these", "one",  "that one", "this one"};

// The objects of the scene for which the constraints hold where they stand.
std::vector<std::string> Satisfying(const scene::Scene& scene,
                                    const std::vector<std::string>& candidates,
                                    const std::vector<constraints::Constraint>& relation) {
  std::vector<std::pair<double, std::string>> hits;
  for (const std::string& id : candidates) {
    std::vector<constraints::Constraint> set = relation;
    bool self = false;
    for (const constraints::Constraint& c : set) {
      self = self || std::find(c.reference.begin(), c.reference.end(), id) != c.reference.end();
    }
    if (self) continue;
    try {
      const auto checks =
          constraints::CheckInScene(scene, constraints::ConstraintSet::For(id, set));
      double margin = std::numeric_limits<double>::infinity();
      bool holds = true;
      for (const auto& check : checks) {
        holds = holds && check.holds;
        margin = std::min(margin, check.margin);
      }
      if (holds) hits.emplace_back(-margin, id);
    } catch (const scene::InputError&) {
    }
  }
  std::stable_sort(hits.begin(), hits.end());
  std::vector<std::string> out;
  for (const auto& [score, id] : hits) out.push_back(id);
  return out;
}

class ObjectResolver {
 public:
  ObjectResolver(const scene::Scene& scene, std::string last)
      : scene_(scene), last_(std::move(last)) {}

  // Resolves tokens [begin, end) to objects; throws language::ReferenceError / scene::InputError.
  // A list ("the apple and the orange", "the plum, the lemon and the apple") is every object it
  // names, when no single reference reads the whole phrase.
  ObjectRef Resolve(const Tokens& t, std::size_t begin, std::size_t end) const {
    try {
      return ResolveOne(t, begin, end);
    } catch (const scene::InputError&) {
      std::vector<std::size_t> cuts;
      for (std::size_t i = begin + 1; i + 1 < end; ++i) {
        if (t[i] == "and" || t[i] == ",") cuts.push_back(i);
      }
      if (cuts.empty()) throw;
      ObjectRef all{{}, true};
      std::size_t from = begin;
      cuts.push_back(end);
      for (const std::size_t cut : cuts) {
        std::size_t to = cut;
        if (to > from && t[to - 1] == ",") --to;  // "the plum, and the lemon"
        if (from < to && t[from] == "and") ++from;
        if (from >= to) {
          from = cut + 1;
          continue;
        }
        const ObjectRef part = ResolveOne(t, from, to);
        for (const std::string& id : part.ids) {
          if (std::find(all.ids.begin(), all.ids.end(), id) == all.ids.end()) all.ids.push_back(id);
        }
        from = cut + 1;
      }
      return all;
    }
  }

 private:
  ObjectRef ResolveOne(const Tokens& t, std::size_t begin, std::size_t end) const {
    const std::string text = Join(t, begin, end);
    if (text.empty()) throw scene::InputError("object", "no object named");
    if (kPronouns.count(text)) {
      if (scene_.held) return {{scene_.held->id}, false};
      if (!last_.empty()) return {{last_}, false};
      throw scene::InputError("object", "'" + text + "' refers to nothing yet");
    }
    if (scene_.held && (text == scene_.held->id || text == scene::Lowercase(scene_.held->name) ||
                        text == "the " + scene::Lowercase(scene_.held->name))) {
      return {{scene_.held->id}, false};
    }
    if (auto similar = Similar(t, begin, end)) return *similar;
    if (auto spatial = Spatial(t, begin, end)) return *spatial;
    // "a fruit", "any apple", "one of the fruits": one of them.
    const bool indefinite = t[begin] == "a" || t[begin] == "an" || t[begin] == "any" ||
                            t[begin] == "some" || StartsWith(t, begin, "one of");
    const language::ReferenceMatch match = language::ResolveReference(scene_, text, {});
    if (indefinite && match.ids.size() > 1) return {{match.ids.front()}, false};
    // "the fruit" with several fruits on the table: which one? ("the fruits", "all the fruit"
    // and "both" mean the group.)
    const std::string& noun = t[end - 1];
    const bool plural = noun.size() > 2 && noun.back() == 's';
    const bool collective =
        Has(Tokens(t.begin() + static_cast<std::ptrdiff_t>(begin),
                   t.begin() + static_cast<std::ptrdiff_t>(end)),
            {"all", "every", "each", "both", "other", "others", "everything"}) ||
        // Mass nouns that are not also count nouns: "the canned food", "the crockery".
        (match.group && (noun == "food" || noun == "goods" || noun == "crockery" ||
                         noun == "tableware" || noun == "supplies"));
    if (match.ids.size() > 1 && !plural && !collective) {
      throw language::ReferenceError(language::ReferenceError::Kind::kAmbiguous, text, match.ids,
                                  "'" + text + "' names " + std::to_string(match.ids.size()) +
                                      " objects: " + scene::JoinList(match.ids) +
                                      "; say which one");
    }
    return {match.ids, match.group};
  }

 private:
  // "an object similar to the banana in colour", "something the same colour as the apple".
  std::optional<ObjectRef> Similar(const Tokens& t, std::size_t begin, std::size_t end) const {
    std::size_t at = Find(t, "similar to", begin);
    std::size_t skip = 2;
    if (at == std::string::npos || at + skip > end) {
      at = Find(t, "same", begin);
      skip = 1;
      if (at == std::string::npos || at + skip > end) return std::nullopt;
    }
    const Tokens tail(t.begin() + static_cast<std::ptrdiff_t>(at + skip),
                      t.begin() + static_cast<std::ptrdiff_t>(end));
    std::string property = "colour";
    Tokens reference_words;
    for (std::size_t i = 0; i < tail.size(); ++i) {
      const std::string& w = tail[i];
      if (w == "colour" || w == "color" || w == "colours" || w == "colors") {
        property = "colour";
      } else if (w == "shape" || w == "form") {
        property = "shape";
      } else if (w == "size") {
        property = "size";
      } else if (w == "kind" || w == "type" || w == "category" || w == "sort") {
        property = "category";
      } else if (w == "in" || w == "by" || w == "as" || w == "of" || w == "with") {
        continue;
      } else {
        reference_words.push_back(w);
      }
    }
    const ObjectRef reference = Resolve(reference_words, 0, reference_words.size());
    if (reference.ids.size() != 1) return std::nullopt;
    const scene::Object& r = *scene_.Find(reference.ids.front());
    std::vector<std::pair<double, std::string>> hits;
    for (const scene::Object& o : scene_.objects) {
      if (o.id == r.id) continue;
      bool alike = false;
      if (property == "colour") alike = !o.color.empty() && o.color == r.color;
      if (property == "shape") alike = o.shape.kind == r.shape.kind;
      if (property == "size") {
        const double a = scene::Area(o.model->footprint);
        const double b = scene::Area(r.model->footprint);
        alike = std::abs(a - b) <= 0.3 * std::max(a, b);
      }
      if (property == "category") {
        for (const std::string& c : o.categories) alike = alike || r.HasCategory(c);
      }
      if (alike) hits.emplace_back((o.FootprintCentroid() - r.FootprintCentroid()).norm(), o.id);
    }
    if (hits.empty()) {
      throw language::ReferenceError(language::ReferenceError::Kind::kUnknown, Join(t, begin, end),
                                  scene_.ids(),
                                  "no object is similar to " + r.id + " in " + property);
    }
    std::stable_sort(hits.begin(), hits.end());
    return ObjectRef{{hits.front().second}, false};
  }

  // "the object to the right of the banana", "the fruit left of the red object".
  std::optional<ObjectRef> Spatial(const Tokens& t, std::size_t begin, std::size_t end) const {
    for (std::size_t split = begin + 1; split < end; ++split) {
      std::size_t relation_start = split;
      if (t[split] == "that" || t[split] == "which") {
        relation_start = split + 1;
        if (relation_start < end && (t[relation_start] == "is" || t[relation_start] == "are"))
          ++relation_start;
      }
      if (relation_start >= end) continue;
      const std::string relation_text = Join(t, relation_start, end);
      constraints::ConstraintSet relation;
      try {
        relation = language::ParsePlacementPhrase(relation_text, scene_, "__described_object__");
      } catch (const scene::InputError&) {
        continue;
      }
      bool spatial = !relation.constraints.empty();
      for (const auto& c : relation.constraints) {
        spatial = spatial && c.relation != constraints::Relation::kInRegion;
      }
      if (!spatial) continue;
      std::vector<std::string> heads;
      const std::string head = Join(t, begin, split);
      const Tokens head_words(t.begin() + static_cast<std::ptrdiff_t>(begin),
                              t.begin() + static_cast<std::ptrdiff_t>(split));
      if (head_words.size() == 2 && (head_words[1] == "object" || head_words[1] == "thing" ||
                                     head_words[1] == "one" || head_words[1] == "item")) {
        heads = scene_.ids();
      } else {
        try {
          heads = language::ResolveReference(scene_, head + "s", {}).ids;
        } catch (const scene::InputError&) {
          try {
            heads = language::ResolveReference(scene_, head, {}).ids;
          } catch (const language::ReferenceError& e) {
            if (e.kind() != language::ReferenceError::Kind::kAmbiguous) throw;
            heads = e.candidates();
          }
        }
      }
      const std::vector<std::string> found = Satisfying(scene_, heads, relation.constraints);
      if (found.empty()) {
        throw language::ReferenceError(language::ReferenceError::Kind::kUnknown, Join(t, begin, end),
                                    scene_.ids(), "no object is " + relation_text);
      }
      return ObjectRef{{found.front()}, false};
    }
    return std::nullopt;
  }

  const scene::Scene& scene_;
  std::string last_;
};

// ---- Clauses --------------------------------------------------------------------------------

bool StartsCommand(const Tokens& t, std::size_t at) {
  at = SkipPoliteness(t, at);
  if (at >= t.size()) return false;
  if (VerbAt(t, at).first != Verb::kNone) return true;
  for (const char* word :
       {"make", "create", "prepare", "clear", "tidy", "set", "stack", "build", "arrange", "fill"}) {
    if (t[at] == word) return true;
  }
  return false;
}

// Cuts a command into clauses, in the order they are to be done.
std::vector<Tokens> Clauses(const Tokens& t) {
  std::vector<std::pair<Tokens, bool>> clauses;  // (words, goes before the previous one)
  Tokens current;
  bool before_previous = false;
  auto flush = [&] {
    if (!current.empty()) clauses.emplace_back(current, before_previous);
    current.clear();
    before_previous = false;
  };
  for (std::size_t i = 0; i < t.size();) {
    if (t[i] == ";" || t[i] == ".") {
      flush();
      ++i;
      continue;
    }
    if (StartsWith(t, i, "but first") || StartsWith(t, i, "before that") ||
        StartsWith(t, i, "but before that")) {
      flush();
      before_previous = true;
      i += StartsWith(t, i, "but before that") ? 3 : 2;
      continue;
    }
    bool cut = false;
    for (const char* strong : {"and then", "after that", "and after that", "afterwards", "then",
                               "next", "finally", "lastly", "after which"}) {
      if (StartsWith(t, i, strong)) {
        const std::size_t length = Tokenize(strong).size();
        if (strong == std::string("next") && !StartsCommand(t, i + 1)) continue;
        flush();
        i += length;
        cut = true;
        break;
      }
    }
    if (cut) continue;
    if ((t[i] == "and" || t[i] == ",") && StartsCommand(t, i + 1)) {
      flush();
      ++i;
      continue;
    }
    if (current.empty() &&
        (t[i] == "first" || t[i] == "firstly" || t[i] == "to" || t[i] == "start" || t[i] == "by")) {
      if (t[i] == "start" && i + 1 < t.size() && t[i + 1] == "by") ++i;
      ++i;
      continue;
    }
    current.push_back(t[i]);
    ++i;
  }
  flush();
  std::vector<Tokens> out;
  for (auto& [words, before] : clauses) {
    if (before && !out.empty()) {
      out.insert(out.end() - 1, words);
    } else {
      out.push_back(words);
    }
  }
  return out;
}

struct ClauseResult {
  std::vector<Intent> intents;
  std::string refusal;
  bool understood = true;
  std::string mentioned;  // last object named, for "it"
};

// "give me X", "give X to me", "hand X over".
std::string GiveWhere() { return "in front of me"; }

ClauseResult ParseVerbClause(const Tokens& t, std::size_t at, Verb verb, const scene::Scene& scene,
                             const std::string& last) {
  ClauseResult out;
  const ObjectResolver resolver(scene, last);
  std::size_t end = t.size();
  // Trailing words that carry nothing: "please", "for me", "up" / "down" after the object.
  // Trailing words that add nothing: "please", "too", "as well", "as far from X as you can".
  for (bool trimmed = true; trimmed && end > at;) {
    trimmed = false;
    for (const char* tail : {"please", ",", "now", "too", "also", "again", "as well", "as you can",
                             "as possible", "as you are able", "as it goes"}) {
      const std::size_t n = Tokenize(tail).size();
      if (end >= at + n + 1 && StartsWith(t, end - n, tail)) {
        end -= n;
        trimmed = true;
        break;
      }
    }
  }
  if (verb == Verb::kGive) {
    if (at < end && t[at] == "me") ++at;
    if (end >= at + 2 && t[end - 2] == "to" && (t[end - 1] == "me" || t[end - 1] == "us")) end -= 2;
    if (end > at && t[end - 1] == "over") --end;
  }
  if (verb == Verb::kPick && end > at && t[end - 1] == "up") --end;
  bool down = false;
  if ((verb == Verb::kMove || verb == Verb::kRelease) && end > at && t[end - 1] == "down") {
    --end;
    down = true;
  }
  if (at >= end) {
    if (verb == Verb::kRelease || down) {
      out.intents.push_back({Intent::Kind::kRelease, "", "", "", ""});
      return out;
    }
    out.understood = false;
    return out;
  }

  auto add_objects = [&](const ObjectRef& ref, const std::string& where) {
    for (const std::string& id : ref.ids) {
      Intent intent;
      intent.object = id;
      intent.where = where;
      if (verb == Verb::kPick) {
        intent.kind = Intent::Kind::kPick;
      } else if (verb == Verb::kRelease || (where.empty() && down)) {
        intent.kind = Intent::Kind::kRelease;
      } else {
        intent.kind = Intent::Kind::kMove;
      }
      out.intents.push_back(intent);
      out.mentioned = id;
    }
  };

  if (verb == Verb::kPick || verb == Verb::kRelease || verb == Verb::kGive || down) {
    const ObjectRef ref = resolver.Resolve(t, at, end);
    if (verb == Verb::kGive) {
      for (const std::string& id : ref.ids) {
        language::ParsePlacementPhrase(GiveWhere(), scene, id);  // validates the phrase
        out.intents.push_back({Intent::Kind::kMove, id, GiveWhere(), "", ""});
        out.mentioned = id;
      }
      return out;
    }
    if (verb == Verb::kRelease) {
      if (ref.ids.size() != 1 || !scene.held || scene.held->id != ref.ids.front()) {
        // Putting down what is on the table already: nothing to do.
        out.mentioned = ref.ids.empty() ? "" : ref.ids.front();
      }
      out.intents.push_back({Intent::Kind::kRelease, "", "", "", ""});
      return out;
    }
    add_objects(ref, "");
    return out;
  }

  // Move: the object phrase, then the location; the shortest object phrase that leaves a
  // location the grammar reads.
  std::optional<scene::InputError> reference_problem;
  for (std::size_t split = at + 1; split < end; ++split) {
    ObjectRef ref;
    try {
      ref = resolver.Resolve(t, at, split);
    } catch (const language::ReferenceError& e) {
      if (e.kind() == language::ReferenceError::Kind::kAmbiguous && !reference_problem)
        reference_problem = e;
      continue;
    } catch (const scene::InputError&) {
      continue;
    }
    if (ref.ids.empty()) continue;
    const std::string where = Join(t, split, end);
    try {
      for (const std::string& id : ref.ids) language::ParsePlacementPhrase(where, scene, id);
    } catch (const language::ReferenceError& e) {
      if (!reference_problem) reference_problem = e;
      continue;
    } catch (const scene::InputError&) {
      continue;
    }
    add_objects(ref, where);
    return out;
  }
  if (reference_problem) {
    out.refusal = reference_problem->message();
    return out;
  }
  // "move the banana" with no location: put it down somewhere else free.
  try {
    const ObjectRef ref = resolver.Resolve(t, at, end);
    // "stack the plate and the bowl": one on another, the largest support at the bottom.
    if (at > 0 && (t[at - 1] == "stack" || t[at - 1] == "pile") && ref.ids.size() >= 2) {
      std::vector<const scene::Object*> pile;
      for (const std::string& id : ref.ids) pile.push_back(scene.Find(id));
      if (std::find(pile.begin(), pile.end(), nullptr) == pile.end()) {
        std::stable_sort(
            pile.begin(), pile.end(), [](const scene::Object* a, const scene::Object* b) {
              if (a->is_support() != b->is_support()) return a->is_support();
              return scene::Area(a->model->footprint) > scene::Area(b->model->footprint);
            });
        for (std::size_t i = 1; i < pile.size(); ++i) {
          const scene::Object* below = pile[i - 1];
          add_objects({{pile[i]->id}, false},
                      (below->is_support() ? "on top of " : "inside ") + below->id);
        }
        return out;
      }
    }
    add_objects(ref, "anywhere");
    return out;
  } catch (const language::ReferenceError& e) {
    out.refusal = e.message();
  } catch (const scene::InputError&) {
    out.understood = false;
  }
  return out;
}

ClauseResult ParseClause(const Tokens& words, const scene::Scene& scene, const std::string& last) {
  const std::size_t at = SkipPoliteness(words, 0);
  const Tokens t(words.begin() + static_cast<std::ptrdiff_t>(at), words.end());
  ClauseResult out;
  if (t.empty()) {
    out.understood = false;
    return out;
  }
  const auto [verb, after] = VerbAt(t, 0);
  // Tasks first, unless the clause is a plain verb command with a location the grammar reads.
  std::optional<ClauseResult> as_verb;
  if (verb != Verb::kNone) {
    try {
      as_verb = ParseVerbClause(t, after, verb, scene, last);
    } catch (const language::ReferenceError& e) {
      ClauseResult refused;
      refused.refusal = e.message();
      as_verb = refused;
    } catch (const scene::InputError&) {
      ClauseResult unknown;
      unknown.understood = false;
      as_verb = unknown;
    }
    if (as_verb->understood && as_verb->refusal.empty()) return *as_verb;
    // "put the apple on the plate and the orange in the bowl": the verb serves both halves, each
    // with a location of its own.
    for (std::size_t k = after + 2; k + 2 < t.size(); ++k) {
      if (t[k] != "and" && t[k] != ",") continue;
      Tokens right(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(after));
      right.insert(right.end(), t.begin() + static_cast<std::ptrdiff_t>(k + 1), t.end());
      if (right.size() > after && right[after] == "and") right.erase(right.begin() + after);
      try {
        ClauseResult first =
            ParseVerbClause(Tokens(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(k)), after,
                            verb, scene, last);
        const ClauseResult second = ParseVerbClause(right, after, verb, scene, first.mentioned);
        const auto located = [](const ClauseResult& r) {
          return r.understood && r.refusal.empty() && !r.intents.empty() &&
                 std::all_of(r.intents.begin(), r.intents.end(), [](const Intent& i) {
                   return i.kind != Intent::Kind::kMove ||
                          (!i.where.empty() && i.where != "anywhere");
                 });
        };
        if (!located(first) || !located(second)) continue;
        first.intents.insert(first.intents.end(), second.intents.begin(), second.intents.end());
        first.mentioned = second.mentioned;
        return first;
      } catch (const scene::InputError&) {
        continue;
      }
    }
  }
  for (const TaskMatcher& matcher : TaskMatchers()) {
    if (!matcher.matches(t)) continue;
    Intent intent;
    intent.kind = Intent::Kind::kTask;
    intent.task = matcher.spec.name;
    // What "clear the table of X" / "clear X from the table" / "to the right side" names.
    if (matcher.spec.name == "clear the table") {
      std::size_t of = Find(t, "of");
      if (of != std::string::npos) {
        intent.option = Join(t, of + 1, t.size());
      } else {
        std::size_t from = Find(t, "from");
        if (from == std::string::npos) from = Find(t, "off");
        std::size_t start = 1;
        if (start < t.size() && (t[start] == "away" || t[start] == "up" || t[start] == "off"))
          ++start;
        if (from != std::string::npos && from > start) intent.option = Join(t, start, from);
      }
    }
    if (matcher.spec.name == "put everything away to one side") {
      intent.option = Has(t, {"right"}) ? "right" : "left";
      if (Has(t, {"my"})) intent.option += " user";
    }
    out.intents.push_back(intent);
    return out;
  }
  if (as_verb) return *as_verb;
  out.understood = false;
  return out;
}

// ---- Tasks ----------------------------------------------------------------------------------

std::vector<const scene::Object*> WithCategory(const scene::Scene& scene,
                                               const std::string& category) {
  std::vector<const scene::Object*> out;
  for (const scene::Object& o : scene.objects) {
    if (o.HasCategory(category)) out.push_back(&o);
  }
  return out;
}

const scene::Object* FirstOfClass(const scene::Scene& scene, const std::string& class_id) {
  for (const scene::Object& o : scene.objects) {
    if (o.class_id == class_id) return &o;
  }
  return nullptr;
}

// Whether `object` already is where `where` says.
bool Satisfied(const scene::Scene& scene, const std::string& object, const std::string& where) {
  if (!scene.Find(object)) return false;
  try {
    return constraints::HoldsInScene(scene,
                                     language::ParsePlacementPhrase(where, scene, object));
  } catch (const scene::InputError&) {
    return false;
  }
}

void AddPending(TaskGoals& goals, const scene::Scene& scene, const std::string& object,
                const std::string& where) {
  if (!Satisfied(scene, object, where)) goals.pending.push_back({object, where});
}

// Objects resting on others first, so that nothing is picked up from under another.
std::vector<const scene::Object*> TopFirst(const scene::Scene& scene,
                                           std::vector<const scene::Object*> objects) {
  std::stable_sort(objects.begin(), objects.end(),
                   [&](const scene::Object* a, const scene::Object* b) {
                     return a->position.z() > b->position.z();
                   });
  (void)scene;
  return objects;
}

// The largest first (a container fills best that way), except that whatever rests on one of
// them goes before it, so that nothing is picked up from under another.
std::vector<const scene::Object*> LargestFirst(const scene::Scene& scene,
                                               std::vector<const scene::Object*> objects) {
  std::stable_sort(objects.begin(), objects.end(),
                   [](const scene::Object* a, const scene::Object* b) {
                     return scene::Area(a->Footprint()) > scene::Area(b->Footprint());
                   });
  std::vector<const scene::Object*> out;
  const std::function<void(const scene::Object*)> visit = [&](const scene::Object* o) {
    if (std::find(out.begin(), out.end(), o) != out.end()) return;
    for (const std::string& id : scene.ObjectsOn(o->id)) {
      for (const scene::Object* other : objects) {
        if (other->id == id) visit(other);
      }
    }
    out.push_back(o);
  };
  for (const scene::Object* o : objects) visit(o);
  return out;
}

TaskGoals BowlOfFruits(const scene::Scene& scene) {
  TaskGoals goals;
  const scene::Object* bowl = FirstOfClass(scene, "024_bowl");
  if (!bowl) {
    for (const scene::Object& o : scene.objects) {
      if (o.is_container() && o.HasCategory("dish")) bowl = &o;
    }
  }
  if (!bowl) {
    goals.refusal = "there is no bowl on the table";
    return goals;
  }
  const auto fruits = WithCategory(scene, "fruit");
  if (fruits.empty() && !(scene.held && scene.held->HasCategory("fruit"))) {
    goals.refusal = "there is no fruit on the table";
    return goals;
  }
  goals.summary = "made a bowl of fruits in " + bowl->id;
  if (scene.held && scene.held->HasCategory("fruit"))
    goals.pending.push_back({scene.held->id, "inside " + bowl->id});
  for (const scene::Object* f : LargestFirst(scene, fruits))
    AddPending(goals, scene, f->id, "inside " + bowl->id);
  return goals;
}

TaskGoals CitrusDisplay(const scene::Scene& scene) {
  TaskGoals goals;
  const auto citrus = WithCategory(scene, "citrus");
  if (citrus.empty()) {
    goals.refusal = "there are no citrus fruits on the table";
    return goals;
  }
  const scene::Object* plate = FirstOfClass(scene, "029_plate");
  if (plate) {
    goals.summary = "arranged the citrus fruits on " + plate->id;
    for (const scene::Object* c : citrus) AddPending(goals, scene, c->id, "on top of " + plate->id);
  } else {
    // The one nearest the middle of the table stays; the others gather next to it.
    const auto anchor = std::min_element(
        citrus.begin(), citrus.end(), [](const scene::Object* a, const scene::Object* b) {
          return a->FootprintCentroid().norm() < b->FootprintCentroid().norm();
        });
    goals.summary = "arranged the citrus fruits around " + (*anchor)->id;
    for (const scene::Object* c : citrus) {
      if (c != *anchor) AddPending(goals, scene, c->id, "next to " + (*anchor)->id);
    }
  }
  return goals;
}

TaskGoals Breakfast(const scene::Scene& scene, bool food) {
  TaskGoals goals;
  const scene::Object* plate = FirstOfClass(scene, "029_plate");
  if (!plate) {
    goals.refusal = std::string("there is no plate to ") +
                    (food ? "prepare breakfast on" : "set the table with");
    return goals;
  }
  const std::string frame = food ? "" : " from my side";
  if (!food) AddPending(goals, scene, plate->id, "at the front of the table from my side");
  if (const scene::Object* bowl = FirstOfClass(scene, "024_bowl")) {
    AddPending(goals, scene, bowl->id, "to the left of " + plate->id + frame);
  }
  if (const scene::Object* mug = FirstOfClass(scene, "025_mug")) {
    AddPending(goals, scene, mug->id, "to the right of " + plate->id + frame);
  }
  if (food) {
    const scene::Object* fruit = FirstOfClass(scene, "011_banana");
    const auto fruits = WithCategory(scene, "fruit");
    if (!fruit && !fruits.empty()) fruit = fruits.front();
    if (fruit) AddPending(goals, scene, fruit->id, "on top of " + plate->id);
    if (!fruit && !FirstOfClass(scene, "024_bowl") && !FirstOfClass(scene, "025_mug")) {
      goals.refusal = "there is nothing for breakfast on the table besides the plate";
      return goals;
    }
    goals.summary = "prepared breakfast around " + plate->id;
  } else {
    goals.summary = "set the table around " + plate->id;
  }
  return goals;
}

TaskGoals StackDishes(const scene::Scene& scene) {
  TaskGoals goals;
  auto dishes = WithCategory(scene, "dish");
  if (dishes.size() < 2) {
    goals.refusal =
        dishes.empty() ? "there are no dishes on the table" : "there is only one dish on the table";
    return goals;
  }
  // The largest support is the base; plates before bowls on top of it.
  std::stable_sort(dishes.begin(), dishes.end(),
                   [](const scene::Object* a, const scene::Object* b) {
                     if (a->is_support() != b->is_support()) return a->is_support();
                     return scene::Area(a->model->footprint) > scene::Area(b->model->footprint);
                   });
  if (!dishes.front()->is_support()) {
    goals.refusal = "none of the dishes has a flat top to stack on";
    return goals;
  }
  goals.summary = "stacked the dishes on " + dishes.front()->id;
  const scene::Object* below = dishes.front();
  for (std::size_t i = 1; i < dishes.size(); ++i) {
    const scene::Object* d = dishes[i];
    AddPending(goals, scene, d->id, (below->is_support() ? "on top of " : "inside ") + below->id);
    below = d;
  }
  return goals;
}

TaskGoals SaltySnack(const scene::Scene& scene) {
  TaskGoals goals;
  std::vector<const scene::Object*> salty;
  for (const scene::Object& o : scene.objects) {
    if (std::find(o.tags.begin(), o.tags.end(), "salty") != o.tags.end()) salty.push_back(&o);
  }
  if (salty.empty()) {
    goals.refusal = "there is nothing salty on the table";
    return goals;
  }
  const scene::Object* plate = FirstOfClass(scene, "029_plate");
  const scene::Object* bowl = FirstOfClass(scene, "024_bowl");
  if (!plate && !bowl) {
    goals.refusal = "there is no plate or bowl to serve the snack on";
    return goals;
  }
  const std::string where = plate ? "on top of " + plate->id : "inside " + bowl->id;
  goals.summary = "made a salty snack " + where;
  for (const scene::Object* s : salty) AddPending(goals, scene, s->id, where);
  return goals;
}

TaskGoals ClearTable(const scene::Scene& scene, const std::string& option) {
  TaskGoals goals;
  std::vector<const scene::Object*> targets;
  const std::string what = option.empty() ? "everything" : option;
  if (option.empty() || option == "everything" || option == "all" || option == "it all") {
    for (const scene::Object& o : scene.objects) targets.push_back(&o);
  } else {
    try {
      const language::ReferenceMatch match = language::ResolveReference(scene, option, {});
      for (const std::string& id : match.ids) targets.push_back(scene.Find(id));
    } catch (const scene::InputError& e) {
      goals.refusal = e.message();
      return goals;
    }
  }
  goals.summary = "cleared " + what + " to the left side of the table";
  for (const scene::Object* o : TopFirst(scene, targets)) {
    // What rests on something being cleared travels with it.
    const scene::Resting r = scene.RestingOn(*o);
    const bool carried = r.kind != scene::Resting::Kind::kTable &&
                         std::any_of(targets.begin(), targets.end(),
                                     [&](const scene::Object* t) { return t->id == r.id; });
    if (!carried) AddPending(goals, scene, o->id, "on the left side of the table");
  }
  return goals;
}

TaskGoals OneSide(const scene::Scene& scene, const std::string& option) {
  TaskGoals goals;
  const bool right = option.find("right") != std::string::npos;
  const bool user = option.find("user") != std::string::npos;
  const std::string where = std::string("on the ") + (right ? "right" : "left") +
                            " side of the table" + (user ? " from my side" : "");
  goals.summary = "put everything " + where.substr(3);
  std::vector<const scene::Object*> all;
  for (const scene::Object& o : scene.objects) all.push_back(&o);
  for (const scene::Object* o : TopFirst(scene, all)) {
    if (scene.RestingOn(*o).kind != scene::Resting::Kind::kTable) continue;
    AddPending(goals, scene, o->id, where);
  }
  if (scene.objects.empty()) goals.refusal = "the table is empty";
  return goals;
}

// Why `object` can never stand `where` in `scene` (not a support, a container too small), or "".
std::string StaticProblem(const scene::Scene& scene, const std::string& object,
                          const std::string& where) {
  try {
    const constraints::ConstraintSet set = language::ParsePlacementPhrase(where, scene, object);
    const constraints::PlacementProblem problem(scene, set);
    return problem.infeasibility() ? problem.infeasibility()->reason : "";
  } catch (const scene::InputError& e) {
    return e.message();
  }
}

// An object whose removal lets the held object's request `set` (no pose in `scene` as it is)
// hold: the nearest movable one to the place that is not a reference and not put there by this
// command; with where it goes.
std::optional<GoalItem> BlockerOf(const scene::Scene& scene, const constraints::ConstraintSet& set,
                                  const std::vector<std::string>& keep,
                                  const solver::PlacementSolver& solver) {
  std::vector<std::string> references;
  for (const constraints::Constraint& c : set.constraints) {
    references.insert(references.end(), c.reference.begin(), c.reference.end());
  }
  const scene::Object* anchor = references.empty() ? nullptr : scene.Find(references.front());
  const scene::Point2 target = anchor ? anchor->FootprintCentroid() : scene::Point2::Zero();
  std::vector<std::pair<double, const scene::Object*>> candidates;
  for (const scene::Object& o : scene.objects) {
    // On the table, or inside the container it should go into (an orange in the way of a banana).
    const scene::Resting resting = scene.RestingOn(o);
    const bool inside_reference =
        resting.kind == scene::Resting::Kind::kInside &&
        std::find(references.begin(), references.end(), resting.id) != references.end();
    if (!o.graspable || std::find(references.begin(), references.end(), o.id) != references.end() ||
        std::find(keep.begin(), keep.end(), o.id) != keep.end() || !scene.ObjectsOn(o.id).empty() ||
        (resting.kind != scene::Resting::Kind::kTable && !inside_reference)) {
      continue;
    }
    candidates.emplace_back((o.FootprintCentroid() - target).norm(), &o);
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  constexpr std::size_t kTries = 4;
  for (std::size_t i = 0; i < candidates.size() && i < kTries; ++i) {
    scene::Scene without = scene;
    const std::string id = candidates[i].second->id;
    without.objects.erase(std::find_if(without.objects.begin(), without.objects.end(),
                                       [&](const scene::Object& o) { return o.id == id; }));
    if (!solver.Solve(without, set).placed()) continue;
    return GoalItem{id, anchor ? "far from " + anchor->id : "anywhere"};
  }
  return std::nullopt;
}

// The object in the way of the held object going `where`, if one is.
std::optional<GoalItem> FindBlocker(const scene::Scene& scene, const std::string& where,
                                    const std::vector<std::string>& keep,
                                    const solver::PlacementSolver& solver) {
  if (!scene.held) return std::nullopt;
  constraints::ConstraintSet set;
  try {
    set = language::ParsePlacementPhrase(where, scene, scene.held->id);
  } catch (const scene::InputError&) {
    return std::nullopt;
  }
  // When there is room already, what failed was the arm (reach, the hand among neighbours):
  // moving an object away would not help.
  if (solver.Solve(scene, set).placed()) return std::nullopt;
  return BlockerOf(scene, set, keep, solver);
}

// Why no pose holds for `object` `where` — with it in the hand, and after moving any one object
// out of the way (BlockerOf) — or "" when one does (or the question cannot be asked).
std::string NoRoom(const scene::Scene& scene, const std::string& object, const std::string& where,
                   const std::vector<std::string>& keep, const solver::PlacementSolver& solver) {
  const scene::Object* o = scene.Find(object);
  if (!o || scene.held || where == "anywhere") return "";
  scene::Scene lifted = scene;
  lifted.held = *o;
  std::erase_if(lifted.objects, [&](const scene::Object& x) { return x.id == object; });
  constraints::ConstraintSet set;
  try {
    set = language::ParsePlacementPhrase(where, lifted, object);
  } catch (const scene::InputError&) {
    return "";
  }
  const solver::PlacementResult result = solver.Solve(lifted, set);
  if (result.placed() || BlockerOf(lifted, set, keep, solver)) return "";
  return result.message;
}

std::string CapabilityList() {
  std::string tasks;
  for (const TaskSpec& t : Tasks()) tasks += (tasks.empty() ? "" : ", ") + t.example;
  return "I can pick up, place, move, give and release objects (e.g. \"place the banana on the "
         "plate\", "
         "\"give me the apple\"), do several in order (\"first …, then …\"), and " +
         tasks + ".";
}

}  // namespace

const std::vector<TaskSpec>& Tasks() {
  static const std::vector<TaskSpec> tasks = [] {
    std::vector<TaskSpec> out;
    for (const TaskMatcher& m : TaskMatchers()) out.push_back(m.spec);
    return out;
  }();
  return tasks;
}

Understanding UnderstandCommand(const std::string& command, const scene::Scene& scene) {
  Understanding out;
  const Tokens tokens = Tokenize(command);
  const std::vector<Tokens> clauses = Clauses(tokens);
  if (clauses.empty()) {
    out.not_understood = true;
    return out;
  }
  std::string last;
  std::vector<std::string> named;  // every object the clauses so far moved or placed against
  for (const Tokens& said : clauses) {
    // "… and finally put the sugar box behind them": a plural pronoun after several objects were
    // named is all of them.
    Tokens clause;
    for (const std::string& word : said) {
      if ((word == "them" || word == "those" || word == "these") && named.size() >= 2) {
        for (std::size_t i = 0; i < named.size(); ++i) {
          if (i > 0) clause.push_back("and");
          clause.push_back(named[i]);
        }
      } else {
        clause.push_back(word);
      }
    }
    ClauseResult r = ParseClause(clause, scene, last);
    if (!r.refusal.empty()) {
      out.refusal = r.refusal;
      return out;
    }
    if (!r.understood || r.intents.empty()) {
      out.not_understood = true;
      return out;
    }
    if (!r.mentioned.empty()) last = r.mentioned;
    const auto name = [&](const std::string& id) {
      if (!id.empty() && scene.Find(id) && std::find(named.begin(), named.end(), id) == named.end())
        named.push_back(id);
    };
    for (const Intent& intent : r.intents) {
      name(intent.object);
      if (intent.where.empty() || intent.object.empty()) continue;
      try {
        const constraints::ConstraintSet set =
            language::ParsePlacementPhrase(intent.where, scene, intent.object);
        for (const constraints::Constraint& c : set.constraints) {
          for (const std::string& id : c.reference) name(id);
        }
      } catch (const scene::InputError&) {
      }
    }
    out.intents.insert(out.intents.end(), r.intents.begin(), r.intents.end());
  }
  return out;
}

TaskGoals GoalsOf(const Intent& task, const scene::Scene& scene) {
  if (task.task == "make a bowl of fruits") return BowlOfFruits(scene);
  if (task.task == "create a citrus display") return CitrusDisplay(scene);
  if (task.task == "prepare breakfast") return Breakfast(scene, true);
  if (task.task == "set the table") return Breakfast(scene, false);
  if (task.task == "stack up the dishes") return StackDishes(scene);
  if (task.task == "make a salty snack") return SaltySnack(scene);
  if (task.task == "clear the table") return ClearTable(scene, task.option);
  if (task.task == "put everything away to one side") return OneSide(scene, task.option);
  TaskGoals unknown;
  unknown.refusal = "I do not know the task '" + task.task + "'";
  return unknown;
}

std::string OfflinePolicy::Reply(const std::string& thought, const std::string& action,
                                 const std::string& input) {
  return thought + "\nAction: " + action + "\nAction Input: " + input;
}

std::string OfflinePolicy::Finish(const std::string& thought, const std::string& answer) {
  pending_ = {};
  return thought + "\nFinal Answer: " + answer;
}

std::string OfflinePolicy::DoneList() const { return scene::JoinList(done_); }

std::string OfflinePolicy::Summary() const {
  if (done_.empty()) return "Nothing needed doing.";
  return "I " + DoneList() + ".";
}

PolicyReply OfflinePolicy::Next(const Episode& episode) {
  const scene::Scene& scene = episode.world.scene();
  PolicyReply reply;
  if (episode.steps.empty()) {
    understanding_ = UnderstandCommand(episode.command, scene);
    current_ = 0;
    done_.clear();
    attempts_ = 0;
    failure_.clear();
    detour_.clear();
    placed_.clear();
    room_tries_ = 0;
    pending_ = Pending{};
    pending_.what = Pending::What::kList;
    reply.text = Reply("I need to see which objects are on the table.", "get_object_list", "");
    return reply;
  }
  const Step& last = episode.steps.back();
  // The outcome of what was asked last.
  if (pending_.what == Pending::What::kList) {
    if (understanding_.not_understood) {
      reply.text = Finish("I do not understand the command.",
                          std::string(kRefusal) + " I do not understand \"" + episode.command +
                              "\". " + CapabilityList());
      return reply;
    }
    if (!understanding_.refusal.empty()) {
      reply.text = Finish("The command needs what the table does not have.",
                          std::string(kRefusal) + " " + understanding_.refusal + ".");
      return reply;
    }
  } else if (!failure_.empty()) {
    // The object that could not be placed is down again: give up with the reason.
    reply.text = Finish("I have put it down; I cannot do the task.", failure_);
    return reply;
  } else if (pending_.what != Pending::What::kNone && !last.ok) {
    const std::string answer = std::string(kRefusal) + " " + last.observation +
                               (done_.empty() ? "" : " Before that, I " + DoneList() + ".");
    if (scene.held && pending_.what == Pending::What::kPlace && pending_.intent != kDetour &&
        room_tries_ < 2) {
      // No room: if one object is in the way, put what I hold down, move that object away
      // from the spot, and try again.
      if (const auto blocker = FindBlocker(scene, pending_.where, placed_, solver_)) {
        ++room_tries_;
        detour_.push_back(*blocker);
        const std::string held = scene.held->id;
        pending_ = {Pending::What::kRelease, pending_.intent, held, ""};
        reply.text =
            Reply("There is no room because " + blocker->object + " is in the way. I put " + held +
                      " down and move " + blocker->object + " first.",
                  "release_object", "");
        return reply;
      }
    }
    if (scene.held && pending_.what == Pending::What::kPlace) {
      failure_ = answer;
      pending_ = {Pending::What::kRelease, pending_.intent, scene.held->id, ""};
      reply.text =
          Reply("That did not work. I put " + scene.held->id + " down rather than keep holding it.",
                "release_object", "");
      return reply;
    }
    reply.text = Finish("That did not work, and I cannot do the task without it.", answer);
    return reply;
  } else if (pending_.what == Pending::What::kPlace && pending_.intent == kDetour) {
    done_.push_back("moved " + pending_.object + " out of the way");
    detour_.erase(detour_.begin());
  } else if (pending_.what == Pending::What::kPlace) {
    done_.push_back("placed " + pending_.object + " " + pending_.where);
    placed_.push_back(pending_.object);
    if (understanding_.intents[pending_.intent].kind != Intent::Kind::kTask) ++current_;
    attempts_ = 0;
  } else if (pending_.what == Pending::What::kRelease) {
    done_.push_back("put " + pending_.object + " down");
    if (pending_.intent < understanding_.intents.size() &&
        understanding_.intents[pending_.intent].kind == Intent::Kind::kRelease) {
      ++current_;
    }
    attempts_ = 0;
  } else if (pending_.what == Pending::What::kPick) {
    if (pending_.intent < understanding_.intents.size() &&
        understanding_.intents[pending_.intent].kind == Intent::Kind::kPick) {
      done_.push_back("picked up " + pending_.object);
      ++current_;
      attempts_ = 0;
    }
  }

  if (!detour_.empty()) {
    const GoalItem& move = detour_.front();
    if (scene.held && scene.held->id == move.object) {
      pending_ = {Pending::What::kPlace, kDetour, move.object, move.where};
      reply.text =
          Reply("I am holding " + move.object + "; I move it " + move.where + " to make room.",
                "place_object", move.where);
    } else if (scene.held) {
      pending_ = {Pending::What::kRelease, kDetour, scene.held->id, ""};
      reply.text =
          Reply("My hand holds " + scene.held->id + "; I put it down first.", "release_object", "");
    } else {
      pending_ = {Pending::What::kPick, kDetour, move.object, move.where};
      reply.text =
          Reply("To make room, I pick up " + move.object + ".", "pick_object", move.object);
    }
    return reply;
  }

  while (current_ < understanding_.intents.size()) {
    const Intent& intent = understanding_.intents[current_];
    if (++attempts_ > 6) {
      reply.text = Finish("I keep failing at the same step.",
                          std::string(kRefusal) + " I could not finish: " + last.observation);
      return reply;
    }
    std::string object = intent.object;
    std::string where = intent.where;
    std::string why;
    if (intent.kind == Intent::Kind::kTask) {
      // The goals over the scene with the held object back where it was picked from, so the
      // task still sees it; its own goal comes first.
      scene::Scene view = scene;
      if (view.held) {
        view.objects.push_back(*view.held);
        view.held.reset();
      }
      TaskGoals goals = GoalsOf(intent, view);
      if (scene.held) {
        std::stable_partition(goals.pending.begin(), goals.pending.end(),
                              [&](const GoalItem& g) { return g.object == scene.held->id; });
      }
      if (!goals.refusal.empty()) {
        reply.text = Finish("The task needs what the table does not have.",
                            std::string(kRefusal) + " " + goals.refusal + ".");
        return reply;
      }
      if (goals.pending.empty()) {
        if (!goals.summary.empty() && done_.empty())
          done_.push_back(goals.summary + " (it already was)");
        else if (!goals.summary.empty())
          done_.push_back(goals.summary);
        ++current_;
        attempts_ = 0;
        continue;
      }
      object = goals.pending.front().object;
      where = goals.pending.front().where;
      why = "To " + intent.task + ", " + object + " must be " + where + ". ";
    }
    if (intent.kind == Intent::Kind::kRelease) {
      if (!scene.held) {
        ++current_;
        attempts_ = 0;
        continue;
      }
      pending_ = {Pending::What::kRelease, current_, scene.held->id, ""};
      reply.text = Reply("I put down what I am holding.", "release_object", "");
      return reply;
    }
    if (intent.kind == Intent::Kind::kPlaceHeld) {
      if (!scene.held) {
        reply.text = Finish("I am not holding anything.",
                            std::string(kRefusal) + " I am not holding anything to place.");
        return reply;
      }
      object = scene.held->id;
    }
    if (scene.held && scene.held->id == object) {
      if (intent.kind == Intent::Kind::kPick) {
        ++current_;
        attempts_ = 0;
        continue;
      }
      pending_ = {Pending::What::kPlace, current_, object, where};
      reply.text = Reply(why + "I am holding " + object + "; I place it " + where + ".",
                         "place_object", where);
      return reply;
    }
    if (scene.held) {
      pending_ = {Pending::What::kRelease, current_, scene.held->id, ""};
      reply.text = Reply(why + "My hand holds " + scene.held->id + "; I put it down first.",
                         "release_object", "");
      return reply;
    }
    if (!where.empty()) {
      // Think before lifting: a request no pose can satisfy ("the plate in the mug") is
      // refused with the reason, and nothing moves.
      if (const std::string reason = StaticProblem(scene, object, where); !reason.empty()) {
        reply.text = Finish("I cannot put " + object + " " + where + ".",
                            std::string(kRefusal) + " " + reason + "." +
                                (done_.empty() ? "" : " Before that, I " + DoneList() + "."));
        return reply;
      }
      // Nor is it lifted when there is no room for it there, not even after moving one object
      // out of the way: it would only be put down somewhere else.
      if (const std::string reason = NoRoom(scene, object, where, placed_, solver_);
          !reason.empty()) {
        reply.text = Finish("There is no room for " + object + " " + where + ".",
                            std::string(kRefusal) + " " + reason + "." +
                                (done_.empty() ? "" : " Before that, I " + DoneList() + "."));
        return reply;
      }
    }
    pending_ = {Pending::What::kPick, current_, object, where};
    reply.text = Reply(why + (intent.kind == Intent::Kind::kPick
                                  ? "I pick up " + object + "."
                                  : "To put " + object + " " + where + ", I first pick it up."),
                       "pick_object", object);
    return reply;
  }
  reply.text = Finish("I now know the final answer.", Summary());
  return reply;
}

}  // namespace placewise::agent
