// Resolves what people call objects to scene ids: an id, a name or synonym, a colour, a
// category, "the other objects", with positional selectors ("the leftmost apple").
//
//   ReferenceMatch m = ResolveReference(scene, "the fruits", {.exclude = {"011_banana"}});
//   // m.ids = {"013_apple", "017_orange"}, m.group = true
//   ResolveReference(scene, "the apple", {});   // throws ReferenceError (ambiguous) with two
//   apples
//
// Singular phrases must name exactly one object; plural ones, categories and "other" name a group.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <variant>
#include <vector>

#include <placewise/constraints/constraint.h>
#include <placewise/language/discourse.h>
#include <placewise/language/lexicon.h>
#include <placewise/language/text.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene.h>

namespace placewise::language {

using scene::InputError;
using scene::Scene;

struct ReferenceMatch {
  std::vector<std::string> ids;  // scene order
  bool group = false;            // several objects meant together ("the fruits")
  std::string phrase;            // the phrase as given
};

class ReferenceError : public InputError {
 public:
  enum class Kind {
    kUnknown,    // nothing in the scene answers to the phrase
    kAmbiguous,  // a singular phrase names several objects
    kMissing,    // it names a thing that is not on the table ("the knife", "the pineapple")
    kNoContext,  // a pronoun with nothing said or held before ("put it there")
  };
  ReferenceError(Kind kind, std::string phrase, std::vector<std::string> candidates,
                 const std::string& message)
      : InputError("reference", message),
        kind_(kind),
        detail_(std::make_shared<const Detail>(Detail{std::move(phrase), std::move(candidates)})) {}

  Kind kind() const { return kind_; }
  const std::string& phrase() const { return detail_->phrase; }
  // Ambiguous: the objects it could mean. Unknown: the scene's ids. Missing: the word it names.
  const std::vector<std::string>& candidates() const { return detail_->candidates; }

 private:
  // Shared by copies: the grammar passes most errors up several readings before it drops them.
  struct Detail {
    std::string phrase;
    std::vector<std::string> candidates;
  };
  Kind kind_;
  std::shared_ptr<const Detail> detail_;
};

struct ResolveOptions {
  // Never part of the answer (the object being placed).
  std::vector<std::string> exclude;
  const Lexicon* lexicon = &Lexicon::Builtin();
  // What "the closest bowl" / "the nearest one" is closest to when no "to Y" follows (the object
  // being placed: "put the apple in the closest bowl"); "" or absent: the front, the user's side.
  std::string nearest_to;
};

ReferenceMatch ResolveReference(const Scene& scene, std::string_view phrase,
                                const ResolveOptions& options = {});

// A value, or the ReferenceError that says why there is none. The grammar tries many readings of
// a command and most of them fail: failing without a throw keeps that search cheap.
template <typename T>
using OrError = std::variant<T, ReferenceError>;

// ResolveReference without throwing.
OrError<ReferenceMatch> LookUpReference(const Scene& scene, std::string_view phrase,
                                        const ResolveOptions& options = {});

// LookUpReference's answers, kept by phrase and options, for one scene that does not change
// while the cache lives: the grammar looks the same phrases up under many readings of one
// command. A caller that looks up in scenes made from that one (an object on the table alone)
// tells them apart with `scene_tag`, one tag per scene. Not for sharing between threads. The
// answer is the cache's own, valid while the cache lives: most look-ups fail, and copying each
// error (its message, the scene's ids) would cost more than finding it.
class LookUpCache {
 public:
  const OrError<ReferenceMatch>& LookUp(const Scene& scene, std::string_view phrase,
                                 const ResolveOptions& options = {},
                                 std::string_view scene_tag = {});

