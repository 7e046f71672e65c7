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

#include <string>
#include <string_view>
#include <vector>

#include "language/lexicon.h"
#include "scene/error.h"
#include "scene/scene.h"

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
  };
  ReferenceError(Kind kind, std::string phrase, std::vector<std::string> candidates,
                 const std::string& message)
      : InputError("reference", message),
        kind_(kind),
        phrase_(std::move(phrase)),
        candidates_(std::move(candidates)) {}

  Kind kind() const { return kind_; }
  const std::string& phrase() const { return phrase_; }
  // Ambiguous: the objects it could mean. Unknown: the scene's ids.
  const std::vector<std::string>& candidates() const { return candidates_; }

 private:
  Kind kind_;
  std::string phrase_;
  std::vector<std::string> candidates_;
};

struct ResolveOptions {
  // Never part of the answer (the object being placed).
  std::vector<std::string> exclude;
  const Lexicon* lexicon = &Lexicon::Builtin();
};

ReferenceMatch ResolveReference(const Scene& scene, std::string_view phrase,
                                const ResolveOptions& options = {});

// True when `phrase` (lower case, no articles) is a word the resolver understands as the start
// of a noun phrase: a determiner, colour, selector, name, category or generic noun. Parsers use
// it to tell reference text from other words.
bool IsReferenceWord(std::string_view word, const Lexicon& lexicon = Lexicon::Builtin());

}  // namespace placewise::language
