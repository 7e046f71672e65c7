#include <placewise/constraints/constraint.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <numbers>

#include <placewise/scene/error.h>
#include <placewise/scene/names.h>
#include "scene/json_util.h"

namespace placewise::constraints {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;
using scene::InputError;

constexpr std::array kRelations = {Relation::kLeftOf,  Relation::kRightOf, Relation::kInFrontOf,
                                   Relation::kBehind,  Relation::kNextTo,  Relation::kNear,
                                   Relation::kFarFrom, Relation::kOnTopOf, Relation::kInside,
                                   Relation::kBetween, Relation::kInRegion, Relation::kAt};
constexpr std::array kRegions = {Region::kCenter,    Region::kLeftSide, Region::kRightSide,
                                 Region::kFrontSide, Region::kBackSide, Region::kAnywhere};

const std::vector<std::string> kSetKeys = {"object", "constraints", "yaw"};
const std::vector<std::string> kConstraintKeys = {
    "relation", "reference", "frame", "region", "weight", "required",  "min_gap",
    "max_gap",  "max_angle", "gap",   "t_min",  "t_max",  "max_offset", "point", "tolerance", "not"};

std::optional<double> OptionalNumber(const json& object, const char* key, const std::string& field,
                                     bool positive) {
  if (!object.contains(key)) return std::nullopt;
  const double value = scene::ReadNumber(object, key, field);
  if (value < 0.0 || (positive && value == 0.0)) {
    throw InputError(field + "." + key, std::string("must be ") + (positive ? "positive" : "≥ 0") +
                                            ", got " + scene::FormatNumber(value));
  }
  return value;
}

Constraint ParseConstraint(const json& value, const std::string& field) {
  if (!value.is_object())
    throw InputError(field, "expected an object with \"relation\" and \"reference\"");
  scene::CheckKeys(value, field, kConstraintKeys);
  Constraint constraint;
  if (!value.contains("relation"))
    throw InputError(field + ".relation",
                     "missing (one of " + scene::JoinList(RelationNames()) + ")");
  if (!value.at("relation").is_string())
    throw InputError(field + ".relation", "expected a relation name");
  const std::string name = value.at("relation").get<std::string>();
  const auto relation = RelationNamed(name);
  if (!relation) {
    const auto names = RelationNames();
    const std::string hint = scene::DidYouMean(name, names);
    throw InputError(field + ".relation",
                     "unknown relation \"" + scene::Printable(name, 40) + "\"" +
                         (hint.empty() ? " (one of " + scene::JoinList(names) + ")" : hint));
  }
  constraint.relation = *relation;
  if (value.contains("reference")) {
    const json& reference = value.at("reference");
    if (reference.is_string()) {
      constraint.reference.push_back(reference.get<std::string>());
    } else if (reference.is_array()) {
      if (reference.size() > scene::limits::kReferences) {
        throw InputError(field + ".reference",
                         "a constraint refers to at most " +
                             std::to_string(scene::limits::kReferences) + " objects, got " +
                             std::to_string(reference.size()));
      }
      for (std::size_t i = 0; i < reference.size(); ++i) {
        if (!reference[i].is_string()) {
          throw InputError(field + ".reference[" + std::to_string(i) + "]",
                           "expected an object id");
        }
        constraint.reference.push_back(reference[i].get<std::string>());
      }
    } else {
      throw InputError(field + ".reference", "expected an id or a list of ids");
    }
    for (const std::string& id : constraint.reference) {
      if (id.empty()) throw InputError(field + ".reference", "an id is empty");
    }
  }
  if (NeedsReference(constraint.relation) && constraint.reference.empty()) {
    throw InputError(field + ".reference",
                     std::string(RelationName(constraint.relation)) + " needs a reference");
  }
  if (constraint.relation == Relation::kBetween && constraint.reference.size() != 2) {
    throw InputError(field + ".reference", "between needs two references [B, C], got " +
                                               std::to_string(constraint.reference.size()));
  }
  if (value.contains("frame")) {
    const std::string frame =
        value.at("frame").is_string() ? value.at("frame").get<std::string>() : "";
    const auto parsed = FrameNamed(frame);
    if (!parsed) {
      const std::vector<std::string> frames = {"robot", "user", "object"};
      throw InputError(field + ".frame", "unknown frame \"" + scene::Printable(frame, 40) + "\"" +
                                             scene::DidYouMean(frame, frames) +
                                             " (robot, user or object)");
    }
    constraint.frame = *parsed;
  }
  if (value.contains("region")) {
    if (constraint.relation != Relation::kInRegion) {
      throw InputError(field + ".region", "only in_region takes a region");
    }
    const std::string region =
        value.at("region").is_string() ? value.at("region").get<std::string>() : "";
    const auto parsed = RegionNamed(region);
    if (!parsed) {
      const auto regions = RegionNames();
      const std::string hint = scene::DidYouMean(region, regions);
      throw InputError(field + ".region",
                       "unknown region \"" + scene::Printable(region, 40) + "\"" +
                           (hint.empty() ? " (one of " + scene::JoinList(regions) + ")" : hint));
    }
    constraint.region = *parsed;
  } else if (constraint.relation == Relation::kInRegion) {
    throw InputError(field + ".region",
                     "in_region needs a region (one of " + scene::JoinList(RegionNames()) + ")");
  }
  if (constraint.relation == Relation::kInRegion && !constraint.reference.empty()) {
    throw InputError(field + ".reference", "in_region takes a region, not a reference");
  }
  if (constraint.relation == Relation::kAt) {
    if (!constraint.reference.empty())
      throw InputError(field + ".reference", "at takes a point, not a reference");
    if (!value.contains("point"))
      throw InputError(field + ".point", "at needs a point [x, y] of the table (metres)");
    const json& point = value.at("point");
    if (!point.is_array() || point.size() != 2)
      throw InputError(field + ".point", "expected [x, y] in metres, got " + scene::EchoJson(point));
    constraint.point = {scene::ReadNumber(point[0], field + ".point[0]"),
                        scene::ReadNumber(point[1], field + ".point[1]")};
  } else {
    if (value.contains("point")) throw InputError(field + ".point", "only at takes a point");
    if (value.contains("tolerance"))
      throw InputError(field + ".tolerance", "only at takes a tolerance");
  }
  if (value.contains("not")) {
    if (!value.at("not").is_boolean()) throw InputError(field + ".not", "expected true or false");
    constraint.negated = value.at("not").get<bool>();
  }
  if (value.contains("weight")) constraint.weight = *OptionalNumber(value, "weight", field, true);
  if (value.contains("required")) {
    if (!value.at("required").is_boolean())
      throw InputError(field + ".required", "expected true or false");
    constraint.required = value.at("required").get<bool>();
  }
  Thresholds& t = constraint.thresholds;
  t.min_gap = OptionalNumber(value, "min_gap", field, false);
  t.max_gap = OptionalNumber(value, "max_gap", field, true);
  t.max_angle = OptionalNumber(value, "max_angle", field, true);
  t.gap = OptionalNumber(value, "gap", field, false);
  t.t_min = OptionalNumber(value, "t_min", field, false);
  t.t_max = OptionalNumber(value, "t_max", field, false);
  t.max_offset = OptionalNumber(value, "max_offset", field, true);
  t.tolerance = OptionalNumber(value, "tolerance", field, true);
  if (t.max_angle && *t.max_angle >= std::numbers::pi / 2) {
    throw InputError(field + ".max_angle", "must be below π/2 rad (radians, not degrees)");
  }
  const Limits limits = LimitsOf(constraint);
  if (limits.max_gap > 0.0 && limits.min_gap > limits.max_gap) {
    throw InputError(field + ".min_gap", "is larger than max_gap");
  }
  if (constraint.relation == Relation::kBetween &&
      !(limits.t_min < limits.t_max && limits.t_max <= 1.0)) {
    throw InputError(field + ".t_min", "need 0 ≤ t_min < t_max ≤ 1");
  }
  return constraint;
}

ordered_json ConstraintJson(const Constraint& c) {
  ordered_json out;
  out["relation"] = RelationName(c.relation);
  if (c.relation == Relation::kInRegion) {
    out["region"] = RegionName(c.region);
  } else if (c.relation == Relation::kAt) {
    out["point"] = {c.point.x(), c.point.y()};
  } else if (c.reference.size() == 1 && c.relation != Relation::kBetween) {
    out["reference"] = c.reference.front();
  } else {
    out["reference"] = c.reference;
  }
  if (c.frame != Frame::kRobot) out["frame"] = FrameName(c.frame);
  if (c.weight != 1.0) out["weight"] = c.weight;
  if (!c.required) out["required"] = false;
  const Thresholds& t = c.thresholds;
  if (t.min_gap) out["min_gap"] = *t.min_gap;
  if (t.max_gap) out["max_gap"] = *t.max_gap;
  if (t.max_angle) out["max_angle"] = *t.max_angle;
  if (t.gap) out["gap"] = *t.gap;
  if (t.t_min) out["t_min"] = *t.t_min;
  if (t.t_max) out["t_max"] = *t.t_max;
  if (t.max_offset) out["max_offset"] = *t.max_offset;
  if (t.tolerance) out["tolerance"] = *t.tolerance;
  if (c.negated) out["not"] = true;
  return out;
}

const char* RegionPhrase(Region region) {
  switch (region) {
    case Region::kCenter:
      return "in the centre of the table";
    case Region::kLeftSide:
      return "on the left side of the table";
    case Region::kRightSide:
      return "on the right side of the table";
    case Region::kFrontSide:
      return "at the front of the table";
    case Region::kBackSide:
      return "at the back of the table";
    case Region::kAnywhere:
      return "anywhere on the table";
  }
  return "?";
}

}  // namespace

