// The world model: the table, the objects on it with their poses, and the held object.
//
//   Scene scene = ReadSceneFile("scenes/breakfast.json");          // scene_io.h
//   const Object* plate = scene.Find("029_plate");
//   Polygon2 footprint = plate->Footprint();                       // table frame
//   Resting r = scene.RestingOn(*scene.Find("013_apple"));         // table, on top, inside
//
// Table frame: origin at the centre of the table top, z up; the robot stands at the −x edge
// facing +x, so from the robot left = +y and in front of = −x. Positions are the centre of the
// bottom of the object's box in its resting pose; yaw turns it about z.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/scene/catalog.h>
#include <placewise/scene/polygon.h>
#include <placewise/scene/shape.h>

namespace placewise::scene {

inline constexpr const char* kCustomClass = "custom";

struct Table {
  Eigen::Vector2d size{0.9, 0.6};

  Polygon2 Polygon() const { return RectanglePolygon(-0.5 * size, 0.5 * size); }
  // Least distance from any vertex of `footprint` to the table edge: ≥ 0 when it lies on the table.
  double InsideMargin(const Polygon2& footprint) const;
};

struct Object {
  std::string id;
  std::string class_id = kCustomClass;
  Shape shape;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;

  // Copied from the catalog entry (or set for custom shapes) so that an Object stands alone.
  std::string name;   // everyday name: "banana"; the id for custom objects
  std::string color;  // a catalog colour name, or "" when unknown
  std::vector<std::string> categories;
  std::vector<std::string> tags;
  std::optional<double> support_inset;
  std::optional<ContainerSpec> container;
  bool graspable = true;
  // A catalog object that does not stand upright (a detector saw it on its side): `shape` is the
  // box it presents lying so, not the catalog's primitive. See SetLying.
  bool lying = false;
  std::shared_ptr<const ShapeModel> model;

  bool is_custom() const { return class_id == kCustomClass; }
  bool is_support() const { return support_inset.has_value(); }
  bool is_container() const { return container.has_value(); }
  bool HasCategory(std::string_view category) const;
  double height() const { return model->height; }
  double top() const { return position.z() + model->height; }
  // Footprint in the table frame and its centroid.
  Polygon2 Footprint() const;
  Point2 FootprintCentroid() const;
  // The container's opening in the table frame, and the height of its inner bottom.
  Polygon2 Opening() const;
  double InnerBottom() const;
};

// Where the real model meshes of the catalog classes are, when they are used instead of the
// primitives fitted to the model boxes: BOP's layout, `dir/obj_000011.ply` (bop_id of the set,
// millimetres).
struct ModelMeshes {
  std::string dir;
  std::string set = "ycb_ichores";

  // The mesh of a class, or "" when the set has no model for it.
  std::string PathFor(const CatalogEntry& entry) const;
};

// An object of a catalog class, or a custom shape; both at the origin until posed. With
// `meshes`, a class of that model set takes its shape from its mesh file. Throws InputError for
// an unknown class or a configured mesh that is missing.
Object MakeObject(std::string id, std::string_view class_id, const Catalog& catalog,
                  const ModelMeshes* meshes);
Object MakeObject(std::string id, std::string_view class_id,
                  const Catalog& catalog = Catalog::Builtin());
Object MakeCustomObject(std::string id, const Shape& shape);

// A region of the table top where nothing may stand or be put: where the robot's base is
// mounted on the table. Not part of the scene file: who mounts the robot adds it (cli, arm).
struct Keepout {
  std::string name;  // "robot base": how messages name it
  Polygon2 footprint;
};

// Lays a catalog object on its side: it takes the box `size` (x, y along its resting frame, z up)
// as its shape, keeps its class, is no longer a container (its opening faces sideways), and stays
// a support only when its catalog shape is a box (a box on its side still has a flat top).
void SetLying(Object& object, const Eigen::Vector3d& size);

// What an object stands on.
struct Resting {
  enum class Kind { kTable, kOnTop, kInside, kNothing };
  Kind kind = Kind::kNothing;
  std::string id;  // the support or container; empty for the table
};

class Scene {
 public:
  Table table;
  std::vector<Object> objects;
  std::optional<Object> held;
  // How this scene's catalog objects got their shapes (not part of the file); objects made for
  // it later (a new object to place) use the same.
  std::optional<ModelMeshes> meshes;
  // Regions no object may overlap (not part of the file); the placement rules keep the same
  // clearance from them as from objects.
  std::vector<Keepout> keepouts;

  // Set for a scene imported by perception (detections, a cloud, a simulated detector): what it
  // came from, e.g. "detections D.json (2 frames)". Such scenes keep the small overlaps of real
  // detections (scene::ValidateScene reports them as warnings); hand-written scenes stay strict.
  std::optional<std::string> imported_from;

  // An object of a catalog class for this scene (honours `meshes`).
  Object NewObject(std::string id, std::string_view class_id) const;

  const Object* Find(std::string_view id) const;
  Object* Find(std::string_view id);
  std::vector<std::string> ids() const;

  // What `object` rests on. Contents of a container pile in layers: an object inside a container
  // rests on its inner bottom, or on the top of another of its contents (the next layer), as
  // long as its bottom is below the rim and its centre above the opening.
  Resting RestingOn(const Object& object) const;
  // Objects standing directly on top of, or inside, `id`; when `id` is inside a container, also
  // every content of the same container in a higher layer (a pile is unpacked from the top).
  std::vector<std::string> ObjectsOn(std::string_view id) const;
};

// Adds `keepout` to the scene, replacing one of the same name. Throws InputError naming the
// first object whose footprint overlaps it, and by how much.
void AddKeepout(Scene& scene, Keepout keepout);

// Tolerances shared by the scene checks and the placement rules.
inline constexpr double kHeightTolerance = 0.002;       // z of "resting on"
inline constexpr double kTableEdgeTolerance = 0.001;    // footprint past the table edge
inline constexpr double kPenetrationTolerance = 0.002;  // footprint overlap in a scene file

}  // namespace placewise::scene
