// The object catalog: every YCB class of both model sets (ycbv, ycb_ichores) with its model box,
// everyday name (for messages), categories, colour and the flags the solver relies on. The words
// people use for the classes are the language module's (language/lexicon.h).
//
//   const Catalog& catalog = Catalog::Builtin();
//   const CatalogEntry* banana = catalog.Find("011_banana");
//   bool fruit = banana->HasCategory("fruit");
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/scene/shape.h>

namespace placewise::scene {

// A container's opening, in the object frame.
struct ContainerSpec {
  Eigen::Vector2d opening = Eigen::Vector2d::Zero();  // diameters along x and y
  Eigen::Vector2d center = Eigen::Vector2d::Zero();   // offset of the opening from the box centre
  double depth = 0.0;                                 // inner depth, from the rim down
};

// A grasp annotated in the object frame (origin at the bottom centre of the box, z up): where
// the tool centre point goes, the direction the gripper moves in along (the TCP's z axis), the
// direction the fingers close along (the TCP's y axis), and the width they close on.
struct GraspSpec {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d approach = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d closing = Eigen::Vector3d::UnitY();
  double width = 0.0;
};

// A model box as one model set defines it (BOP frames differ between sets).
struct ModelFrame {
  int bop_id = 0;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();
};

struct CatalogEntry {
  std::string class_id;  // "011_banana"
  std::string name;      // "banana"
  std::vector<std::string> categories;  // "fruit", "citrus", ...
  std::vector<std::string> tags;        // free descriptions: "salty", "breakfast", ...
  std::string color;                    // a colour name of the catalog
  Shape shape;                          // primitive fitted to the model box
  std::optional<double> support_inset;  // set when the top is flat enough to stand on
  std::optional<ContainerSpec> container;
  bool graspable = true;
  std::vector<GraspSpec> grasps;  // annotated grasps, best first; empty: generated from the shape
  std::map<std::string, ModelFrame> model_frames;  // by model set name

  bool is_support() const { return support_inset.has_value(); }
  bool HasCategory(std::string_view category) const;
};

class Catalog {
 public:
  // The catalog compiled into the binary (scene/data/*.json).
  static const Catalog& Builtin();
  // Builds a catalog from the two documents; throws InputError on a malformed document.
  static Catalog Parse(std::string_view models_json, std::string_view annotations_json);

  const CatalogEntry* Find(std::string_view class_id) const;
  const std::vector<CatalogEntry>& entries() const { return entries_; }
  std::vector<std::string> class_ids() const;

  const std::vector<std::string>& category_ids() const { return category_ids_; }
  bool HasCategory(std::string_view category) const;

  // Colours: the catalog's name of `color` (the same, in lower case) when it is one, and a
  // display colour (RGB).
  std::optional<std::string> ColorNamed(std::string_view color) const;
  std::vector<std::string> color_names() const;
  Eigen::Vector3i ColorRgb(std::string_view color) const;

 private:
  std::vector<CatalogEntry> entries_;
  std::map<std::string, std::size_t, std::less<>> by_id_;
  std::vector<std::string> category_ids_;
  std::map<std::string, Eigen::Vector3i, std::less<>> colors_;
};

}  // namespace placewise::scene
