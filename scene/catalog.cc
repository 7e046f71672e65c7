#include <placewise/scene/catalog.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include <placewise/scene/error.h>
#include <placewise/scene/names.h>

namespace placewise::scene {

// Embedded at build time (see scene/CMakeLists.txt).
extern const std::string_view kYcbModelsJson;
extern const std::string_view kCatalogJson;

namespace {

using nlohmann::json;

// The model set whose box sizes define the catalog's shapes; the other set fills in its classes.
constexpr const char* kPreferredSet = "ycb_ichores";

Eigen::Vector3d Vector3(const json& value, const std::string& field) {
  if (!value.is_array() || value.size() != 3) throw InputError(field, "expected [x, y, z]");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    if (!value[i].is_number()) throw InputError(field, "expected numbers");
    out[i] = value[i].get<double>();
  }
  return out;
}

Eigen::Vector2d Vector2(const json& value, const std::string& field) {
  if (!value.is_array() || value.size() != 2) throw InputError(field, "expected [x, y]");
  return Eigen::Vector2d(value[0].get<double>(), value[1].get<double>());
}

std::vector<std::string> Strings(const json& object, const char* key, const std::string& field) {
  std::vector<std::string> out;
  if (!object.contains(key)) return out;
  for (const json& item : object.at(key)) {
    if (!item.is_string()) throw InputError(field + "." + key, "expected strings");
    out.push_back(item.get<std::string>());
  }
  return out;
}

ShapeKind PrimitiveNamed(const std::string& name, const std::string& field) {
  if (name == "box") return ShapeKind::kBox;
  if (name == "cylinder") return ShapeKind::kCylinder;
  if (name == "ellipsoid") return ShapeKind::kEllipsoid;
  throw InputError(field, "unknown primitive '" + name + "' (box, cylinder or ellipsoid)");
}

}  // namespace

bool CatalogEntry::HasCategory(std::string_view category) const {
  return std::find(categories.begin(), categories.end(), category) != categories.end();
}

const Catalog& Catalog::Builtin() {
  static const Catalog catalog = Parse(kYcbModelsJson, kCatalogJson);
  return catalog;
}

