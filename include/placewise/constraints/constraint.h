// The constraint language: symbolic spatial relations between the object being placed and
// references in the scene. What the placing reasoner (a model or the phrase grammar) writes and
// the placement solver reads. It never holds coordinates of the answer.
//
//   ConstraintSet set = ParseConstraintSet(R"({"object": "025_mug", "constraints": [
//       {"relation": "left_of", "reference": "029_plate"},
//       {"relation": "near", "reference": ["013_apple", "017_orange"], "weight": 0.5}]})", &scene);
//   std::string why = Describe(set.constraints[0]);      // "to the left of 029_plate"
//
// A reference is one id or a list of ids (a group whose footprints count as one convex hull).
// Directions are in the constraint's frame: "robot" (default: left = +y, in front = −x), "user"
// (across the table: left = −y, in front = +x) or "object" (the reference's own axes).
// Two relations carry no reference: in_region (a part of the table) and at (within a tolerance
// of a point of the table: where an object stood before, for "put it back"; the language module
// writes it, the model placer's schema does not offer it). Any constraint may be negated
// ("not": true): it holds where the relation does not ("not inside the bowl").
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/scene/scene.h>

namespace placewise::constraints {

enum class Relation {
  kLeftOf,
  kRightOf,
  kInFrontOf,
  kBehind,
  kNextTo,
  kNear,
  kFarFrom,
  kOnTopOf,
  kInside,
  kBetween,
  kInRegion,
  kAt,
};

enum class Frame { kRobot, kUser, kObject };

enum class Region { kCenter, kLeftSide, kRightSide, kFrontSide, kBackSide, kAnywhere };

std::span<const Relation> AllRelations();
const char* RelationName(Relation relation);  // "left_of"
std::optional<Relation> RelationNamed(std::string_view name);
std::vector<std::string> RelationNames();
const char* FrameName(Frame frame);
std::optional<Frame> FrameNamed(std::string_view name);
const char* RegionName(Region region);
std::optional<Region> RegionNamed(std::string_view name);
std::vector<std::string> RegionNames();

bool IsDirectional(Relation relation);  // left_of, right_of, in_front_of, behind
// on_top_of and inside decide the object's height; the others leave it on the table.
bool SetsHeight(Relation relation);
bool NeedsReference(Relation relation);  // every relation but in_region and at

// Per-constraint overrides of the relation's thresholds (metres, radians).
struct Thresholds {
  std::optional<double> min_gap;    // least gap to the reference (far_from; disjointness)
  std::optional<double> max_gap;    // largest gap (directional, next_to, near)
  std::optional<double> max_angle;  // directional: largest angle off the axis
  std::optional<double> gap;        // preferred gap: where a person would put it
  std::optional<double> t_min;      // between: range of the projection on the segment
  std::optional<double> t_max;
  std::optional<double> max_offset;  // between: largest distance from the segment
  std::optional<double> tolerance;   // at: largest distance of the centroid from the point

  bool operator==(const Thresholds&) const = default;
};

struct Constraint {
  Relation relation = Relation::kInRegion;
  std::vector<std::string> reference;  // ids; a group when several (between: exactly [B, C])
  Frame frame = Frame::kRobot;
  Region region = Region::kAnywhere;  // in_region only
  scene::Point2 point = scene::Point2::Zero();  // at only: table frame (metres)
  bool negated = false;                         // holds where the relation does not
  double weight = 1.0;                // scales this constraint's preference in the objective
  bool required = true;               // false: preferred, reported, but not needed to place
  Thresholds thresholds;

  // A relation to one reference or a group, and a region of the table: the common cases.
  static Constraint Relative(Relation relation, std::vector<std::string> reference,
                             Frame frame = Frame::kRobot);
  static Constraint InRegion(Region region, Frame frame = Frame::kRobot);
  static Constraint At(const scene::Point2& point, double tolerance);
  // The same constraint, negated.
  Constraint Not() const;

  bool operator==(const Constraint&) const = default;
};

struct ConstraintSet {
  std::string object;  // id in the scene, or a catalog class for a held object
  std::vector<Constraint> constraints;
  std::optional<double> yaw;  // fixes the yaw; otherwise the solver may turn the object

  static ConstraintSet For(std::string object, std::vector<Constraint> constraints = {});

  bool operator==(const ConstraintSet&) const = default;
};

// The thresholds in force: the overrides, or the relation's defaults (docs/constraints.md's table).
struct Limits {
  double min_gap = 0.0;
  double max_gap = 0.0;
  double max_angle = 0.0;
  double gap = 0.0;
  double t_min = 0.0;
  double t_max = 0.0;
  double max_offset = 0.0;
  double tolerance = 0.0;
};
Limits LimitsOf(const Constraint& constraint);

// Parses the constraint JSON. Unknown fields, relations, frames and regions are errors with the
// nearest valid name. With a scene, references are checked too (see ValidateConstraintSet).
// Throws scene::InputError naming the field ("constraints[1].relation").
ConstraintSet ParseConstraintSet(std::string_view json_text, const scene::Scene* scene = nullptr);
// Checks references against the scene: every id exists (else the message lists the scene's ids),
// `between` has two distinct references, on_top_of / inside and frame "object" have one, and
// nothing refers to the object itself.
void ValidateConstraintSet(const ConstraintSet& set, const scene::Scene& scene);
std::string WriteConstraintSet(const ConstraintSet& set);
// One constraint as the JSON object of the constraint language.
std::string WriteConstraint(const Constraint& constraint);

// Whether the constraint decides the object's height: a support or container it must rest on
// (on_top_of, inside, not negated).
bool SetsHeight(const Constraint& constraint);

// "to the left of 029_plate", "between 013_apple and 017_orange",
// "in the centre of the table (from the user's side)", "not inside 024_bowl",
// "within 0.020 m of (0.100, 0.200)".
std::string Describe(const Constraint& constraint);
// "029_plate" or "[013_apple, 017_orange]".
std::string ReferenceText(const Constraint& constraint);

}  // namespace placewise::constraints
