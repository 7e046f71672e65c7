// A synthetic RGB-D camera: what a camera over the table would see of a scene, so the point-cloud
// path can be tested end to end (render → cloud → scene → compare with the truth).
//
//   Camera camera = DefaultCamera(scene.table);                  // 640 × 480, from the robot's
//   side RgbdImage image = RenderRgbd(scene, camera); WriteRgbd(image, camera, "out/");      //
//   out/rgb.png, out/depth.png, out/scene_camera.json PointCloud cloud = CloudOf(image, camera,
//   CloudFrame::kCamera);
//
// Every pixel casts a ray against the table top (a rectangle at z = 0) and every object as its
// primitive — a box, an elliptic cylinder, an ellipsoid, or for a mesh the prism of its footprint
// up to its height — and keeps the nearest hit: a true z-buffer, no anti-aliasing. Objects take
// their catalog colour (Catalog::ColorRgb), lightly shaded by how squarely they face the camera;
// pixels that miss everything have no depth.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <placewise/perception/camera.h>
#include <placewise/scene/scene.h>

namespace placewise::perception {

struct RgbdImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes a pixel, row by row
  std::vector<float> depth_m;     // z in the camera frame, metres; 0 = nothing hit

  // Depth as BOP stores it: millimetres / depth_scale, rounded, 0 where nothing was hit (and
  // beyond 65535).
  std::vector<std::uint16_t> DepthRaw(double depth_scale = 1.0) const;
};

struct RgbdOptions {
  Eigen::Vector3i table_rgb{196, 180, 150};
  Eigen::Vector3i background_rgb{40, 40, 48};
};

// A camera that sees the whole table: on the robot's side (−x), in the table's x–z plane, looking
// at the table centre 45° down, with its image's right towards −y; as far away as it must be for
// the table and everything up to 0.3 m above it to fit in the image. Focal length 0.82 × width
// (a 63° horizontal field of view, like a Kinect's), principal point at the image centre, no
// distortion. Throws scene::InputError for a size ≤ 0.
Camera DefaultCamera(const scene::Table& table, int width = 640, int height = 480);

// Throws scene::InputError when the camera is invalid.
RgbdImage RenderRgbd(const scene::Scene& scene, const Camera& camera,
                     const RgbdOptions& options = {});

// The image's points, coloured (DepthToCloud over the float depth).
PointCloud CloudOf(const RgbdImage& image, const Camera& camera, CloudFrame frame);

// Writes DIR/rgb.png, DIR/depth.png (16-bit, millimetres / depth_scale) and
// DIR/scene_camera.json (image id 0), creating DIR. Throws scene::InputError when it cannot.
void WriteRgbd(const RgbdImage& image, const Camera& camera, const std::string& dir);

}  // namespace placewise::perception
