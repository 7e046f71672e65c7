// Top-down pictures of a scene (OpenCV): the table, every footprint in its colour with its label,
// the robot's side, and optionally one placement highlighted — the object at its new pose, its
// old pose as a ghost, an arrow between them, and the references it was placed against.
//
//   Placement p{.object = "025_mug", .position = {0.05, 0.23, 0.0}, .yaw = 0.0,
//               .references = {"029_plate"}, .caption = "to the left of 029_plate"};
//   WritePng(RenderScene(scene, p), "mug.png");
//
// Image axes: up = +x (away from the robot), left = +y, so the picture shows the table as the
// robot sees it from above, with the robot at the bottom edge.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <placewise/scene/scene.h>

namespace placewise::render {

struct RenderOptions {
  double pixels_per_metre = 900.0;
  int margin_px = 60;  // around the table, for labels and the robot marker
  bool labels = true;  // object ids next to their footprints
  bool grid = true;    // 10 cm grid lines on the table, through the table centre
  std::string title;   // drawn at the top when not empty
  // A path of the tool centre point (table frame, x y), drawn over the objects: the arm's
  // motions seen from above. Empty: none.
  std::vector<Eigen::Vector2d> tool_path;
  Eigen::Vector3i tool_path_rgb{120, 40, 200};

  // Colours (RGB). Objects take theirs from the catalog (Catalog::ColorRgb), grey when unknown.
  Eigen::Vector3i background_rgb{255, 255, 255};
  Eigen::Vector3i table_rgb{236, 230, 216};
  Eigen::Vector3i placed_rgb{0, 200, 70};       // outline of a successful placement
  Eigen::Vector3i failed_rgb{225, 30, 30};      // outline of the closest attempt when not placed
  Eigen::Vector3i reference_rgb{30, 110, 240};  // dashed outline of the references

  // Throws scene::InputError naming the field: pixels_per_metre must be finite and > 0,
  // margin_px ≥ 0, colour channels in [0, 255].
  void Validate() const;
};

struct Placement {
  std::string object;  // id of the placed object (in the scene or new)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  bool placed = true;                   // false: draw the closest attempt, in red
  std::vector<std::string> references;  // ids to mark as references
  std::string caption;                  // e.g. the constraint description or the reason
};

// 8-bit RGB, row-major, `width * height * 3` bytes. Size: width = table y-extent ×
// pixels_per_metre + 2 margins; height = table x-extent × pixels_per_metre + 2 margins, plus a
// caption band at the bottom when a placement with a non-empty caption is drawn.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  // The pixel in column x, row y; throws std::out_of_range outside the image.
  std::array<std::uint8_t, 3> At(int x, int y) const;
};

// The pixel (column, row) a table-frame point falls on, for a scene rendered with `options`: the
// same mapping RenderScene draws with. Points off the table map outside the table rectangle
// (possibly outside the image).
Eigen::Vector2i PixelOf(const scene::Scene& scene, const Eigen::Vector2d& point,
                        const RenderOptions& options = {});

// Draws the scene, objects resting on others after their supports. With a placement, the object
// (from the scene, else the held object, else a new object of the catalog class named by its id)
// is drawn at the new pose; one that cannot be built is skipped and only the caption is drawn.
// Throws scene::InputError for invalid options.
Image RenderScene(const scene::Scene& scene,
                  const std::optional<Placement>& placement = std::nullopt,
                  const RenderOptions& options = {});

// Writes a PNG; throws scene::InputError naming the path when it cannot.
void WritePng(const Image& image, const std::string& path);

}  // namespace placewise::render