Constraint Constraint::Relative(Relation relation, std::vector<std::string> reference,
                                Frame frame) {
  Constraint c;
  c.relation = relation;
  c.reference = std::move(reference);
  c.frame = frame;
  return c;
}

Constraint Constraint::InRegion(Region region, Frame frame) {
  Constraint c;
  c.relation = Relation::kInRegion;
  c.region = region;
  c.frame = frame;
  return c;
}

Constraint Constraint::At(const scene::Point2& point, double tolerance) {
  Constraint c;
  c.relation = Relation::kAt;
  c.point = point;
  c.thresholds.tolerance = tolerance;
  return c;
}

Constraint Constraint::Not() const {
  Constraint c = *this;
  c.negated = !c.negated;
  return c;
}

ConstraintSet ConstraintSet::For(std::string object, std::vector<Constraint> constraints) {
  ConstraintSet set;
  set.object = std::move(object);
  set.constraints = std::move(constraints);
  return set;
}

std::span<const Relation> AllRelations() { return kRelations; }

const char* RelationName(Relation relation) {
  switch (relation) {
    case Relation::kLeftOf:
      return "left_of";
    case Relation::kRightOf:
      return "right_of";
    case Relation::kInFrontOf:
      return "in_front_of";
    case Relation::kBehind:
      return "behind";
    case Relation::kNextTo:
      return "next_to";
    case Relation::kNear:
      return "near";
    case Relation::kFarFrom:
      return "far_from";
    case Relation::kOnTopOf:
      return "on_top_of";
    case Relation::kInside:
      return "inside";
    case Relation::kBetween:
      return "between";
    case Relation::kInRegion:
      return "in_region";
    case Relation::kAt:
      return "at";
  }
  return "?";
}

