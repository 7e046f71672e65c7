#include <placewise/scene/scene_io.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <placewise/scene/error.h>
#include <placewise/scene/names.h>
#include "scene/json_util.h"

namespace placewise::scene {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

const std::vector<std::string> kSceneKeys = {"version", "table", "objects", "held", "source"};
const std::vector<std::string> kSourceKeys = {"imported_from"};
const std::vector<std::string> kTableKeys = {"size"};
const std::vector<std::string> kObjectKeys = {"id", "class", "shape", "position", "yaw", "color"};
const std::vector<std::string> kShapeKeys = {"box", "cylinder", "mesh", "scale"};
const std::vector<std::string> kCylinderKeys = {"radius", "height"};

Shape ParseShape(const json& value, const std::string& field, const SceneReadOptions& options) {
  if (!value.is_object())
    throw InputError(field, "expected an object such as {\"box\": [sx, sy, sz]}");
  CheckKeys(value, field, kShapeKeys);
  const int kinds = static_cast<int>(value.contains("box")) +
                    static_cast<int>(value.contains("cylinder")) +
                    static_cast<int>(value.contains("mesh"));
  if (kinds != 1) {
    throw InputError(field, "give exactly one of \"box\", \"cylinder\" or \"mesh\"");
  }
  if (value.contains("box")) {
    const Eigen::Vector3d size = ReadVector<3>(value.at("box"), field + ".box", "[sx, sy, sz]");
    for (int i = 0; i < 3; ++i) {
      if (size[i] <= 0.0 || size[i] > limits::kObjectSide) {
        throw InputError(field + ".box[" + std::to_string(i) + "]",
                         "a size must be positive and at most " +
                             FormatNumber(limits::kObjectSide) + " m, got " +
                             FormatNumber(size[i]));
      }
    }
    return Shape::Box(size.x(), size.y(), size.z());
  }
  if (value.contains("cylinder")) {
    const json& cylinder = value.at("cylinder");
    const std::string path = field + ".cylinder";
    if (!cylinder.is_object()) throw InputError(path, "expected {\"radius\": r, \"height\": h}");
    CheckKeys(cylinder, path, kCylinderKeys);
    const double radius = ReadNumber(cylinder, "radius", path);
    const double height = ReadNumber(cylinder, "height", path);
    if (radius <= 0.0 || 2.0 * radius > limits::kObjectSide) {
      throw InputError(path + ".radius", "must be positive and at most " +
                                             FormatNumber(0.5 * limits::kObjectSide) + ", got " +
                                             FormatNumber(radius));
    }
    if (height <= 0.0 || height > limits::kObjectSide) {
      throw InputError(path + ".height", "must be positive and at most " +
                                             FormatNumber(limits::kObjectSide) + ", got " +
                                             FormatNumber(height));
    }
    return Shape::Cylinder(radius, height);
  }
  if (!value.at("mesh").is_string()) throw InputError(field + ".mesh", "expected a file path");
  std::string mesh = value.at("mesh").get<std::string>();
  if (!options.base_dir.empty() && std::filesystem::path(mesh).is_relative()) {
    mesh = (std::filesystem::path(options.base_dir) / mesh).string();
  }
  const double scale = value.contains("scale") ? ReadNumber(value, "scale", field) : 1.0;
  if (scale <= 0.0)
    throw InputError(field + ".scale", "must be positive, got " + FormatNumber(scale));
  return Shape::Mesh(mesh, scale);
}

// An id is a name people and models write: at most 128 bytes, no control characters.
void CheckId(const std::string& id, const std::string& field) {
  CheckLength(id, 128, "an id", field);
  for (const char c : id) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      throw InputError(field, "an id may not hold control characters, got '" + Printable(id, 60) +
                                  "'");
    }
  }
}

