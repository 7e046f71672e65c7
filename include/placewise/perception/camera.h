// A pinhole camera with lens distortion, posed over the table: projection of table-frame points
// into its image, depth images to point clouds, and BOP's `scene_camera.json`.
//
//   Camera camera = ReadBopCamera("scene_camera.json");          // the first image's camera
//   std::vector<Eigen::Vector2d> px = Project(camera, {object.position});
//   PointCloud cloud = DepthToCloud(camera, depth_mm, CloudFrame::kTable);
//
// Camera frame as OpenCV and BOP have it: x right, y down, z forward (the optical axis). Depth is
// the z coordinate in the camera frame, not the length of the ray. Distortion is OpenCV's
// (k1, k2, p1, p2, k3). OpenCV stays inside camera.cc.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace placewise::perception {

struct Camera {
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;
  std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3
  // Pose of the camera in the table frame: p_table = camera_to_table * p_camera.
  Eigen::Isometry3d camera_to_table = Eigen::Isometry3d::Identity();
  // BOP's convention: millimetres = depth value × depth_scale.
  double depth_scale = 1.0;

  Eigen::Matrix3d K() const;
  bool distorted() const;
  // Throws scene::InputError naming the field: sizes > 0, focal lengths finite and > 0, finite
  // principal point, distortion and pose, depth_scale > 0.
  void Validate() const;
};

// A cloud of points with optional colours (as PCD and PLY files hold them).
struct PointCloud {
  Eigen::Matrix3Xf points;
  // Empty, or one RGB colour per point.
  Eigen::Matrix<std::uint8_t, 3, Eigen::Dynamic> colors;
  // Where the sensor was, in the cloud's frame (PCD's sensor origin): the table's z axis is taken
  // to point towards it.
  Eigen::Vector3d sensor_origin = Eigen::Vector3d::Zero();

  std::size_t size() const { return static_cast<std::size_t>(points.cols()); }
  bool has_colors() const { return colors.cols() == points.cols() && points.cols() > 0; }
};

enum class CloudFrame { kCamera, kTable };

// The pixels (column, row; the centre of the top-left pixel is (0, 0)) where table-frame points
// appear, with distortion (cv::projectPoints). A point at or behind the camera plane gives NaNs.
std::vector<Eigen::Vector2d> Project(const Camera& camera,
                                     const std::vector<Eigen::Vector3d>& table_points);

// The undistorted normalised coordinates (x/z, y/z) of every pixel centre, row by row: the ray
// through pixel (u, v) is (x, y, 1) in the camera frame.
Eigen::Matrix2Xd PixelRays(const Camera& camera);

// Depth images (width × height, row by row) to points, in the camera or the table frame. Pixels
// with no depth (0, NaN or infinite) are skipped. `rgb` (3 bytes a pixel) colours the points when
// it is not empty. Throws scene::InputError when a size does not match the camera's.
PointCloud DepthToCloud(const Camera& camera, const std::vector<std::uint16_t>& depth,
                        CloudFrame frame, const std::vector<std::uint8_t>& rgb = {});
PointCloud DepthToCloud(const Camera& camera, const std::vector<float>& depth_m, CloudFrame frame,
                        const std::vector<std::uint8_t>& rgb = {});

// BOP's scene_camera.json: {"<image id>": {"cam_K": [9 numbers, row-major], "depth_scale": s,
// "cam_R_w2c": [9], "cam_t_w2c": [3, millimetres]}}. The world is the table frame; without
// cam_R_w2c / cam_t_w2c the pose is the identity. Extra keys placewise reads and writes, absent
// in BOP: "width", "height" (else 640 × 480) and "dist_coeffs" [k1, k2, p1, p2, k3]. `image_id`
// empty: the smallest id. Throws scene::InputError naming the file, image and field.
Camera ParseBopCamera(const std::string& json_text, const std::string& image_id = "",
                      const std::string& source = "scene_camera.json");
Camera ReadBopCamera(const std::string& path, const std::string& image_id = "");
std::string WriteBopCamera(const Camera& camera, int image_id = 0);
void WriteBopCameraFile(const Camera& camera, const std::string& path, int image_id = 0);

}  // namespace placewise::perception