std::optional<Relation> RelationNamed(std::string_view name) {
  for (Relation relation : kRelations) {
    if (name == RelationName(relation)) return relation;
  }
  return std::nullopt;
}

std::vector<std::string> RelationNames() {
  std::vector<std::string> out;
  for (Relation relation : kRelations) out.emplace_back(RelationName(relation));
  return out;
}

const char* FrameName(Frame frame) {
  switch (frame) {
    case Frame::kRobot:
      return "robot";
    case Frame::kUser:
      return "user";
    case Frame::kObject:
      return "object";
  }
  return "?";
}

std::optional<Frame> FrameNamed(std::string_view name) {
  if (name == "robot") return Frame::kRobot;
  if (name == "user") return Frame::kUser;
  if (name == "object") return Frame::kObject;
  return std::nullopt;
}

const char* RegionName(Region region) {
  switch (region) {
    case Region::kCenter:
      return "center";
    case Region::kLeftSide:
      return "left_side";
    case Region::kRightSide:
      return "right_side";
    case Region::kFrontSide:
      return "front_side";
    case Region::kBackSide:
      return "back_side";
    case Region::kAnywhere:
      return "anywhere";
  }
  return "?";
}

std::optional<Region> RegionNamed(std::string_view name) {
  for (Region region : kRegions) {
    if (name == RegionName(region)) return region;
  }
  return std::nullopt;
}

