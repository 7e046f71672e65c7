// The location grammar's parse, between the parser (location.cc: words → clauses) and the
// lowering (location_lowering.cc: clauses → the constraint language). Internal to language/.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <placewise/constraints/constraint.h>
#include <placewise/scene/scene.h>

namespace placewise::language::internal {

// What a relation form says, before its reference is known.
enum class Prep {
  kLeft,
  kRight,
  kFront,
  kBack,
  kNextTo,
  kNear,
  kFar,
  kOn,
  kIn,
  kBetween,
  kMiddle,
  kAnywhere,
  kTo,  // "to the plate": onto a support, into a container, next to anything else
};

enum class Bound { kExact, kAtMost, kAtLeast };

// A distance as said: "10 cm", "within 20 cm", "at least 40 cm".
struct Quantity {
  Bound bound = Bound::kExact;
  double metres = 0.0;
  std::size_t begin = 0;  // tokens
  std::size_t end = 0;
};

// Whose directions: "from my side" (user), "from your side" (robot), "relative to the plate"
// (the plate's axes), "in its own frame" (each reference's own).
struct Viewpoint {
  constraints::Frame frame = constraints::Frame::kRobot;
  std::string object_id;  // kObject: whose axes (empty with `own`)
  bool own = false;
  std::string said;

  bool SameAs(const Viewpoint& other) const {
    return frame == other.frame && object_id == other.object_id && own == other.own;
  }
};

// What a noun phrase names.
struct Target {
  enum class Kind { kObjects, kTable, kPerson };
  Kind kind = Kind::kObjects;
  std::vector<std::string> ids;
  constraints::Frame person = constraints::Frame::kRobot;  // kPerson: "me" the user, "you" the robot
  std::string phrase;                                      // as written
};

// One clause of a location, as parsed.
struct Clause {
  enum class Kind {
    kForm,          // a relation form with its reference or none: "to the left of the plate"
    kBetween,       // between two references, or a group of two
    kRegions,       // "in the front left corner": regions of the table
    kDistanceFrom,  // "10 cm from the plate": near or far by the distance
    kDistance,      // a distance on its own ("by 10 cm"), for a neighbouring clause
    kViewpoint,     // a viewpoint on its own ("from my side"), for the whole location
    kAnywhere,      // "down", "anywhere"
  };
  Kind kind = Kind::kForm;
  Prep prep = Prep::kAnywhere;
  std::optional<Target> target;  // kForm (may be empty), kDistanceFrom, kBetween's first
  std::optional<Target> second;  // kBetween's second (none: `target` is a group of two)
  std::optional<constraints::Frame> owner;  // "on my left": the viewpoint is in the words
  std::optional<Quantity> distance;
  std::vector<constraints::Region> regions;      // kRegions
  std::optional<Viewpoint> viewpoint;            // said with the clause, or alone (kViewpoint)
  bool negated = false;                          // "not in the bowl", "except the plate"
  std::size_t begin = 0;                         // tokens
  std::size_t end = 0;
};

// What the lowering needs from the parse around it: the scene, the object being placed, and the
// words as written (for messages).
struct LoweringContext {
  const scene::Scene* scene = nullptr;
  std::string object;
  std::function<std::string(std::size_t begin, std::size_t end)> quote;
  std::string text;   // the whole location, as written
  std::string example;  // a location to suggest ("to the left of the plate")
};

// Whether the relation form takes a distance ("10 cm to the left of", "within 20 cm of").
bool TakesDistance(Prep prep);

// Checks that a clause makes sense on its own (throws PhraseError naming the words when it does
// not: "on" a group of three, a distance with "between", a person as a support). The parser calls
// it to choose between readings.
void CheckClause(const Clause& clause, const LoweringContext& context);

// The constraint set of a parsed location: distances said on their own go with the clause before
// (else after) them, viewpoints with their clause or the whole location, negations become "not",
// repeated constraints collapse, "anywhere" beside another constraint disappears. Throws
// PhraseError.
constraints::ConstraintSet LowerLocation(const std::vector<Clause>& clauses,
                                         const LoweringContext& context);

}  // namespace placewise::language::internal