Object ParseObject(const json& value, const std::string& field, const SceneReadOptions& options,
                   bool needs_position, bool imported) {
  if (!value.is_object()) {
    throw InputError(field, needs_position
                                ? "expected an object with \"id\" and \"position\""
                                : "expected null or an object with an \"id\" (the held object "
                                  "has no position: {\"id\": \"011_banana\"})");
  }
  CheckKeys(value, field, kObjectKeys);
  if (!value.contains("id")) throw InputError(field + ".id", "missing");
  if (!value.at("id").is_string() || value.at("id").get<std::string>().empty()) {
    throw InputError(field + ".id", "expected a non-empty string");
  }
  const std::string id = value.at("id").get<std::string>();
  CheckId(id, field + ".id");
  std::string class_id = id;
  if (value.contains("class")) {
    if (!value.at("class").is_string()) throw InputError(field + ".class", "expected a string");
    class_id = value.at("class").get<std::string>();
  }
  Object object;
  try {
    if (class_id == kCustomClass) {
      if (!value.contains("shape")) {
        throw InputError(field + ".shape",
                         "a custom object needs a shape: {\"box\": [sx, sy, sz]} or {\"cylinder\": "
                         "{\"radius\": r, \"height\": h}}");
      }
      object = MakeCustomObject(id, ParseShape(value.at("shape"), field + ".shape", options));
    } else {
      if (!options.catalog->Find(class_id)) {
        const auto classes = options.catalog->class_ids();
        const std::string hint = DidYouMean(class_id, classes);
        throw InputError(
            field + (value.contains("class") ? ".class" : ".id"),
            "unknown class '" + Printable(class_id, 60) + "'" +
                (hint.empty() ? "; give \"class\" (a catalog class or \"custom\" with a shape)"
                              : hint));
      }
      object = MakeObject(id, class_id, *options.catalog, options.meshes ? &*options.meshes : nullptr);
      if (value.contains("shape")) {
        // A catalog object lying on its side presents another box than its upright primitive;
        // only imports record that (a detector saw it), hand-written files give a custom box.
        if (!imported) {
          throw InputError(field + ".shape", "only objects of class \"custom\" take a shape; " +
                                                 class_id + " has its catalog shape");
        }
        const json& shape = value.at("shape");
        if (!shape.is_object() || !shape.contains("box") || shape.size() != 1) {
          throw InputError(field + ".shape",
                           "a catalog object takes only {\"box\": [sx, sy, sz]}, the box it "
                           "presents lying on its side; " +
                               class_id + " otherwise has its catalog shape");
        }
        SetLying(object, ParseShape(shape, field + ".shape", options).size);
      }
    }
  } catch (const InputError& e) {
    if (e.field().starts_with(field)) throw;
    throw InputError(field + (e.field().empty() ? "" : "." + e.field()), e.message());
  }
  for (int i = 0; i < 3; ++i) {
    if (!(object.shape.size[i] <= limits::kObjectSide)) {
      throw InputError(field + ".shape", "an object is at most " +
                                             FormatNumber(limits::kObjectSide) +
                                             " m along any axis, got " +
                                             FormatNumber(object.shape.size[i]));
    }
  }
  if (value.contains("position")) {
    if (!needs_position) throw InputError(field + ".position", "the held object has no position");
    object.position = ReadVector<3>(value.at("position"), field + ".position", "[x, y, z]");
    for (int i = 0; i < 3; ++i) {
      if (std::abs(object.position[i]) > 100.0) {
        throw InputError(field + ".position[" + std::to_string(i) + "]",
                         "a position is within 100 m of the table's centre, got " +
                             FormatNumber(object.position[i]));
      }
    }
  } else if (needs_position) {
    throw InputError(field + ".position", "missing (expected [x, y, z] in metres, table frame)");
  }
  if (value.contains("yaw")) object.yaw = ReadNumber(value, "yaw", field);
  if (value.contains("color")) {
    if (!value.at("color").is_string())
      throw InputError(field + ".color", "expected a colour name");
    const std::string word = value.at("color").get<std::string>();
    const auto color = options.catalog->ColorNamed(word);
    if (!color) {
      const auto colors = options.catalog->color_names();
      throw InputError(field + ".color", "unknown colour '" + Printable(word, 40) + "'" +
                                             DidYouMean(word, colors) +
                                             " (known: " + JoinList(colors) + ")");
    }
    object.color = *color;
  }
  return object;
}

std::string Describe(const Scene& scene, std::size_t index) {
  return "objects[" + std::to_string(index) + "] (" + scene.objects[index].id + ")";
}

bool VerticalOverlap(const Object& a, const Object& b, double tolerance) {
  return a.position.z() < b.top() - tolerance && b.position.z() < a.top() - tolerance;
}

ordered_json ObjectJson(const Object& object, bool with_position) {
  ordered_json out;
  out["id"] = object.id;
  if (object.class_id != object.id) out["class"] = object.class_id;
  if (object.lying && !object.is_custom()) {
    out["shape"] = {{"box", {object.shape.size.x(), object.shape.size.y(), object.shape.size.z()}}};
  }
  if (object.is_custom()) {
    ordered_json shape;
    switch (object.shape.kind) {
      case ShapeKind::kBox:
        shape["box"] = {object.shape.size.x(), object.shape.size.y(), object.shape.size.z()};
        break;
      case ShapeKind::kCylinder:
        shape["cylinder"] = {{"radius", 0.5 * object.shape.size.x()},
                             {"height", object.shape.size.z()}};
        break;
      case ShapeKind::kEllipsoid:  // not a custom kind in files; written as its box
        shape["box"] = {object.shape.size.x(), object.shape.size.y(), object.shape.size.z()};
        break;
      case ShapeKind::kMesh:
        shape["mesh"] = object.shape.mesh_path;
        if (object.shape.mesh_scale != 1.0) shape["scale"] = object.shape.mesh_scale;
        break;
    }
    out["shape"] = shape;
  }
  if (with_position)
    out["position"] = {object.position.x(), object.position.y(), object.position.z()};
  if (object.yaw != 0.0) out["yaw"] = object.yaw;
  const CatalogEntry* entry = Catalog::Builtin().Find(object.class_id);
  const std::string default_color = entry ? entry->color : "";
  if (!object.color.empty() && object.color != default_color) out["color"] = object.color;
  return out;
}

