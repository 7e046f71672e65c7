// Noun phrases of commands (Referents): the forms beyond ResolveReference.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <variant>

#include <placewise/constraints/placement_problem.h>
#include <placewise/language/location.h>
#include <placewise/language/reference.h>
#include <placewise/scene/names.h>
#include <placewise/scene/polygon.h>

namespace placewise::language {

namespace {

// What the words of a phrase that names nothing are taken as ("bowel" → "bowl"), worked out once
// per command: the scene's words a typo may be, and each word's correction (or none).
struct TypoMemo {
  std::optional<std::vector<std::string>> names;
  std::map<std::string, std::optional<std::string>, std::less<>> corrections;
  std::map<std::string, bool, std::less<>> known;  // Lexicon::Knows
};

}  // namespace

struct ReferentCache::Data {
  // What LookUpReference answered, for the phrases of the command and of its places.
  LookUpCache references;
  // A description's place ("right to the banana"), or nothing when it does not read as one.
  std::map<std::string, std::optional<constraints::ConstraintSet>> places;
  TypoMemo typos;
};

ReferentCache::ReferentCache() : data_(std::make_unique<Data>()) {}
ReferentCache::~ReferentCache() = default;
LookUpCache& ReferentCache::lookups() { return data_->references; }

namespace {

using scene::Object;

// How deep phrases may nest ("the apple closest to the bowl left of the plate"): the bound keeps
// every phrase linear.
constexpr int kMaxDepth = 3;
// The most words one noun phrase may have ("the small red apple that is next to the bowl on the
// left" has 12); a list has this many per part. Longer spans name nothing, and are not read:
// reading one costs more than its length (descriptions, typos and words to drop are tried at
// every word).
constexpr std::size_t kMaxNounPhraseWords = 24;

const std::set<std::string, std::less<>> kIndefinite = {"a", "an", "any", "some", "either"};
const std::set<std::string, std::less<>> kArticles = {"the", "a",  "an",    "this", "that",
                                                      "my",  "your", "these", "those", "its"};
// Words between a head and a description of where it is: "the apple (that is) on the plate".
const std::set<std::string, std::less<>> kRelativeWords = {
    "that",    "which",   "who",     "is",     "are",   "sitting", "lying",
    "standing", "placed", "located", "resting", "being", "currently", "right", "now", "just"};

std::string Joined(const Tokens& t, std::size_t b, std::size_t e) { return JoinWords(t, b, e); }

bool Is(const Tokens& t, std::size_t i, std::initializer_list<std::string_view> words) {
  return i < t.size() && !t[i].separator &&
         std::find(words.begin(), words.end(), t[i].text) != words.end();
}

ReferenceError Unknown(const Scene& scene, const std::string& phrase, const std::string& detail) {
  const auto ids = scene.ids();
  return ReferenceError(ReferenceError::Kind::kUnknown, phrase, ids,
                        "reference '" + phrase + "' is not in the scene" + detail + " (" +
                            (ids.empty() ? std::string("the table is empty")
                                         : "objects: " + scene::JoinList(ids, 30)) +
                            ")");
}

ReferenceError Ambiguous(const std::string& phrase, const std::vector<std::string>& ids) {
  return ReferenceError(ReferenceError::Kind::kAmbiguous, phrase, ids,
                        "'" + phrase + "' could be " + scene::JoinList(ids) + "; say which one");
}

ReferenceError Missing(const std::string& phrase, const std::string& noun) {
  return ReferenceError(ReferenceError::Kind::kMissing, phrase, {noun},
                        "there is no " + noun + " on the table");
}

const Object* Find(const Scene& scene, const std::string& id) {
  if (const Object* o = scene.Find(id)) return o;
  if (scene.held && scene.held->id == id) return &*scene.held;
  return nullptr;
}

bool Present(const Scene& scene, const std::string& id) { return Find(scene, id) != nullptr; }

double Gap(const Object& a, const Object& b) {
  return scene::SignedDistance(a.Footprint(), b.Footprint());
}

// The name a misspelt word most likely is: one edit for words of up to 5 letters, two beyond,
// and only when no other name is as near.
std::optional<std::string> NearestWord(const std::string& word,
                                       const std::vector<std::string>& names, int most = 2) {
  const int allowed = std::min(most, word.size() <= 5 ? 1 : 2);
  std::optional<std::string> best;
  int best_distance = allowed + 1;
  bool tie = false;
  for (const std::string& name : names) {
    if (name.size() < 3 || name == word) continue;
    const int d = TypoDistance(word, name);
    if (d < best_distance) {
      best = name;
      best_distance = d;
      tie = false;
    } else if (d == best_distance && best && *best != name) {
      tie = true;
    }
  }
  if (!best || tie) return std::nullopt;
  return best;
}

}  // namespace

void Discourse::Mention(const std::string& id) {
  std::erase(mentioned, id);
  mentioned.push_back(id);
}

Referents::Referents(const Scene& scene, const Discourse* discourse, const Lexicon& lexicon)
    : scene_(scene), discourse_(discourse), lexicon_(lexicon) {}

Resolved Referents::Resolve(std::string_view phrase) const {
  return ValueOrThrow(TryResolve(phrase));
}

OrError<Resolved> Referents::TryResolve(std::string_view phrase) const {
  const Tokens t = Tokenize(phrase);
  return TryResolve(phrase, t, 0, t.size());
}

Resolved Referents::Resolve(std::string_view text, const Tokens& tokens, std::size_t begin,
                            std::size_t end) const {
  return ValueOrThrow(TryResolve(text, tokens, begin, end));
}

OrError<Resolved> Referents::TryResolve(std::string_view text, const Tokens& t, std::size_t begin,
                                        std::size_t end) const {
  while (begin < end && t[begin].separator) ++begin;
  while (end > begin && t[end - 1].separator) --end;
  // Words after an object that add nothing: "the plum too", "the pear as well".
  for (bool trimmed = true; trimmed && end > begin + 1;) {
    trimmed = false;
    for (std::initializer_list<std::string_view> tail :
         {std::initializer_list<std::string_view>{"too"}, {"also"}, {"again"}, {"as", "well"},
          {"please"}}) {
      const std::size_t n = tail.size();
      if (end < begin + n + 1) continue;
      bool match = true;
      std::size_t k = end - n;
      for (std::string_view w : tail) match = match && Is(t, k++, {w});
      if (match) {
        end -= n;
        trimmed = true;
      }
    }
  }
  if (begin >= end) return Unknown(scene_, "", ": no object named");
  OrError<Resolved> outcome = ResolveList(text, t, begin, end, 0);
  if (std::holds_alternative<ReferenceError>(outcome)) return outcome;
  Resolved& r = std::get<Resolved>(outcome);
  if (!among_.empty()) {
    std::erase_if(r.ids, [&](const std::string& id) {
      return std::find(among_.begin(), among_.end(), id) == among_.end();
    });
    if (r.ids.empty())
      return Unknown(scene_, Joined(t, begin, end), ": none of " + scene::JoinList(among_));
  }
  return outcome;
}

OrError<Resolved> Referents::ResolveList(std::string_view text, const Tokens& t, std::size_t b,
                                         std::size_t e, int depth) const {
  OrError<Resolved> whole = ResolveOne(text, t, b, e, depth);
  {
    const auto* failed = std::get_if<ReferenceError>(&whole);
    if (!failed || failed->kind() != ReferenceError::Kind::kUnknown) return whole;
    // "the apple and the orange", "the plum, the lemon and the apple", "both the pear and the
    // plum": every object the list names.
    std::vector<std::size_t> cuts;
    for (std::size_t i = b + 1; i + 1 < e; ++i) {
      if (Is(t, i, {"and", "or"}) || (t[i].separator && t[i].text == ",")) cuts.push_back(i);
    }
    if (cuts.empty()) return whole;
    Resolved all;
    all.group = true;
    std::size_t from = b;
    if (Is(t, from, {"both", "all"})) ++from;
    cuts.push_back(e);
    for (const std::size_t cut : cuts) {
      std::size_t to = cut;
      while (from < to && (t[from].separator || Is(t, from, {"and", "or"}))) ++from;
      if (from >= to) {
        from = cut + 1;
        continue;
      }
      OrError<Resolved> outcome = ResolveOne(text, t, from, to, depth);
      if (std::holds_alternative<ReferenceError>(outcome)) return outcome;
      const Resolved& part = std::get<Resolved>(outcome);
      for (const std::string& id : part.ids) {
        if (std::find(all.ids.begin(), all.ids.end(), id) == all.ids.end()) all.ids.push_back(id);
      }
      all.notes.insert(all.notes.end(), part.notes.begin(), part.notes.end());
      from = cut + 1;
    }
    if (all.ids.empty()) return whole;
    return all;
  }
}

OrError<Resolved> Referents::ResolveOne(std::string_view text, const Tokens& t, std::size_t b,
                                        std::size_t e, int depth) const {
  try {
    return ResolveOneOrThrow(text, t, b, e, depth);
  } catch (const ReferenceError& error) {
    return error;
  }
}

// The forms of a phrase that are rare (pronouns without context, similarity, ordinals) throw;
// the common failure, words that name nothing, returns its error.
OrError<Resolved> Referents::ResolveOneOrThrow(std::string_view text, const Tokens& t,
                                               std::size_t b, std::size_t e, int depth) const {
  const std::string phrase = Joined(t, b, e);
  if (phrase.empty()) return Unknown(scene_, phrase, ": no object named");
  const auto words = static_cast<std::size_t>(std::count_if(
      t.begin() + static_cast<std::ptrdiff_t>(b), t.begin() + static_cast<std::ptrdiff_t>(e),
      [](const Token& token) { return !token.separator; }));
  if (words > kMaxNounPhraseWords) {
    return Unknown(scene_, phrase,
                   ": a name has at most " + std::to_string(kMaxNounPhraseWords) + " words");
  }
  if (auto pronoun = Pronoun(phrase)) return *pronoun;
  // The held object by its name ("the apple" while holding it).
  if (scene_.held) {
    std::string bare = phrase;
    for (const char* article : {"the ", "that ", "this ", "my "}) {
      if (bare.rfind(article, 0) == 0) bare = bare.substr(std::string(article).size());
    }
    if (bare == scene_.held->id || bare == scene::Lowercase(scene_.held->name)) {
      Resolved held;
      held.ids = {scene_.held->id};
      return held;
    }
    // "the mug you're holding", "the apple in your hand": the held object, said by its name or
    // a word for it.
    for (const char* tail : {" you are holding", " you re holding", " you have got in your hand",
                             " you have in your hand", " you have got", " you have",
                             " in your hand", " in your gripper", " in the gripper",
                             " you are carrying", " you picked up", " you just picked up"}) {
      const std::string suffix(tail);
      if (bare.size() <= suffix.size() ||
          bare.compare(bare.size() - suffix.size(), suffix.size(), suffix) != 0)
        continue;
      const std::string head = bare.substr(0, bare.size() - suffix.size());
      Scene alone = scene_;  // the held object as the one object, to read the head against it
      alone.objects = {*scene_.held};
      alone.held.reset();
      ResolveOptions options;
      options.lexicon = &lexicon_;
      const OrError<ReferenceMatch> named = LookUpReference(alone, head, options);
      const auto* match = std::get_if<ReferenceMatch>(&named);
      // "what you're holding", "whatever you have in your hand": the held object, whatever it is.
      if (lexicon_.GenericNoun(head) || head == "what" || head == "whatever" ||
          (match && !match->ids.empty())) {
        Resolved held;
        held.ids = {scene_.held->id};
        return held;
      }
    }
  }
  if (depth < kMaxDepth) {
    if (auto similar = Similar(text, t, b, e, depth)) return *similar;
    if (auto closest = Closest(text, t, b, e, depth)) return *closest;
  }
  if (auto ordinal = Ordinal(t, b, e)) return *ordinal;
  OrError<Resolved> base = Base(phrase);
  {
    const auto* failed = std::get_if<ReferenceError>(&base);
    if (!failed || failed->kind() != ReferenceError::Kind::kUnknown) return base;
    if (depth < kMaxDepth) {
      if (auto described = Described(text, t, b, e)) return *std::move(described);
    }
    // What the words name when they do not name an object of the scene: a typo of one, a thing
    // that is not on the table, or words that change nothing.
    std::vector<std::string> words;
    for (std::size_t i = b; i < e; ++i) {
      if (!t[i].separator) words.push_back(t[i].text);
    }
    // (Every span of a command that names nothing comes here, and its words with it: what they
    // are taken as is kept for the command.)
    TypoMemo alone;
    TypoMemo& typos = cache_ ? cache_->data_->typos : alone;
    if (!typos.names) {
      std::vector<std::string>& names = typos.names.emplace();
      for (const Object& o : scene_.objects) {
        for (const std::string& w : Words(EverydayName(o, lexicon_))) names.push_back(w);
        if (!o.color.empty()) names.push_back(o.color);  // "bleu" → "blue"
        for (const std::string& synonym : lexicon_.SynonymsOf(o.class_id)) {
          for (const std::string& w : Words(synonym)) names.push_back(w);
        }
      }
    }
    // A word of English that names nothing here is a typo only when one edit away from a name
    // of the scene and not itself a thing the catalog or the grammar knows ("bowel" → "bowl",
    // "bleu" → "blue"; "knife" stays a knife).
    auto knows = [&](const std::string& w) {
      auto hit = typos.known.find(w);
      if (hit == typos.known.end()) hit = typos.known.emplace(w, lexicon_.Knows(w)).first;
      return hit->second;
    };
    auto typo_of = [&](const std::string& w) -> std::optional<std::string> {
      const bool known = knows(w);
      if (known && (!lexicon_.ClassesNamed(w).empty() || lexicon_.CategoryNamed(w) ||
                    lexicon_.ColorNamed(w) || lexicon_.IsGrammarWord(w)))
        return std::nullopt;
      return NearestWord(w, *typos.names, known ? 1 : 2);
    };
    std::vector<std::string> corrected = words;
    std::vector<std::string> notes;
    for (std::string& w : corrected) {
      if (w.size() < 4) continue;
      auto typo = typos.corrections.find(w);
      if (typo == typos.corrections.end()) typo = typos.corrections.emplace(w, typo_of(w)).first;
      if (const std::optional<std::string>& nearest = typo->second) {
        notes.push_back("taking '" + w + "' as '" + *nearest + "'");
        w = *nearest;
      }
    }
    auto join = [](const std::vector<std::string>& ws) {
      std::string out;
      for (const std::string& w : ws) AppendWord(out, w);
      return out;
    };
    if (!notes.empty()) {
      OrError<Resolved> fixed = Base(join(corrected));
      if (auto* r = std::get_if<Resolved>(&fixed)) {
        for (std::string& note : notes) {
          if (r->ids.size() == 1) note += " (" + r->ids.front() + ")";
        }
        r->notes = notes;
        return fixed;
      }
      // "the aple" with two apples: which apple.
      if (const auto* error = std::get_if<ReferenceError>(&fixed);
          error && error->kind() == ReferenceError::Kind::kAmbiguous)
        return fixed;
    }
    // A thing that is not on the table: the head noun (the last word that is not a function
    // word) is a class of the catalog or a WordNet thing.
    for (std::size_t k = words.size(); k-- > 0;) {
      const std::string& w = words[k];
      const bool head = k + 1 == words.size();
      // "the orange", "the lime" are things at the end of a phrase, colours before a noun.
      if (kArticles.count(w) || lexicon_.SizeWord(w) ||
          (lexicon_.ColorNamed(w) &&
           !(head && (!lexicon_.ClassesNamed(w).empty() || lexicon_.IsThingNoun(w)))))
        continue;
      // A word that names something on the table is not missing.
      ResolveOptions any;
      any.lexicon = &lexicon_;
      const OrError<ReferenceMatch>& named = CachedReference(w, any);
      const bool on_table =
          std::holds_alternative<ReferenceMatch>(named)
              ? !std::get<ReferenceMatch>(named).ids.empty()
              : std::get<ReferenceError>(named).kind() == ReferenceError::Kind::kAmbiguous;
      if (on_table) break;
      const bool catalog_class = !lexicon_.ClassesNamed(w).empty() || lexicon_.CategoryNamed(w);
      if (catalog_class || (lexicon_.IsThingNoun(w) && !lexicon_.GenericNoun(w))) {
        // ("the peanut butter", "the red knife": the noun said with its modifier.)
        std::string noun = k > 0 && !kArticles.count(words[k - 1]) &&
                                   (lexicon_.ColorNamed(words[k - 1]) ||
                                    !lexicon_.ClassesNamed(words[k - 1] + " " + w).empty() ||
                                    lexicon_.IsThingNoun(words[k - 1]))
                               ? words[k - 1] + " " + w
                               : w;
        return Missing(phrase, noun);
      }
      break;
    }
    // Words that mean nothing here ("the shiny apple"): without them.
    std::vector<std::string> kept;
    std::vector<std::string> dropped;
    bool misspelt = false;
    for (const std::string& w : corrected) {
      const bool known = knows(w);
      (known ? kept : dropped).push_back(w);
      // A misspelt word of the grammar ("nxet", "frnot") is not an extra: the command is read
      // again with it corrected.
      misspelt = misspelt || (!known && lexicon_.Correction(w));
    }
    if (!dropped.empty() && !kept.empty() && !misspelt) {
      OrError<Resolved> without = Base(join(kept));
      if (auto* r = std::get_if<Resolved>(&without)) {
        for (const std::string& w : dropped) r->notes.push_back("ignoring '" + w + "'");
        r->notes.insert(r->notes.begin(), notes.begin(), notes.end());
      }
      return without;
    }
    return base;
  }
}

const OrError<ReferenceMatch>& Referents::CachedReference(const std::string& phrase,
                                                          const ResolveOptions& options) const {
  if (cache_) return cache_->data_->references.LookUp(scene_, phrase, options);
  if (!own_lookups_) own_lookups_ = std::make_shared<LookUpCache>();
  return own_lookups_->LookUp(scene_, phrase, options);
}

std::optional<constraints::ConstraintSet> Referents::DescribedPlace(const std::string& where) const {
  auto read = [&]() -> std::optional<constraints::ConstraintSet> {
    PhraseOptions options;
    options.lexicon = &lexicon_;
    if (cache_) options.lookups = &cache_->data_->references;
    if (!MayStartPlacePhrase(where, scene_, options)) return std::nullopt;
    try {
      auto outcome = ReadPlacementPhrase(where, scene_, "__described_object__", options);
      if (auto* set = std::get_if<constraints::ConstraintSet>(&outcome)) return std::move(*set);
      return std::nullopt;
    } catch (const scene::InputError&) {
      return std::nullopt;
    }
  };
  if (!cache_) return read();
  auto& places = cache_->data_->places;
  auto hit = places.find(where);
  if (hit == places.end()) hit = places.emplace(where, read()).first;
  return hit->second;
}

OrError<Resolved> Referents::Base(const std::string& phrase) const {
  ResolveOptions options;
  options.exclude = exclude_;
  options.lexicon = &lexicon_;
  options.nearest_to = nearest_to_;
  const std::string first = phrase.substr(0, phrase.find(' '));
  const bool indefinite = kIndefinite.count(first) > 0 || phrase.rfind("one of ", 0) == 0 ||
                          first == "something" || first == "anything";
  const OrError<ReferenceMatch>& looked = CachedReference(phrase, options);
  // The look-up's own error (the cache's), or one of the reading here.
  std::optional<ReferenceError> ambiguous;
  const ReferenceError* failure = nullptr;
  if (const auto* found = std::get_if<ReferenceMatch>(&looked)) {
    const ReferenceMatch& match = *found;
    Resolved r;
    r.ids = match.ids;
    r.group = match.group;
    // "the fruit" with several fruits: all of them, or one? Ask ("all the fruit" is all; moved
    // somewhere, the collective reading, it is all of it). "The yellow fruit": a colour or a size
    // picks out a piece, so even moved somewhere it asks.
    if (r.group && r.ids.size() > 1 && !indefinite && phrase.rfind("the ", 0) == 0) {
      const std::string rest = phrase.substr(4);
      const std::string last = rest.substr(rest.rfind(' ') + 1);
      // ("the fruit in the bowl": the noun before its description.)
      std::string noun = rest;
      for (const char* word : {" in ", " on ", " inside ", " at ", " by ", " near ", " next ",
                               " beside ", " behind ", " from ", " that ", " which ", " to "}) {
        if (const std::size_t at = noun.find(word); at != std::string::npos) noun.resize(at);
      }
      const bool whole = lexicon_.IsCountOrMass(rest) || lexicon_.IsCountOrMass(noun);
      const bool modified = !whole && lexicon_.IsCountOrMass(last) &&
                            (lexicon_.ColorNamed(rest.substr(0, rest.find(' '))) ||
                             lexicon_.SizeWord(rest.substr(0, rest.find(' '))));
      if ((whole && !collective_) || modified)
        failure = &ambiguous.emplace(Ambiguous(phrase, r.ids));
    }
    // "a fruit", "any apple", "one of the fruits": one of them.
    if (indefinite && r.ids.size() > 1 && phrase.find("some ") != 0) {
      r.ids.resize(1);
      r.group = false;
    }
    // "some apples": a couple of them; "some fruit": a piece of it.
    if (phrase.rfind("some ", 0) == 0 && r.ids.size() > 1) {
      const std::string last = phrase.substr(phrase.rfind(' ') + 1);
      const bool plural = Singular(last) != last && !lexicon_.IsMassNoun(phrase.substr(5));
      r.ids.resize(plural ? 2 : 1);
      r.group = r.ids.size() > 1;
    }
    if (!failure) return r;
  } else {
    failure = &std::get<ReferenceError>(looked);
  }
  {
    const ReferenceError& error = *failure;
    if (error.kind() == ReferenceError::Kind::kAmbiguous && indefinite &&
        !error.candidates().empty()) {
      Resolved r;
      r.ids = {error.candidates().front()};
      return r;
    }
    // Moving "the citrus fruit" somewhere: all of it.
    if (error.kind() == ReferenceError::Kind::kAmbiguous && collective_ &&
        phrase.rfind("the ", 0) == 0 && lexicon_.IsCountOrMass(phrase.substr(4)) &&
        !error.candidates().empty()) {
      Resolved r;
      r.ids = error.candidates();
      r.group = true;
      return r;
    }
    // "then give me the red mug ... put the banana where the mug was": the one already spoken
    // of, when one of them was.
    if (error.kind() == ReferenceError::Kind::kAmbiguous && !indefinite && discourse_ &&
        (first == "the" || first == "that" || first == "this")) {
      const std::vector<std::string>& c = error.candidates();
      for (auto it = discourse_->mentioned.rbegin(); it != discourse_->mentioned.rend(); ++it) {
        if (std::find(c.begin(), c.end(), *it) == c.end() || !Present(scene_, *it)) continue;
        Resolved r;
        r.ids = {*it};
        r.notes.push_back("taking '" + phrase + "' as " + *it + ", said before");
        return r;
      }
    }
    if (error.kind() == ReferenceError::Kind::kAmbiguous) return Ambiguous(phrase, error.candidates());
    return error;
  }
}

std::optional<Resolved> Referents::Pronoun(const std::string& phrase) const {
  const auto kind = lexicon_.PronounKind(phrase);
  if (!kind) return std::nullopt;
  Resolved r;
  // What "it" is: the object just named in this command, what the hand holds, what was moved or
  // named last.
  auto salient = [&]() -> std::string {
    if (!it_.empty() && Present(scene_, it_)) return it_;
    if (scene_.held) return scene_.held->id;
    if (discourse_) {
      if (!discourse_->last_moved.empty() && Present(scene_, discourse_->last_moved))
        return discourse_->last_moved;
      for (auto it = discourse_->mentioned.rbegin(); it != discourse_->mentioned.rend(); ++it) {
        if (Present(scene_, *it)) return *it;
      }
    }
    return "";
  };
  if (*kind == "one") {
    const std::string id = salient();
    if (id.empty()) {
      throw ReferenceError(ReferenceError::Kind::kNoContext, phrase, {},
                           "'" + phrase + "' refers to nothing yet: say which object");
    }
    r.ids = {id};
    return r;
  }
  if (*kind == "held") {
    // "the thing you're holding", "what's in your hand".
    if (!scene_.held) {
      throw ReferenceError(ReferenceError::Kind::kNoContext, phrase, {},
                           "'" + phrase + "': I am not holding anything");
    }
    r.ids = {scene_.held->id};
    return r;
  }
  if (*kind == "many") {
    std::vector<std::string> group;
    if (discourse_) {
      for (const std::string& id : discourse_->last_group) {
        if (Present(scene_, id)) group.push_back(id);
      }
      if (group.size() < 2) {
        group.clear();
        for (auto it = discourse_->mentioned.rbegin(); it != discourse_->mentioned.rend(); ++it) {
          if (Present(scene_, *it)) group.push_back(*it);
        }
        std::reverse(group.begin(), group.end());
      }
    }
    // "pick the scissors up and set them down": one thing with a plural name.
    if (group.size() < 2 && !it_.empty() && Present(scene_, it_)) group = {it_};
    if (group.empty()) {
      throw ReferenceError(ReferenceError::Kind::kNoContext, phrase, {},
                           "'" + phrase + "' refers to nothing yet: say which objects");
    }
    r.ids = group;
    r.group = true;
    return r;
  }
  // "the other one", "the others": of the same kind as the one at hand.
  const std::string reference = salient();
  if (reference.empty()) {
    throw ReferenceError(ReferenceError::Kind::kNoContext, phrase, {},
                         "'" + phrase + "': the other of what? say which object");
  }
  const Object& of = *Find(scene_, reference);
  std::vector<std::string> same;
  for (const Object& o : scene_.objects) {
    if (o.id != reference && o.class_id == of.class_id) same.push_back(o.id);
  }
  if (same.empty()) {
    // The same head noun: "the clamp" and "the extra large clamp".
    auto head = [](const std::string& name) { return name.substr(name.rfind(' ') + 1); };
    for (const Object& o : scene_.objects) {
      if (o.id != reference && head(scene::Lowercase(o.name)) == head(scene::Lowercase(of.name)))
        same.push_back(o.id);
    }
  }
  if (same.empty()) {
    for (const Object& o : scene_.objects) {
      if (o.id == reference) continue;
      for (const std::string& c : of.categories) {
        if (o.HasCategory(c) && std::find(same.begin(), same.end(), o.id) == same.end())
          same.push_back(o.id);
      }
    }
  }
  if (same.empty()) throw Unknown(scene_, phrase, ": nothing else like " + reference);
  // "another one": any other; "the other one" of several: which?
  if (*kind == "other" && same.size() > 1 && phrase.rfind("another", 0) != 0)
    throw Ambiguous(phrase, same);
  r.ids = *kind == "other" ? std::vector<std::string>{same.front()} : same;
  r.group = r.ids.size() > 1;
  return r;
}

std::vector<std::string> Referents::Heads(const std::string& head) const {
  std::string words = head;
  for (const char* article : {"the ", "a ", "an ", "any ", "some ", "one of the ", "whichever ",
                              "whatever ", "which "}) {
    if (words.rfind(article, 0) == 0) words = words.substr(std::string(article).size());
  }
  const auto allowed = [&](std::vector<std::string> ids) {
    if (!among_.empty()) {
      std::erase_if(ids, [&](const std::string& id) {
        return std::find(among_.begin(), among_.end(), id) == among_.end();
      });
    }
    return ids;
  };
  if (words.empty() || lexicon_.GenericNoun(words)) {
    std::vector<std::string> all;
    for (const Object& o : scene_.objects) {
      if (std::find(exclude_.begin(), exclude_.end(), o.id) == exclude_.end()) all.push_back(o.id);
    }
    return allowed(all);
  }
  ResolveOptions options;
  options.exclude = exclude_;
  options.lexicon = &lexicon_;
  options.nearest_to = nearest_to_;
  // The plural reads every object the head names ("apple" → "apples", "red one" → "red ones").
  for (const std::string& form : {words + "s", words}) {
    const OrError<ReferenceMatch>& named = CachedReference(form, options);
    if (const auto* match = std::get_if<ReferenceMatch>(&named)) return allowed(match->ids);
    const ReferenceError& e = std::get<ReferenceError>(named);
    if (e.kind() == ReferenceError::Kind::kAmbiguous) return allowed(e.candidates());
  }
  return {};
}

std::optional<Resolved> Referents::Similar(std::string_view text, const Tokens& t, std::size_t b,
                                           std::size_t e, int depth) const {
  // "X similar to Y (in colour)", "X the same colour as Y", "X of the same colour as Y", "X that
  // matches Y in colour", "X like Y".
  std::size_t at = e;
  std::size_t ref_begin = e;
  std::string property;
  for (std::size_t i = b; i < e; ++i) {
    if (Is(t, i, {"similar", "alike", "matching", "matches", "resembling", "resembles"}) &&
        (Is(t, i + 1, {"to", "in", "with"}) || Is(t, i, {"matching", "matches", "resembling",
                                                          "resembles"}))) {
      at = i;
      ref_begin = Is(t, i + 1, {"to", "with"}) ? i + 2 : i + 1;
      break;
    }
    if (Is(t, i, {"same"})) {
      std::size_t k = i + 1;
      if (Is(t, k, {"colour", "color", "shape", "size", "kind", "type", "sort"})) {
        property = t[k].text;
        ++k;
      }
      if (Is(t, k, {"as"})) {
        at = i;
        ref_begin = k + 1;
        break;
      }
    }
    if (Is(t, i, {"like"}) && i > b) {
      at = i;
      ref_begin = i + 1;
      break;
    }
  }
  if (at >= e || ref_begin >= e) return std::nullopt;
  // The property may come after the reference: "similar to the banana in colour".
  std::size_t ref_end = e;
  for (std::size_t i = ref_begin; i < e; ++i) {
    if (Is(t, i, {"colour", "color", "colours", "colors", "shape", "size", "kind", "type",
                  "category"})) {
      if (property.empty()) property = t[i].text;
      ref_end = std::min(ref_end, (i > ref_begin && Is(t, i - 1, {"in", "by", "of"})) ? i - 1 : i);
    }
  }
  if (property.empty() || property == "colours" || property == "colors" || property == "color")
    property = property.empty() ? "colour" : "colour";
  if (property == "type" || property == "sort" || property == "category") property = "kind";
  // The head: what is looked for ("an object", "the fruit that has").
  std::size_t head_end = at;
  while (head_end > b && (Is(t, head_end - 1, {"that", "which", "is", "are", "has", "have", "of",
                                               "in", "the", "with"}) ||
                          t[head_end - 1].separator)) {
    --head_end;
  }
  const std::string head = Joined(t, b, head_end);
  // The reference: an object of the scene, or a class the catalog knows (its colour is known even
  // when none is on the table).
  std::optional<scene::Object> reference;
  Referents inner(scene_, discourse_, lexicon_);
  inner.set_cache(cache_);
  const OrError<Resolved> named = inner.ResolveOne(text, t, ref_begin, ref_end, depth + 1);
  if (const auto* r = std::get_if<Resolved>(&named); r && r->ids.size() == 1)
    reference = *Find(scene_, r->ids.front());
  std::string what = Joined(t, ref_begin, ref_end);
  if (!reference) {
    std::string bare = what;
    for (const char* article : {"the ", "a ", "an "}) {
      if (bare.rfind(article, 0) == 0) bare = bare.substr(std::string(article).size());
    }
    const std::vector<std::string> classes = lexicon_.ClassesNamed(bare);
    if (classes.empty()) return std::nullopt;
    reference = scene::MakeObject("__reference__", classes.front(), lexicon_.catalog());
  }
  std::vector<std::pair<double, std::string>> hits;
  const bool in_scene = Present(scene_, reference->id);
  for (const std::string& id : Heads(head)) {
    if (id == reference->id) continue;
    const Object& o = *Find(scene_, id);
    bool alike = false;
    if (property == "colour") alike = !o.color.empty() && o.color == reference->color;
    if (property == "shape") alike = o.shape.kind == reference->shape.kind;
    if (property == "size") {
      const double a = scene::Area(o.model->footprint);
      const double c = scene::Area(reference->model->footprint);
      alike = std::abs(a - c) <= 0.3 * std::max(a, c);
    }
    if (property == "kind") {
      for (const std::string& c : o.categories) alike = alike || reference->HasCategory(c);
    }
    if (alike) {
      const double d = in_scene ? Gap(o, *reference) : 0.0;
      hits.emplace_back(d, id);
    }
  }
  const std::string phrase = Joined(t, b, e);
  if (hits.empty()) {
    throw Unknown(scene_, phrase, ": no object is like " + what + " in " + property);
  }
  std::stable_sort(hits.begin(), hits.end());
  Resolved r;
  const bool indefinite = kIndefinite.count(t[b].text) > 0 || Is(t, b, {"something", "anything"});
  if (hits.size() > 1 && !indefinite && in_scene == false) {
    std::vector<std::string> ids;
    for (const auto& [d, id] : hits) ids.push_back(id);
    throw Ambiguous(phrase, ids);
  }
  r.ids = {hits.front().second};
  return r;
}

std::optional<Resolved> Referents::Closest(std::string_view text, const Tokens& t, std::size_t b,
                                           std::size_t e, int depth) const {
  for (std::size_t k = b + 1; k < e; ++k) {
    bool nearest = false;
    std::size_t ref = k + 1;
    if (Is(t, k, {"closest", "nearest", "closer", "nearer"})) {
      nearest = true;
      if (Is(t, ref, {"to"})) {
        ++ref;
      } else if (k == b + 1 && Is(t, b, {"the", "a", "an", "that", "this"})) {
        continue;  // "the closest bowl": a superlative of the bowls, not what is closest to one
      }
    } else if (Is(t, k, {"farthest", "furthest", "farther", "further"})) {
      if (Is(t, ref, {"away"})) ++ref;
      if (!Is(t, ref, {"from"})) continue;
      ++ref;
    } else {
      continue;
    }
    if (ref >= e) continue;
    std::size_t head_end = k;
    while (head_end > b && Is(t, head_end - 1, {"that", "which", "is", "the", "most"})) --head_end;
    // What may be closest: nothing, and the reference need not be read.
    const std::vector<std::string> heads = Heads(Joined(t, b, head_end));
    if (heads.empty()) continue;
    const std::string target = Joined(t, ref, e);
    // From a person: the user across the table (+x), the robot (−x).
    std::optional<Eigen::Vector2d> point;
    std::optional<scene::Object> from;
    if (target == "me" || target == "us" || target == "the user") {
      point = Eigen::Vector2d(0.5 * scene_.table.size.x() + 0.5, 0.0);
    } else if (target == "you" || target == "the robot" || target == "yourself") {
      point = Eigen::Vector2d(-0.5 * scene_.table.size.x() - 0.5, 0.0);
    } else {
      Referents inner(scene_, discourse_, lexicon_);
      inner.set_cache(cache_);
      const OrError<Resolved> named = inner.ResolveOne(text, t, ref, e, depth + 1);
      const auto* r = std::get_if<Resolved>(&named);
      if (!r || r->ids.size() != 1) continue;
      from = *Find(scene_, r->ids.front());
    }
    std::vector<std::pair<double, std::string>> ranked;
    for (const std::string& id : heads) {
      if (from && id == from->id) continue;
      const Object& o = *Find(scene_, id);
      const double d = from ? Gap(o, *from) : (o.FootprintCentroid() - *point).norm();
      ranked.emplace_back(nearest ? d : -d, id);
    }
    if (ranked.empty()) continue;
    std::stable_sort(ranked.begin(), ranked.end());
    Resolved r;
    r.ids = {ranked.front().second};
    if (from) r.inner = {from->id};
    return r;
  }
  return std::nullopt;
}

std::optional<Resolved> Referents::Ordinal(const Tokens& t, std::size_t b, std::size_t e) const {
  std::size_t k = b;
  if (Is(t, k, {"the"})) ++k;
  if (k >= e) return std::nullopt;
  std::optional<int> n = lexicon_.Ordinal(t[k].text);
  std::size_t head_begin = k + 1;
  if (Is(t, k, {"second"}) && (Is(t, k + 1, {"last"}) || (Is(t, k + 1, {"to"}) && Is(t, k + 2, {"last"})))) {
    n = -2;
    head_begin = Is(t, k + 1, {"to"}) ? k + 3 : k + 2;
  }
  if (!n) return std::nullopt;
  // "from the left", "from the right", "from the front", "from the back", "from you", "from me".
  std::size_t head_end = e;
  std::string side = "left";
  for (std::size_t i = head_begin; i < e; ++i) {
    if (!Is(t, i, {"from", "on", "counting"})) continue;
    std::size_t j = i + 1;
    if (Is(t, j, {"from"})) ++j;
    if (Is(t, j, {"the", "your", "my"})) ++j;
    if (Is(t, j, {"left", "right", "front", "back", "me", "you"}) && j + 1 >= e) {
      side = t[j].text;
      if (Is(t, j - 1, {"my"}) && (side == "left" || side == "right")) side = "user " + side;
      head_end = i;
      break;
    }
  }
  const std::string head = Joined(t, head_begin, head_end);
  if (head.empty()) return std::nullopt;
  std::vector<std::string> candidates = Heads(head);
  if (candidates.size() < 2) return std::nullopt;
  // Order along the side named, the robot's view unless "my": from the left is +y first.
  auto key = [&](const std::string& id) {
    const Eigen::Vector2d c = Find(scene_, id)->FootprintCentroid();
    if (side == "left" || side == "user right") return -c.y();
    if (side == "right" || side == "user left") return c.y();
    if (side == "front" || side == "you") return c.x();
    return -c.x();  // back, me
  };
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](const std::string& a, const std::string& c) { return key(a) < key(c); });
  const int count = static_cast<int>(candidates.size());
  if (*n == 0) {
    // "the middle apple": the one between the others, along the line they spread most on.
    double spread_y = 0.0, spread_x = 0.0;
    for (const std::string& a : candidates) {
      for (const std::string& c : candidates) {
        const Eigen::Vector2d d =
            Find(scene_, a)->FootprintCentroid() - Find(scene_, c)->FootprintCentroid();
        spread_y = std::max(spread_y, std::abs(d.y()));
        spread_x = std::max(spread_x, std::abs(d.x()));
      }
    }
    if (spread_x > spread_y) {
      std::stable_sort(candidates.begin(), candidates.end(), [&](const std::string& a,
                                                                 const std::string& c) {
        return Find(scene_, a)->FootprintCentroid().x() < Find(scene_, c)->FootprintCentroid().x();
      });
    }
    if (count % 2 == 0) {
      throw Ambiguous(Joined(t, b, e), {candidates[static_cast<std::size_t>(count / 2 - 1)],
                                        candidates[static_cast<std::size_t>(count / 2)]});
    }
    Resolved r;
    r.ids = {candidates[static_cast<std::size_t>(count / 2)]};
    return r;
  }
  const int index = *n > 0 ? *n - 1 : count + *n;
  if (index < 0 || index >= count) {
    throw Unknown(scene_, Joined(t, b, e),
                  ": there are only " + std::to_string(count) + " " + head + (count == 1 ? "" : "s"));
  }
  Resolved r;
  r.ids = {candidates[static_cast<std::size_t>(index)]};
  return r;
}