std::vector<std::string> RegionNames() {
  std::vector<std::string> out;
  for (Region region : kRegions) out.emplace_back(RegionName(region));
  return out;
}

bool IsDirectional(Relation relation) {
  return relation == Relation::kLeftOf || relation == Relation::kRightOf ||
         relation == Relation::kInFrontOf || relation == Relation::kBehind;
}

bool SetsHeight(Relation relation) {
  return relation == Relation::kOnTopOf || relation == Relation::kInside;
}

bool NeedsReference(Relation relation) {
  return relation != Relation::kInRegion && relation != Relation::kAt;
}

bool SetsHeight(const Constraint& constraint) {
  return SetsHeight(constraint.relation) && !constraint.negated;
}

Limits LimitsOf(const Constraint& constraint) {
  Limits limits;
  switch (constraint.relation) {
    case Relation::kLeftOf:
    case Relation::kRightOf:
    case Relation::kInFrontOf:
    case Relation::kBehind:
      limits.max_gap = 0.25;
      limits.max_angle = std::numbers::pi / 4;
      limits.gap = 0.05;
      break;
    case Relation::kNextTo:
      limits.max_gap = 0.10;
      limits.gap = 0.03;
      break;
    case Relation::kNear:
      limits.max_gap = 0.20;
      limits.gap = 0.05;
      break;
    case Relation::kFarFrom:
      limits.min_gap = 0.35;
      limits.gap = 0.40;
      break;
    case Relation::kBetween:
      limits.t_min = 0.25;
      limits.t_max = 0.75;
      limits.max_offset = 0.10;
      break;
    case Relation::kAt:
      limits.tolerance = 0.02;
      break;
    case Relation::kOnTopOf:
    case Relation::kInside:
    case Relation::kInRegion:
      break;
  }
  const Thresholds& t = constraint.thresholds;
  if (t.tolerance) limits.tolerance = *t.tolerance;
  if (t.min_gap) limits.min_gap = *t.min_gap;
  if (t.max_gap) limits.max_gap = *t.max_gap;
  if (t.max_angle) limits.max_angle = *t.max_angle;
  if (t.t_min) limits.t_min = *t.t_min;
  if (t.t_max) limits.t_max = *t.t_max;
  if (t.max_offset) limits.max_offset = *t.max_offset;
  if (t.gap) {
    limits.gap = *t.gap;
  } else if (constraint.relation == Relation::kFarFrom) {
    limits.gap = limits.min_gap + 0.05;
  }
  if (limits.max_gap > 0.0) limits.gap = std::clamp(limits.gap, limits.min_gap, limits.max_gap);
  return limits;
}

ConstraintSet ParseConstraintSet(std::string_view json_text, const scene::Scene* scene) {
  const json document = scene::ParseJsonDocument(json_text, "constraint");
  if (!document.is_object())
    throw InputError("", "a constraint set is a JSON object with \"object\" and \"constraints\"");
  scene::CheckKeys(document, "", kSetKeys);
  ConstraintSet set;
  if (!document.contains("object") || !document.at("object").is_string() ||
      document.at("object").get<std::string>().empty()) {
    throw InputError("object", "expected the id of the object to place");
  }
  set.object = document.at("object").get<std::string>();
  if (!document.contains("constraints") || !document.at("constraints").is_array()) {
    throw InputError("constraints", "expected a list of constraints");
  }
  const json& list = document.at("constraints");
  if (list.size() > scene::limits::kConstraints) {
    throw InputError("constraints", "a placement takes at most " +
                                        std::to_string(scene::limits::kConstraints) +
                                        " constraints, got " + std::to_string(list.size()));
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    set.constraints.push_back(ParseConstraint(list[i], "constraints[" + std::to_string(i) + "]"));
  }
  if (document.contains("yaw") && !document.at("yaw").is_null())
    set.yaw = scene::ReadNumber(document.at("yaw"), "yaw");
  if (scene) ValidateConstraintSet(set, *scene);
  return set;
}