// Compact JSON with a space after every ',' and ':' outside strings.
std::string OneLine(const ordered_json& value) {
  const std::string compact = value.dump();
  std::string out;
  out.reserve(compact.size() + compact.size() / 4);
  JsonScanner scanner;
  for (const char c : compact) {
    out.push_back(c);
    if (scanner.Structural(c) && (c == ',' || c == ':')) out.push_back(' ');
  }
  return out;
}

}  // namespace

std::string ReadTextFile(const std::string& path, const std::string& what) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw InputError(what, "'" + Printable(path, 200) + "' is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what, "cannot open '" + Printable(path, 200) + "'");
  const auto size = std::filesystem::file_size(path, error);
  if (!error && size > limits::kFileBytes) {
    throw InputError(what, "'" + Printable(path, 200) + "' is " + std::to_string(size) +
                               " bytes, more than the limit of " +
                               std::to_string(limits::kFileBytes) + " for a " + what + " file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Scene ParseScene(std::string_view json_text, const SceneReadOptions& options) {
  const json document = ParseJsonDocument(json_text, "scene");
  if (!document.is_object())
    throw InputError("", "a scene is a JSON object with \"version\", \"table\" and \"objects\"");
  CheckKeys(document, "", kSceneKeys);
  if (!document.contains("version")) throw InputError("version", "missing (expected 1)");
  if (!document.at("version").is_number_integer() || document.at("version") != 1) {
    throw InputError("version", "expected 1, got " + EchoJson(document.at("version")));
  }
  Scene scene;
  scene.meshes = options.meshes;
  if (!document.contains("table"))
    throw InputError("table", "missing (expected {\"size\": [sx, sy]})");
  const json& table = document.at("table");
  if (!table.is_object()) throw InputError("table", "expected {\"size\": [sx, sy]}");
  CheckKeys(table, "table", kTableKeys);
  if (!table.contains("size"))
    throw InputError("table.size", "missing (expected [sx, sy] in metres)");
  scene.table.size = ReadVector<2>(table.at("size"), "table.size", "[sx, sy]");
  for (int i = 0; i < 2; ++i) {
    if (scene.table.size[i] <= 0.0 || scene.table.size[i] > limits::kTableSide) {
      throw InputError("table.size[" + std::to_string(i) + "]",
                       "a table side must be positive and at most " +
                           FormatNumber(limits::kTableSide) + " m, got " +
                           FormatNumber(scene.table.size[i]));
    }
  }
  if (document.contains("source")) {
    const json& source = document.at("source");
    if (!source.is_object()) throw InputError("source", "expected {\"imported_from\": \"...\"}");
    CheckKeys(source, "source", kSourceKeys);
    if (!source.contains("imported_from") || !source.at("imported_from").is_string()) {
      throw InputError("source.imported_from",
                       "expected a string naming what it was imported from");
    }
    scene.imported_from = source.at("imported_from").get<std::string>();
  }
  if (!document.contains("objects"))
    throw InputError("objects", "missing (expected a list, possibly empty)");
  const json& objects = document.at("objects");
  if (!objects.is_array()) throw InputError("objects", "expected a list of objects");
  if (objects.size() > limits::kObjects) {
    throw InputError("objects", "a scene holds at most " + std::to_string(limits::kObjects) +
                                    " objects, got " + std::to_string(objects.size()));
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string field = "objects[" + std::to_string(i) + "]";
    Object object = ParseObject(objects[i], field, options, true, scene.imported_from.has_value());
    if (!seen.insert(object.id).second) {
      throw InputError(field + ".id", "duplicate id '" + object.id +
                                          "' (ids must be unique; give \"class\" for a second " +
                                          object.class_id + ")");
    }
    scene.objects.push_back(std::move(object));
  }
  if (document.contains("held") && !document.at("held").is_null()) {
    Object held =
        ParseObject(document.at("held"), "held", options, false, scene.imported_from.has_value());
    if (seen.count(held.id)) {
      throw InputError("held.id", "'" + held.id + "' is both held and on the table");
    }
    scene.held = std::move(held);
  }
  if (options.check_geometry) ValidateScene(scene);
  return scene;
}

Scene ReadSceneFile(const std::string& path, SceneReadOptions options) {
  if (options.base_dir.empty())
    options.base_dir = std::filesystem::path(path).parent_path().string();
  const std::string text = ReadTextFile(path, "scene");
  try {
    return ParseScene(text, options);
  } catch (const InputError& e) {
    throw InputError(e.field(), e.message() + " (in " + Printable(path, 200) + ")");
  }
}

std::vector<std::string> ValidateScene(const Scene& scene) {
  // Imported scenes keep what real detections leave imperfect: small overlaps, a footprint a
  // little past the edge. Those are warnings there and errors in hand-written scenes.
  const bool imported = scene.imported_from.has_value();
  std::vector<std::string> warnings;
  const std::size_t n = scene.objects.size();
  std::vector<Polygon2> footprints(n);
  std::vector<Resting> resting(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Object& object = scene.objects[i];
    footprints[i] = object.Footprint();
    const double margin = scene.table.InsideMargin(footprints[i]);
    if (margin < -kTableEdgeTolerance && imported &&
        scene.table.InsideMargin({object.FootprintCentroid()}) >= 0.0) {
      warnings.push_back(object.id + " reaches " + FormatMetres(-margin) +
                         " past the edge of the table");
    } else if (margin < -kTableEdgeTolerance) {
      throw InputError("objects[" + std::to_string(i) + "].position",
                       object.id + " is off the table: its footprint reaches " +
                           FormatMetres(-margin) + " past the edge of the " +
                           FormatNumber(scene.table.size.x()) + " x " +
                           FormatNumber(scene.table.size.y()) + " m table");
    }
    if (object.position.z() < -kHeightTolerance) {
      throw InputError(
          "objects[" + std::to_string(i) + "].position[2]",
          object.id + " is below the table top (z = " + FormatNumber(object.position.z()) + ")");
    }
    resting[i] = scene.RestingOn(object);
    if (resting[i].kind == Resting::Kind::kNothing) {
      std::string detail;
      for (const Object& other : scene.objects) {
        if (other.id != object.id &&
            std::abs(other.top() - object.position.z()) <= kHeightTolerance &&
            PointSignedDistance(other.Footprint(), object.FootprintCentroid()) <= 0.0) {
          detail = other.is_support() ? "its centre is past the flat top of " + other.id
                                      : other.id + " has no flat top to stand on";
        }
      }
      if (detail.empty())
        detail = "no support top or container bottom at that height under its centre";
      throw InputError("objects[" + std::to_string(i) + "].position[2]",
                       object.id + " at z = " + FormatNumber(object.position.z()) +
                           " rests on nothing: " + detail);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Object& a = scene.objects[i];
    const Box2 box_a = BoundingBox(footprints[i]);
    for (std::size_t j = i + 1; j < n; ++j) {
      const Object& b = scene.objects[j];
      if (!VerticalOverlap(a, b, kHeightTolerance)) continue;
      if (resting[i].id == b.id || resting[j].id == a.id) continue;  // inside its container
      if (box_a.Intersection(BoundingBox(footprints[j])).Expanded(kPenetrationTolerance).empty())
        continue;
      const double gap = SignedDistance(footprints[i], footprints[j]);
      if (gap < -kPenetrationTolerance && imported) {
        warnings.push_back(a.id + " and " + b.id + " overlap by " + FormatMetres(-gap));
      } else if (gap < -kPenetrationTolerance) {
        throw InputError(Describe(scene, i).substr(0, Describe(scene, i).find(' ')),
                         a.id + " and " + b.id + " (" +
                             Describe(scene, j).substr(0, Describe(scene, j).find(' ')) +
                             ") interpenetrate: their footprints overlap by " + FormatMetres(-gap));
      }
    }
  }
  return warnings;
}

std::string WriteScene(const Scene& scene) {
  // One object per line, as people write scene files.
  ordered_json table;
  table["size"] = {scene.table.size.x(), scene.table.size.y()};
  std::string out = "{\n  \"version\": 1,\n  \"table\": " + OneLine(table) + ",\n  \"objects\": [";
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    out += (i == 0 ? "\n    " : ",\n    ") + OneLine(ObjectJson(scene.objects[i], true));
  }
  out += scene.objects.empty() ? "]" : "\n  ]";
  out += ",\n  \"held\": " +
         (scene.held ? OneLine(ObjectJson(*scene.held, false)) : std::string("null"));
  if (scene.imported_from) {
    ordered_json source;
    source["imported_from"] = *scene.imported_from;
    out += ",\n  \"source\": " + OneLine(source);
  }
  return out + "\n}\n";
}

void WriteSceneFile(const Scene& scene, const std::string& path) {
  std::ofstream file(path, std::ios::binary);
  if (!file) throw InputError("output", "cannot write '" + path + "'");
  file << WriteScene(scene);
  if (!file) throw InputError("output", "failed writing '" + path + "'");
}

}  // namespace placewise::scene