 private:
  std::unordered_map<std::string, OrError<ReferenceMatch>> answers_;
};

// The value, or throws the error.
template <typename T>
T ValueOrThrow(OrError<T> outcome) {
  if (auto* error = std::get_if<ReferenceError>(&outcome)) throw std::move(*error);
  return std::get<T>(std::move(outcome));
}

// What people call an object: its catalog name ("banana", "extra large clamp"), or for a custom
// object the words of its id without what the scene says otherwise (colour, size) or numbers:
// "red_cube" → "cube", "small_red_cube" → "cube", "box_2" → "box", "tray" → "tray".
std::string EverydayName(const scene::Object& object, const Lexicon& lexicon = Lexicon::Builtin());

// True when `phrase` (lower case, no articles) is a word the resolver understands as the start
// of a noun phrase: a determiner, colour, selector, name, category or generic noun. Parsers use
// it to tell reference text from other words.
bool IsReferenceWord(std::string_view word, const Lexicon& lexicon = Lexicon::Builtin());

// Noun phrases of commands, beyond ResolveReference: pronouns and "the other one" from the
// discourse, lists ("the apple, the pear and the plum"), indefinites ("a fruit"), superlatives
// with a reference ("the apple closest to the plate"), ordinals ("the second can from the
// left"), similarity ("something similar to the banana in colour", even with no banana on the
// table), descriptions by place ("the object right to the banana"), typos ("the bananna", with a
// note) and words that change nothing ("the shiny apple", with a note). A phrase that names
// something not on the table is kMissing.
//
//   Referents referents(scene, &discourse);
//   Resolved r = referents.Resolve(tokens, 2, 5);   // r.ids, r.group, r.notes
struct Resolved {
  std::vector<std::string> ids;
  bool group = false;
  std::vector<std::string> notes;
  // The objects the description itself names ("the banana nearest the plate": 029_plate), for a
  // pronoun after it ("… on it").
  std::vector<std::string> inner;
};

// What one parse has resolved already, for its Referents to share: the grammar tries the same
// phrases under many readings of one command. Valid for one scene and one lexicon.
class ReferentCache {
 public:
  ReferentCache();
  ~ReferentCache();
  ReferentCache(const ReferentCache&) = delete;
  ReferentCache& operator=(const ReferentCache&) = delete;

  // The look-ups it keeps, for the location grammar's own (PhraseOptions::lookups).
  LookUpCache& lookups();

 private:
  friend class Referents;
  struct Data;
  std::unique_ptr<Data> data_;
};

class Referents {
 public:
  Referents(const Scene& scene, const Discourse* discourse,
            const Lexicon& lexicon = Lexicon::Builtin());

  // Objects the phrase may not name (the object being placed); `it` is what "it" means in the
  // clause at hand (the object just named), overriding the discourse.
  void set_exclude(std::vector<std::string> ids) { exclude_ = std::move(ids); }
  // A collective reading: "the fruit" is all of it, not a question (clearing, gathering, tasks).
  void set_collective(bool collective) { collective_ = collective; }
  void set_it(std::string id) { it_ = std::move(id); }
  // ResolveOptions::nearest_to.
  void set_nearest_to(std::string id) { nearest_to_ = std::move(id); }
  // Only these may be the answer (the candidates of a question); descriptions and superlatives
  // choose among them ("the one closer to the pear"). Empty: any object.
  void set_among(std::vector<std::string> ids) { among_ = std::move(ids); }
  // Shares what was resolved with other Referents of the same scene (null: none).
  void set_cache(ReferentCache* cache) { cache_ = cache; }

  // Tokens [begin, end) of `tokens` (of `text`); throws ReferenceError.
  Resolved Resolve(std::string_view text, const Tokens& tokens, std::size_t begin,
                   std::size_t end) const;
  Resolved Resolve(std::string_view phrase) const;
  // Resolve without throwing.
  OrError<Resolved> TryResolve(std::string_view text, const Tokens& tokens, std::size_t begin,
                               std::size_t end) const;
  OrError<Resolved> TryResolve(std::string_view phrase) const;

 private:
  OrError<Resolved> ResolveList(std::string_view text, const Tokens& t, std::size_t b,
                                std::size_t e, int depth) const;
  OrError<Resolved> ResolveOne(std::string_view text, const Tokens& t, std::size_t b,
                               std::size_t e, int depth) const;
  OrError<Resolved> ResolveOneOrThrow(std::string_view text, const Tokens& t, std::size_t b,
                                      std::size_t e, int depth) const;
  std::optional<Resolved> Pronoun(const std::string& phrase) const;
  std::optional<Resolved> Similar(std::string_view text, const Tokens& t, std::size_t b,
                                  std::size_t e, int depth) const;
  std::optional<Resolved> Closest(std::string_view text, const Tokens& t, std::size_t b,
                                  std::size_t e, int depth) const;
  std::optional<Resolved> Ordinal(const Tokens& t, std::size_t b, std::size_t e) const;
  std::optional<Resolved> Described(std::string_view text, const Tokens& t, std::size_t b,
                                    std::size_t e) const;
  std::vector<std::string> Heads(const std::string& head) const;
  OrError<Resolved> Base(const std::string& phrase) const;
  // LookUpReference and ParsePlacementPhrase through the cache (the shared one, or this
  // Referents' own).
  const OrError<ReferenceMatch>& CachedReference(const std::string& phrase,
                                          const ResolveOptions& options) const;
  std::optional<constraints::ConstraintSet> DescribedPlace(const std::string& where) const;

  const Scene& scene_;
  const Discourse* discourse_;
  const Lexicon& lexicon_;
  std::vector<std::string> exclude_;
  bool collective_ = false;
  std::string it_;
  std::string nearest_to_;
  ReferentCache* cache_ = nullptr;
  mutable std::shared_ptr<LookUpCache> own_lookups_;  // without a shared cache
  std::vector<std::string> among_;
};

}  // namespace placewise::language
