// The phrase grammar: an English location ("to the left of the plate", "between the apple and
// the orange", "on my left", "in the middle of the table") → the constraint language. It is the
// offline placing reasoner and what `placewise place --where` reads.
//
//   ConstraintSet set = ParsePlacementPhrase("next to the red bowl, from my side", scene,
//   "025_mug");
//
// References are resolved with ResolveReference (ids, names, synonyms, colours,
// categories, "the other objects"); the object being placed never counts as a reference.
// Viewpoints: "to your left" / "from your side" = robot frame (the default), "on my left" /
// "from my side" / "from my point of view" = user frame, "relative to the plate" / "in the
// plate's frame" = object frame. Distances ("10 cm to the left of", "within 20 cm of",
// "at least 40 cm from") set the constraint's gap thresholds.
//
// More of what it reads: "on" a container means inside it and "in" a support means on it; "on
// the table" is anywhere, "on the left side of the table" a side region, "in the front left
// corner" two regions; "in front of me" is the user's side of the table; "the mug to the left of
// the plate" while placing the mug skips the mug; clauses join with "and", commas or nothing
// ("left of the plate near the apple"). A distance on its own ("10 cm from the plate") is near,
// or far_from from 0.35 m on.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <placewise/constraints/constraint.h>
#include <placewise/language/lexicon.h>
#include <placewise/language/reference.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene.h>

namespace placewise::language {

using constraints::ConstraintSet;

// The text is not a location the grammar knows. The message quotes the part it could not read
// and gives an example of what it understands.
class PhraseError : public scene::InputError {
 public:
  explicit PhraseError(const std::string& message) : scene::InputError("where", message) {}
};

// The location is off the table or out of the robot's world: "behind me", "on the floor".
class OffTableError : public PhraseError {
 public:
  explicit OffTableError(const std::string& message) : PhraseError(message) {}
};

// "inside" or "into" something that holds nothing inside: "into the tuna can".
class NotAContainerError : public PhraseError {
 public:
  explicit NotAContainerError(const std::string& message) : PhraseError(message) {}
};

struct PhraseOptions {
  const Lexicon* lexicon = &Lexicon::Builtin();
  // How the location's noun phrases resolve: by default ResolveReference (ids, names, colours,
  // categories, selectors); the command grammar passes its own (pronouns, superlatives,
  // ordinals, typos, the discourse). It gets the phrase and the ids it may not name, and returns
  // the match or the ReferenceError.
  std::function<OrError<ReferenceMatch>(std::string_view phrase,
                                        const std::vector<std::string>& exclude)>
      resolve;
  // Where the default resolver's answers are kept across parses of the same scene (the command
  // grammar reads many places in one scene); null: each parse keeps its own.
  LookUpCache* lookups = nullptr;
};

// Throws PhraseError when the phrase cannot be read, ReferenceError when a reference is unknown
// or ambiguous (listing the candidates).
ConstraintSet ParsePlacementPhrase(std::string_view text, const scene::Scene& scene,
                                   std::string_view object, const PhraseOptions& options = {});
// ParsePlacementPhrase, but words that read as no location at all (too long, not UTF-8, nothing
// the grammar understands) are the returned PhraseError, not a throw: the command grammar tries
// hundreds of spans that are not places. Every other error (a reference, a place off the table
// or in something that is not a container) is still thrown.
std::variant<ConstraintSet, PhraseError> ReadPlacementPhrase(std::string_view text,
                                                            const scene::Scene& scene,
                                                            std::string_view object,
                                                            const PhraseOptions& options = {});

// Whether `text` can begin a location the grammar reads, without parsing it ("right to the
// banana" can, "pear in the bowl" cannot, when the object placed is not named first): a cheap
// test before ParsePlacementPhrase, true for everything that parses.
bool MayStartPlacePhrase(std::string_view text, const scene::Scene& scene,
                         const PhraseOptions& options = {});

// How many tokens (of Tokenize(text)) a viewpoint at the start of `text` takes ("from where I'm
// standing, put …" → 5), 0 when it starts with none: a command may say whose left first.
std::size_t LeadingViewpointLength(std::string_view text, const scene::Scene& scene,
                                   const PhraseOptions& options = {});

}  // namespace placewise::language