std::optional<Resolved> Referents::Described(std::string_view text, const Tokens& t,
                                             std::size_t b, std::size_t e) const {
  // A description is one phrase: "the mug to the right of the plate", never across a comma
  // ("plate in the middle, mug to the right" is two).
  for (std::size_t i = b; i < e; ++i) {
    if (t[i].separator) return std::nullopt;
  }
  for (std::size_t split = b + 1; split < e; ++split) {
    if (CannotEndNounPhrase(t[split - 1].text)) continue;
    // The place starts at the split or after a few relative words ("that is", "sitting"); the
    // first start that reads wins, so "right to the banana" is a side and "right next to" skips.
    std::size_t relation_start = split;
    constraints::ConstraintSet relation;
    bool read = false;
    for (; relation_start < e && relation_start <= split + 3; ++relation_start) {
      if (relation_start > split && !kRelativeWords.count(t[relation_start - 1].text)) break;
      const std::optional<constraints::ConstraintSet> place =
          DescribedPlace(Quote(text, t, relation_start, e));
      if (!place) continue;
      relation = *place;
      const bool describes = std::none_of(
          relation.constraints.begin(), relation.constraints.end(), [](const auto& c) {
            return c.relation == constraints::Relation::kInRegion &&
                   c.region == constraints::Region::kAnywhere;
          });
      if (describes && !relation.constraints.empty()) {
        read = true;
        break;
      }
    }
    if (!read) continue;
    std::vector<std::pair<double, std::string>> hits;
    std::vector<std::pair<double, std::string>> graded;  // every candidate, by margin
    for (const std::string& id : Heads(Joined(t, b, split))) {
      bool self = false;
      for (const auto& c : relation.constraints)
        self = self || std::find(c.reference.begin(), c.reference.end(), id) != c.reference.end();
      if (self || !scene_.Find(id)) continue;
      try {
        double margin = std::numeric_limits<double>::infinity();
        bool holds = true;
        for (const auto& check :
             constraints::CheckInScene(scene_, constraints::ConstraintSet::For(id, relation.constraints))) {
          holds = holds && check.holds;
          margin = std::min(margin, check.margin);
        }
        if (holds) hits.emplace_back(-margin, id);
        if (!among_.empty()) graded.emplace_back(-margin, id);
      } catch (const scene::InputError&) {
      }
    }
    // Among the candidates of a question ("the one by the mug"), the one the words fit best,
    // when none fits them strictly and one fits clearly better than the rest.
    if (hits.empty() && !among_.empty()) {
      std::erase_if(graded, [&](const auto& g) {
        return std::find(among_.begin(), among_.end(), g.second) == among_.end();
      });
      std::stable_sort(graded.begin(), graded.end());
      if (graded.size() == 1 || (graded.size() > 1 && graded[1].first - graded[0].first > 0.03))
        hits.push_back(graded.front());
    }
    if (hits.empty()) {
      throw Unknown(scene_, Joined(t, b, e),
                    ": no " + Joined(t, b, split) + " is " + Quote(text, t, relation_start, e));
    }
    std::stable_sort(hits.begin(), hits.end());
    Resolved r;
    r.ids = {hits.front().second};
    // "everything that's on the plate", "the apples in the bowl", "all the fruit near the mug":
    // every object the description fits.
    const std::string last = t[split - 1].text;
    const bool many = Is(t, b, {"all", "every", "everything", "both", "each"}) ||
                      Is(t, split - 1, {"everything", "things", "objects", "items", "stuff"}) ||
                      (Singular(last) != last && !lexicon_.IsMassNoun(last)) ||
                      (collective_ && lexicon_.IsMassNoun(last));
    // "the apple that isn't on the plate" with two such apples: which? (Unless one fits clearly
    // better, or any will do: "an apple that …".) What only says where an object is not fits
    // every such object alike.
    const bool any = Is(t, b, {"a", "an", "any", "some", "whichever", "one"});
    const bool negative =
        std::all_of(relation.constraints.begin(), relation.constraints.end(),
                    [](const constraints::Constraint& c) { return c.negated; });
    // Being in or on something holds or not: what is in the bowl is in it alike.
    const bool contained =
        std::all_of(relation.constraints.begin(), relation.constraints.end(),
                    [](const constraints::Constraint& c) {
                      return c.relation == constraints::Relation::kInside ||
                             c.relation == constraints::Relation::kOnTopOf;
                    });
    const double alike = negative || contained ? std::numeric_limits<double>::infinity() : 0.03;
    if (!many && !any && hits.size() > 1 && hits[1].first - hits[0].first < alike) {
      std::vector<std::string> tied;
      for (const auto& [margin, id] : hits) {
        if (margin - hits[0].first < alike) tied.push_back(id);
      }
      throw Ambiguous(Joined(t, b, e), tied);
    }
    if (many) {
      r.ids.clear();
      for (const auto& [margin, id] : hits) r.ids.push_back(id);
      r.group = r.ids.size() > 1;
    }
    for (const constraints::Constraint& c : relation.constraints) {
      r.inner.insert(r.inner.end(), c.reference.begin(), c.reference.end());
    }
    return r;
  }
  return std::nullopt;
}

}  // namespace placewise::language