Catalog Catalog::Parse(std::string_view models_json, std::string_view annotations_json) {
  json models;
  json annotations;
  try {
    models = json::parse(models_json);
    annotations = json::parse(annotations_json);
  } catch (const json::exception& e) {  // syntax errors, and numbers too large for a double
    throw InputError("catalog", std::string("malformed JSON: ") + e.what());
  }
  Catalog catalog;
  try {
    for (const auto& [name, rgb] : annotations.at("colors").items()) {
      catalog.colors_[name] =
          Eigen::Vector3i(rgb[0].get<int>(), rgb[1].get<int>(), rgb[2].get<int>());
    }
    for (const json& category : annotations.at("categories")) {
      catalog.category_ids_.push_back(category.get<std::string>());
    }
    for (const auto& [class_id, spec] : annotations.at("classes").items()) {
      const std::string field = "classes." + class_id;
      CatalogEntry entry;
      entry.class_id = class_id;
      entry.name = spec.at("name").get<std::string>();
      entry.categories = Strings(spec, "categories", field);
      entry.tags = Strings(spec, "tags", field);
      entry.color = spec.at("color").get<std::string>();
      if (!catalog.colors_.count(entry.color)) {
        throw InputError(field + ".color", "unknown colour '" + entry.color + "'");
      }
      for (const std::string& category : entry.categories) {
        if (!catalog.HasCategory(category)) {
          throw InputError(field + ".categories", "unknown category '" + category + "'");
        }
      }
      entry.graspable = spec.value("graspable", true);
      if (spec.contains("support")) entry.support_inset = spec.at("support").value("inset", 0.0);
      if (spec.contains("container")) {
        const json& c = spec.at("container");
        ContainerSpec container;
        container.opening = Vector2(c.at("opening"), field + ".container.opening");
        container.center =
            Vector2(c.value("center", json::array({0.0, 0.0})), field + ".container.center");
        container.depth = c.at("depth").get<double>();
        entry.container = container;
      }
      for (std::size_t g = 0; g < spec.value("grasps", json::array()).size(); ++g) {
        const json& grasp = spec.at("grasps").at(g);
        const std::string where = field + ".grasps[" + std::to_string(g) + "]";
        GraspSpec out;
        out.position = Vector3(grasp.at("position"), where + ".position");
        out.approach = Vector3(grasp.at("approach"), where + ".approach");
        out.closing = Vector3(grasp.at("closing"), where + ".closing");
        out.width = grasp.at("width").get<double>();
        if (out.approach.norm() < 1e-9 || out.closing.norm() < 1e-9) {
          throw InputError(where, "approach and closing must be non-zero directions");
        }
        out.approach.normalize();
        out.closing.normalize();
        if (std::abs(out.approach.dot(out.closing)) > 1e-3) {
          throw InputError(where, "approach and closing must be perpendicular");
        }
        if (!(out.width > 0.0)) throw InputError(where + ".width", "must be > 0");
        entry.grasps.push_back(out);
      }
      const json& sets = models.at("sets");
      for (const auto& [set_name, set] : sets.items()) {
        if (!set.contains(class_id)) continue;
        const json& model = set.at(class_id);
        ModelFrame frame;
        frame.bop_id = model.at("bop_id").get<int>();
        frame.size = Vector3(model.at("size"), set_name + "." + class_id + ".size");
        frame.bbox_min = Vector3(model.at("bbox_min"), set_name + "." + class_id + ".bbox_min");
        entry.model_frames[set_name] = frame;
      }
      if (entry.model_frames.empty()) {
        throw InputError(field, "no model set has a box for " + class_id);
      }
      const auto preferred = entry.model_frames.find(kPreferredSet);
      const ModelFrame& frame = preferred != entry.model_frames.end()
                                    ? preferred->second
                                    : entry.model_frames.begin()->second;
      entry.shape.kind =
          PrimitiveNamed(spec.at("primitive").get<std::string>(), field + ".primitive");
      entry.shape.size = frame.size;
      catalog.by_id_[class_id] = catalog.entries_.size();
      catalog.entries_.push_back(std::move(entry));
    }
    // Every class of the model sets must be annotated: the catalog covers both sets.
    for (const auto& [set_name, set] : models.at("sets").items()) {
      for (const auto& [class_id, model] : set.items()) {
        if (!catalog.by_id_.count(class_id)) {
          throw InputError("catalog.classes",
                           set_name + " class " + class_id + " has no annotation");
        }
      }
    }
  } catch (const json::exception& e) {
    throw InputError("catalog", std::string("unexpected structure: ") + e.what());
  }
  return catalog;
}

const CatalogEntry* Catalog::Find(std::string_view class_id) const {
  const auto it = by_id_.find(class_id);
  return it == by_id_.end() ? nullptr : &entries_[it->second];
}

std::vector<std::string> Catalog::class_ids() const {
  std::vector<std::string> out;
  for (const CatalogEntry& entry : entries_) out.push_back(entry.class_id);
  return out;
}

bool Catalog::HasCategory(std::string_view category) const {
  return std::find(category_ids_.begin(), category_ids_.end(), category) != category_ids_.end();
}

std::optional<std::string> Catalog::ColorNamed(std::string_view color) const {
  const std::string lower = Lowercase(color);
  if (colors_.count(lower)) return lower;
  return std::nullopt;
}

std::vector<std::string> Catalog::color_names() const {
  std::vector<std::string> out;
  for (const auto& [name, rgb] : colors_) out.push_back(name);
  return out;
}

Eigen::Vector3i Catalog::ColorRgb(std::string_view color) const {
  if (auto it = colors_.find(color); it != colors_.end()) return it->second;
  return Eigen::Vector3i(160, 160, 160);
}

}  // namespace placewise::scene
