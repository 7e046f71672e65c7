#include "tests/support/random_scenes.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <placewise/scene/catalog.h>
#include <placewise/scene/polygon.h>

namespace placewise::testing {

using constraints::Constraint;
using constraints::ConstraintSet;
using constraints::Frame;
using constraints::Region;
using constraints::Relation;

scene::Scene RandomScenes::Scene(const RandomSceneOptions& options) {
  scene::Scene scene;
  const int wanted = Integer(options.min_objects, options.max_objects);
  if (options.area_per_object > 0.0) {
    const double area =
        std::max(options.area_per_object * wanted, options.min_table.x() * options.min_table.y());
    scene.table.size = {std::sqrt(area * 1.5), std::sqrt(area / 1.5)};
  } else {
    scene.table.size = {Uniform(options.min_table.x(), options.max_table.x()),
                        Uniform(options.min_table.y(), options.max_table.y())};
  }
  if (options.robot_base) scene.keepouts.push_back({"robot base", options.robot_base(scene.table)});
  const auto& entries = scene::Catalog::Builtin().entries();
  std::vector<scene::Polygon2> footprints;  // of scene.objects, computed once
  for (int attempt = 0; attempt < 40 * wanted && static_cast<int>(scene.objects.size()) < wanted;
       ++attempt) {
    scene::Object object;
    if (Chance(options.custom_fraction)) {
      // Drawn one by one: the order in which a call's arguments are evaluated is up to the
      // compiler (gcc's last to first, clang's first to last), and the scenes must be the same
      // under both. This is gcc's order, which the seeds of the tests were chosen with.
      const double height = Uniform(0.02, 0.2);
      const double width = Uniform(0.03, 0.15);
      const double length = Uniform(0.03, 0.15);
      object = scene::MakeCustomObject("box_" + std::to_string(counter_++),
                                       scene::Shape::Box(length, width, height));
    } else {
      const scene::CatalogEntry& entry = entries[Integer(0, static_cast<int>(entries.size()) - 1)];
      const std::string id = scene.Find(entry.class_id)
                                 ? entry.class_id + "_" + std::to_string(counter_++)
                                 : entry.class_id;
      object = scene::MakeObject(id, entry.class_id);
    }
    object.yaw = Uniform(-std::numbers::pi, std::numbers::pi);
    const scene::Object* support = nullptr;
    if (!scene.objects.empty() && Chance(options.stack_fraction)) {
      const scene::Object& candidate =
          scene.objects[Integer(0, static_cast<int>(scene.objects.size()) - 1)];
      if (candidate.is_support() && candidate.position.z() == 0.0) support = &candidate;
    }
    if (support) {
      const scene::Point2 offset =
          scene::Transformed({object.model->centroid}, 0.0, 0.0, object.yaw).front();
      const scene::Point2 c = support->FootprintCentroid() - offset;
      object.position = {c.x(), c.y(), support->top()};
    } else {
      const Eigen::Vector2d half = 0.5 * scene.table.size;
      object.position = {Uniform(-half.x(), half.x()), Uniform(-half.y(), half.y()), 0.0};
    }
    if (Fits(scene, footprints, object, options.min_gap)) {
      footprints.push_back(object.Footprint());
      scene.objects.push_back(std::move(object));
    }
  }
  return scene;
}

bool RandomScenes::Fits(const scene::Scene& scene, const std::vector<scene::Polygon2>& footprints,
                        const scene::Object& object, double min_gap) const {
  const scene::Polygon2 footprint = object.Footprint();
  if (scene.table.InsideMargin(footprint) < 0.0) return false;
  if (object.position.z() > 0.0 && scene.RestingOn(object).kind == scene::Resting::Kind::kNothing)
    return false;
  for (const scene::Keepout& keepout : scene.keepouts) {
    if (scene::SignedDistance(footprint, keepout.footprint) < min_gap) return false;
  }
  const scene::Box2 box = scene::BoundingBox(footprint).Expanded(min_gap);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const scene::Object& other = scene.objects[i];
    const bool overlap = object.position.z() < other.top() - scene::kHeightTolerance &&
                         other.position.z() < object.top() - scene::kHeightTolerance;
    if (!overlap) continue;
    const scene::Polygon2& other_footprint = footprints[i];
    if (box.Intersection(scene::BoundingBox(other_footprint)).empty()) continue;
    if (scene::SignedDistance(footprint, other_footprint) < min_gap) return false;
  }
  return true;
}

ConstraintSet RandomScenes::Request(const scene::Scene& scene) {
  ConstraintSet set;
  std::vector<std::string> movable;
  for (const scene::Object& object : scene.objects) {
    if (scene.ObjectsOn(object.id).empty()) movable.push_back(object.id);
  }
  std::vector<std::string> absent;  // catalog classes not in the scene: placed as held objects
  for (const scene::CatalogEntry& entry : scene::Catalog::Builtin().entries()) {
    if (!scene.Find(entry.class_id)) absent.push_back(entry.class_id);
  }
  if (!movable.empty() && (absent.empty() || Chance(0.3))) {
    set.object = movable[Integer(0, static_cast<int>(movable.size()) - 1)];
  } else if (!absent.empty()) {
    set.object = absent[Integer(0, static_cast<int>(absent.size()) - 1)];
  } else {
    set.object =
        "025_mug";  // everything carries something: place a mug anyway (it is in the scene)
  }
  std::vector<std::string> others;
  for (const scene::Object& object : scene.objects) {
    if (object.id != set.object) others.push_back(object.id);
  }
  const int count = Chance(0.2) ? 2 : 1;
  for (int i = 0; i < count; ++i) set.constraints.push_back(RandomConstraint(others));
  if (Chance(0.1)) set.yaw = Uniform(-std::numbers::pi, std::numbers::pi);
  return set;
}

Constraint RandomScenes::RandomConstraint(const std::vector<std::string>& others) {
  const auto relations = constraints::AllRelations();
  Constraint c;
  c.relation = others.empty() ? Relation::kInRegion
                              : relations[Integer(0, static_cast<int>(relations.size()) - 1)];
  if (c.relation == Relation::kBetween && others.size() < 2) c.relation = Relation::kNear;
  auto pick = [&]() { return others[Integer(0, static_cast<int>(others.size()) - 1)]; };
  switch (c.relation) {
    case Relation::kInRegion:
      c.region = static_cast<Region>(Integer(0, 5));
      c.frame = Chance(0.3) ? Frame::kUser : Frame::kRobot;
      break;
    case Relation::kAt:
      c.point = {Uniform(-0.3, 0.3), Uniform(-0.2, 0.2)};
      c.thresholds.tolerance = Uniform(0.01, 0.08);
      break;
    case Relation::kBetween: {
      const std::string b = pick();
      std::string d = pick();
      while (d == b) d = pick();
      c.reference = {b, d};
      break;
    }
    case Relation::kOnTopOf:
    case Relation::kInside:
      c.reference = {pick()};
      break;
    default: {
      c.reference = {pick()};
      if (others.size() >= 3 && Chance(0.2)) {
        const std::string second = pick();
        if (second != c.reference.front()) c.reference.push_back(second);
      }
      if (constraints::IsDirectional(c.relation)) {
        const int frame = Integer(0, 2);
        if (frame == 1) c.frame = Frame::kUser;
        if (frame == 2 && c.reference.size() == 1) c.frame = Frame::kObject;
      }
    }
  }
  if (c.relation != Relation::kInRegion && Chance(0.08)) c.negated = true;
  return c;
}

}  // namespace placewise::testing