void ValidateConstraintSet(const ConstraintSet& set, const scene::Scene& scene) {
  const std::vector<std::string> ids = scene.ids();
  for (std::size_t i = 0; i < set.constraints.size(); ++i) {
    const Constraint& c = set.constraints[i];
    const std::string field = "constraints[" + std::to_string(i) + "].reference";
    for (const std::string& id : c.reference) {
      if (id == set.object) {
        throw InputError(field, scene::Printable(set.object, 60) + " cannot be placed relative to itself");
      }
      if (!scene.Find(id)) {
        const std::string hint = scene::DidYouMean(id, ids);
        throw InputError(field, "reference '" + scene::Printable(id, 60) + "' is not in the scene" + hint + " (" +
                                    (ids.empty() ? std::string("the table is empty")
                                                 : "objects: " + scene::JoinList(ids, 30)) +
                                    ")");
      }
    }
    for (std::size_t a = 0; a < c.reference.size(); ++a) {
      for (std::size_t b = a + 1; b < c.reference.size(); ++b) {
        if (c.reference[a] == c.reference[b]) {
          throw InputError(field, "'" + scene::Printable(c.reference[a], 60) + "' appears twice");
        }
      }
    }
    if ((c.relation == Relation::kOnTopOf || c.relation == Relation::kInside) &&
        c.reference.size() != 1) {
      throw InputError(field, std::string(RelationName(c.relation)) + " takes one reference, got " +
                                  std::to_string(c.reference.size()));
    }
    if (c.frame == Frame::kObject && c.reference.size() != 1) {
      throw InputError("constraints[" + std::to_string(i) + "].frame",
                       "frame \"object\" needs a single reference whose axes it uses");
    }
  }
}

std::string WriteConstraintSet(const ConstraintSet& set) {
  ordered_json out;
  out["object"] = set.object;
  out["constraints"] = ordered_json::array();
  for (const Constraint& c : set.constraints) out["constraints"].push_back(ConstraintJson(c));
  if (set.yaw) out["yaw"] = *set.yaw;
  return out.dump(2) + "\n";
}

std::string WriteConstraint(const Constraint& constraint) {
  return ConstraintJson(constraint).dump();
}

std::string ReferenceText(const Constraint& constraint) {
  if (constraint.reference.size() == 1) return constraint.reference.front();
  std::string out = "[";
  for (std::size_t i = 0; i < constraint.reference.size(); ++i) {
    if (i > 0) out += ", ";
    out += constraint.reference[i];
  }
  return out + "]";
}

std::string Describe(const Constraint& c) {
  const std::string reference = ReferenceText(c);
  std::string text;
  switch (c.relation) {
    case Relation::kLeftOf:
      text = "to the left of " + reference;
      break;
    case Relation::kRightOf:
      text = "to the right of " + reference;
      break;
    case Relation::kInFrontOf:
      text = "in front of " + reference;
      break;
    case Relation::kBehind:
      text = "behind " + reference;
      break;
    case Relation::kNextTo:
      text = "next to " + reference;
      break;
    case Relation::kNear:
      text = "near " + reference;
      break;
    case Relation::kFarFrom:
      text = "far from " + reference;
      break;
    case Relation::kOnTopOf:
      text = "on top of " + reference;
      break;
    case Relation::kInside:
      text = "inside " + reference;
      break;
    case Relation::kBetween:
      text = "between " + c.reference.at(0) + " and " + c.reference.at(1);
      break;
    case Relation::kInRegion:
      text = RegionPhrase(c.region);
      break;
    case Relation::kAt: {
      char buffer[96];
      std::snprintf(buffer, sizeof buffer, "within %s of (%.3f, %.3f)",
                    scene::FormatMetres(LimitsOf(c).tolerance).c_str(), c.point.x(), c.point.y());
      text = buffer;
      break;
    }
  }
  const bool directional_region = c.relation == Relation::kInRegion &&
                                  c.region != Region::kAnywhere && c.region != Region::kCenter;
  if ((IsDirectional(c.relation) || directional_region) && c.frame == Frame::kUser) {
    text += " (from the user's side)";
  } else if (IsDirectional(c.relation) && c.frame == Frame::kObject) {
    text += " (in " + reference + "'s own frame)";
  }
  // A distance that was asked for: "to the left of 029_plate, 0.270–0.330 m away".
  const Thresholds& t = c.thresholds;
  if (t.min_gap && t.max_gap && c.relation != Relation::kBetween) {
    char band[64];
    std::snprintf(band, sizeof band, ", %.3f–%.3f m away", *t.min_gap, *t.max_gap);
    text += band;
  }
  return c.negated ? "not " + text : text;
}

}  // namespace placewise::constraints
