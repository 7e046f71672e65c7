#include <placewise/scene/scene.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <placewise/scene/error.h>
#include <placewise/scene/names.h>

namespace placewise::scene {

double Table::InsideMargin(const Polygon2& footprint) const {
  double margin = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d half = 0.5 * size;
  for (const Point2& p : footprint) {
    margin =
        std::min({margin, half.x() - p.x(), p.x() + half.x(), half.y() - p.y(), p.y() + half.y()});
  }
  return margin;
}

bool Object::HasCategory(std::string_view category) const {
  return std::find(categories.begin(), categories.end(), category) != categories.end();
}

Polygon2 Object::Footprint() const {
  return Transformed(model->footprint, position.x(), position.y(), yaw);
}

Point2 Object::FootprintCentroid() const {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const Point2& local = model->centroid;
  return Point2(c * local.x() - s * local.y() + position.x(),
                s * local.x() + c * local.y() + position.y());
}

Polygon2 Object::Opening() const {
  if (!container) return {};
  return Transformed(EllipsePolygon(container->center, container->opening, 24), position.x(),
                     position.y(), yaw);
}

double Object::InnerBottom() const {
  if (!container) return top();
  return top() - container->depth;
}

std::string ModelMeshes::PathFor(const CatalogEntry& entry) const {
  const auto frame = entry.model_frames.find(set);
  if (frame == entry.model_frames.end()) return "";
  char name[32];
  std::snprintf(name, sizeof name, "obj_%06d.ply", frame->second.bop_id);
  return (std::filesystem::path(dir) / name).string();
}

Object MakeObject(std::string id, std::string_view class_id, const Catalog& catalog,
                  const ModelMeshes* meshes) {
  Object object = MakeObject(std::move(id), class_id, catalog);
  if (!meshes) return object;
  const std::string path = meshes->PathFor(*catalog.Find(object.class_id));
  if (path.empty()) return object;
  if (!std::filesystem::exists(path)) {
    throw InputError("models", "no mesh for " + object.class_id + " in the " + meshes->set +
                                   " models: '" + path + "' does not exist");
  }
  // BOP models are in millimetres.
  object.shape = Shape::Mesh(path, 0.001);
  object.model = ModelOf(object.shape);
  object.shape.size = object.model->shape.size;
  return object;
}

Object Scene::NewObject(std::string id, std::string_view class_id) const {
  return MakeObject(std::move(id), class_id, Catalog::Builtin(), meshes ? &*meshes : nullptr);
}

Object MakeObject(std::string id, std::string_view class_id, const Catalog& catalog) {
  const CatalogEntry* entry = catalog.Find(class_id);
  if (!entry) {
    const auto classes = catalog.class_ids();
    throw InputError(
        "class", "unknown class '" + std::string(class_id) + "'" + DidYouMean(class_id, classes));
  }
  Object object;
  object.id = std::move(id);
  object.class_id = entry->class_id;
  object.shape = entry->shape;
  object.name = entry->name;
  object.color = entry->color;
  object.categories = entry->categories;
  object.tags = entry->tags;
  object.support_inset = entry->support_inset;
  object.container = entry->container;
  object.graspable = entry->graspable;
  object.model = ModelOf(object.shape);
  return object;
}

Object MakeCustomObject(std::string id, const Shape& shape) {
  Object object;
  object.name = id;
  object.id = std::move(id);
  object.class_id = kCustomClass;
  object.shape = shape;
  // Boxes and cylinders have flat tops; a mesh's top is unknown.
  if (shape.kind == ShapeKind::kBox || shape.kind == ShapeKind::kCylinder)
    object.support_inset = 0.0;
  object.model = ModelOf(shape);
  object.shape.size = object.model->shape.size;
  return object;
}

void SetLying(Object& object, const Eigen::Vector3d& size) {
  const bool box = object.shape.kind == ShapeKind::kBox;
  object.shape = Shape::Box(size.x(), size.y(), size.z());
  object.model = ModelOf(object.shape);
  object.lying = true;
  object.container.reset();
  if (!box) object.support_inset.reset();
}

const Object* Scene::Find(std::string_view id) const {
  for (const Object& object : objects) {
    if (object.id == id) return &object;
  }
  return nullptr;
}

Object* Scene::Find(std::string_view id) {
  return const_cast<Object*>(static_cast<const Scene*>(this)->Find(id));
}

std::vector<std::string> Scene::ids() const {
  std::vector<std::string> out;
  out.reserve(objects.size());
  for (const Object& object : objects) out.push_back(object.id);
  return out;
}

Resting Scene::RestingOn(const Object& object) const {
  const double z = object.position.z();
  if (std::abs(z) <= kHeightTolerance) return {Resting::Kind::kTable, ""};
  const Point2 centroid = object.FootprintCentroid();
  for (const Object& other : objects) {
    if (other.id == object.id || !other.is_container()) continue;
    if (PointSignedDistance(other.Opening(), centroid) > 0.0) continue;
    if (std::abs(other.InnerBottom() - z) <= kHeightTolerance)
      return {Resting::Kind::kInside, other.id};
    if (z >= other.top() - kHeightTolerance || z < other.InnerBottom()) continue;
    // A higher layer: on the top of something already inside (which is strictly lower, so the
    // recursion ends).
    for (const Object& below : objects) {
      if (below.id == object.id || below.id == other.id) continue;
      if (std::abs(below.top() - z) > kHeightTolerance || below.position.z() >= z) continue;
      const Resting r = RestingOn(below);
      if (r.kind == Resting::Kind::kInside && r.id == other.id)
        return {Resting::Kind::kInside, other.id};
    }
  }
  for (const Object& other : objects) {
    if (other.id == object.id || !other.is_support()) continue;
    if (std::abs(other.top() - z) <= kHeightTolerance &&
        PointSignedDistance(other.Footprint(), centroid) <= -*other.support_inset) {
      return {Resting::Kind::kOnTop, other.id};
    }
  }
  return {Resting::Kind::kNothing, ""};
}

std::vector<std::string> Scene::ObjectsOn(std::string_view id) const {
  std::vector<std::string> out;
  const Object* base = Find(id);
  if (!base) return out;
  for (const Object& object : objects) {
    if (object.id == id) continue;
    // Only an object at the base's top or inner bottom can rest on it.
    const double z = object.position.z();
    if (std::abs(z - base->top()) > kHeightTolerance &&
        std::abs(z - base->InnerBottom()) > kHeightTolerance)
      continue;
    if (RestingOn(object).id == id) out.push_back(object.id);
  }
  const Resting base_rest = RestingOn(*base);
  if (base_rest.kind == Resting::Kind::kInside) {
    for (const Object& object : objects) {
      if (object.id == id || object.position.z() < base->top() - kHeightTolerance) continue;
      const Resting r = RestingOn(object);
      if (r.kind == Resting::Kind::kInside && r.id == base_rest.id) out.push_back(object.id);
    }
  }
  return out;
}

void AddKeepout(Scene& scene, Keepout keepout) {
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& object = scene.objects[i];
    const double gap = SignedDistance(object.Footprint(), keepout.footprint);
    if (gap < -kPenetrationTolerance) {
      throw InputError("objects[" + std::to_string(i) + "].position",
                       object.id + " stands where the " + keepout.name +
                           " is: " + "their footprints overlap by " + FormatMetres(-gap) +
                           "; move " + object.id + " away from it");
    }
  }
  std::erase_if(scene.keepouts, [&](const Keepout& k) { return k.name == keepout.name; });
  scene.keepouts.push_back(std::move(keepout));
}

}  // namespace placewise::scene
