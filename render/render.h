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

#include "scene/scene.h"

namespace placewise::render {

struct RenderOptions {
  double pixels_per_metre = 900.0;
  int margin_px = 60;        // around the table, for labels and the robot marker
  bool labels = true;        // object ids next to their footprints
  bool grid = true;          // 10 cm grid lines on the table
  std::string title;         // drawn at the top when not empty
};

struct Placement {
  std::string object;                      // id of the placed object (in the scene or new)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  bool placed = true;                      // false: draw the closest attempt, in red
  std::vector<std::string> references;     // ids to mark as references
  std::string caption;                     // e.g. the constraint description or the reason
};

// 8-bit RGB, row-major, `width * height * 3` bytes.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  std::array<std::uint8_t, 3> At(int x, int y) const;
};

// The pixel a table-frame point falls on, for a scene rendered with `options`.
Eigen::Vector2i PixelOf(const scene::Scene& scene, const Eigen::Vector2d& point, const RenderOptions& options = {});

Image RenderScene(const scene::Scene& scene, const std::optional<Placement>& placement = std::nullopt,
                  const RenderOptions& options = {});

// Writes a PNG; throws scene::InputError naming the path when it cannot.
void WritePng(const Image& image, const std::string& path);

}  // namespace placewise::render
