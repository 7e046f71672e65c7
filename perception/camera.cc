// The OpenCV translation unit of the camera model.
#include <placewise/perception/camera.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>
#include "scene/json_util.h"

namespace placewise::perception {
namespace {

using nlohmann::json;
using scene::InputError;

bool Finite(double v) { return std::isfinite(v); }

cv::Mat CameraMatrix(const Camera& camera) {
  return (cv::Mat_<double>(3, 3) << camera.fx, 0.0, camera.cx, 0.0, camera.fy, camera.cy, 0.0, 0.0,
          1.0);
}

cv::Mat DistortionVector(const Camera& camera) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = camera.distortion[i];
  return d;
}

template <typename Depth>
PointCloud DepthImageToCloud(const Camera& camera, const std::vector<Depth>& depth,
                             double to_metres, CloudFrame frame,
                             const std::vector<std::uint8_t>& rgb) {
  camera.Validate();
  const std::size_t pixels =
      static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height);
  if (depth.size() != pixels) {
    throw InputError("depth", "the depth image has " + std::to_string(depth.size()) +
                                  " pixels, the camera " + std::to_string(camera.width) + " × " +
                                  std::to_string(camera.height));
  }
  if (!rgb.empty() && rgb.size() != 3 * pixels) {
    throw InputError("rgb", "the colour image has " + std::to_string(rgb.size() / 3) +
                                " pixels, the depth image " + std::to_string(pixels));
  }
  const Eigen::Matrix2Xd rays = PixelRays(camera);
  const Eigen::Isometry3d pose =
      frame == CloudFrame::kTable ? camera.camera_to_table : Eigen::Isometry3d::Identity();
  std::size_t valid = 0;
  for (const Depth d : depth) {
    const double z = static_cast<double>(d) * to_metres;
    if (std::isfinite(z) && z > 0.0) ++valid;
  }
  PointCloud cloud;
  cloud.points.resize(3, static_cast<Eigen::Index>(valid));
  if (!rgb.empty()) cloud.colors.resize(3, static_cast<Eigen::Index>(valid));
  cloud.sensor_origin = pose.translation();
  Eigen::Index n = 0;
  for (std::size_t i = 0; i < pixels; ++i) {
    const double z = static_cast<double>(depth[i]) * to_metres;
    if (!std::isfinite(z) || z <= 0.0) continue;
    const Eigen::Index col = static_cast<Eigen::Index>(i);
    const Eigen::Vector3d p(rays(0, col) * z, rays(1, col) * z, z);
    cloud.points.col(n) = (pose * p).cast<float>();
    if (!rgb.empty()) {
      for (int c = 0; c < 3; ++c) cloud.colors(c, n) = rgb[3 * i + c];
    }
    ++n;
  }
  return cloud;
}

json NumberArray(const double* values, int count) {
  json out = json::array();
  for (int i = 0; i < count; ++i) out.push_back(values[i]);
  return out;
}

template <int N>
Eigen::Matrix<double, N, 1> ReadNumbers(const json& image, const char* key,
                                        const std::string& field) {
  const std::string path = field + "." + key;
  if (!image.contains(key)) throw InputError(path, "missing");
  return scene::ReadVector<N>(image.at(key), path, (std::to_string(N) + " numbers").c_str());
}

}  // namespace

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return k;
}

bool Camera::distorted() const {
  return std::any_of(distortion.begin(), distortion.end(), [](double d) { return d != 0.0; });
}

void Camera::Validate() const {
  if (width <= 0 || height <= 0) {
    throw InputError("camera.size", "width and height must be > 0, got " + std::to_string(width) +
                                        " × " + std::to_string(height));
  }
  if (!Finite(fx) || fx <= 0.0) {
    throw InputError("camera.fx", "must be finite and > 0, got " + scene::FormatNumber(fx));
  }
  if (!Finite(fy) || fy <= 0.0) {
    throw InputError("camera.fy", "must be finite and > 0, got " + scene::FormatNumber(fy));
  }
  if (!Finite(cx) || !Finite(cy)) throw InputError("camera.cx", "principal point must be finite");
  for (double d : distortion) {
    if (!Finite(d)) throw InputError("camera.distortion", "coefficients must be finite");
  }
  if (!camera_to_table.matrix().allFinite()) {
    throw InputError("camera.pose", "camera-to-table pose must be finite");
  }
  const Eigen::Matrix3d r = camera_to_table.linear();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0.0) {
    throw InputError("camera.pose", "camera-to-table rotation is not a rotation");
  }
  if (!Finite(depth_scale) || depth_scale <= 0.0) {
    throw InputError("camera.depth_scale",
                     "must be finite and > 0, got " + scene::FormatNumber(depth_scale));
  }
}

std::vector<Eigen::Vector2d> Project(const Camera& camera,
                                     const std::vector<Eigen::Vector3d>& table_points) {
  camera.Validate();
  const Eigen::Isometry3d table_to_camera = camera.camera_to_table.inverse();
  std::vector<cv::Point3d> in;
  in.reserve(table_points.size());
  for (const Eigen::Vector3d& p : table_points) {
    const Eigen::Vector3d c = table_to_camera * p;
    in.emplace_back(c.x(), c.y(), c.z());
  }
  std::vector<Eigen::Vector2d> out(
      table_points.size(), Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
  if (in.empty()) return out;
  std::vector<cv::Point2d> pixels;
  // The points are already in the camera frame: no rotation, no translation.
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), CameraMatrix(camera),
                    DistortionVector(camera), pixels);
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i].z > 1e-9) out[i] = Eigen::Vector2d(pixels[i].x, pixels[i].y);
  }
  return out;
}

Eigen::Matrix2Xd PixelRays(const Camera& camera) {
  camera.Validate();
  const Eigen::Index count = static_cast<Eigen::Index>(camera.width) * camera.height;
  Eigen::Matrix2Xd rays(2, count);
  if (!camera.distorted()) {
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        const Eigen::Index i = static_cast<Eigen::Index>(v) * camera.width + u;
        rays(0, i) = (u - camera.cx) / camera.fx;
        rays(1, i) = (v - camera.cy) / camera.fy;
      }
    }
    return rays;
  }
  std::vector<cv::Point2d> pixels;
  pixels.reserve(static_cast<std::size_t>(count));
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) pixels.emplace_back(u, v);
  }
  std::vector<cv::Point2d> normalised;
  // Iterate more than OpenCV's default 5 times: strong radial distortion at the image corners
  // needs it for sub-pixel round trips.
  cv::undistortPoints(pixels, normalised, CameraMatrix(camera), DistortionVector(camera),
                      cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12));
  for (Eigen::Index i = 0; i < count; ++i) {
    rays(0, i) = normalised[static_cast<std::size_t>(i)].x;
    rays(1, i) = normalised[static_cast<std::size_t>(i)].y;
  }
  return rays;
}

PointCloud DepthToCloud(const Camera& camera, const std::vector<std::uint16_t>& depth,
                        CloudFrame frame, const std::vector<std::uint8_t>& rgb) {
  return DepthImageToCloud(camera, depth, camera.depth_scale * 1e-3, frame, rgb);
}

PointCloud DepthToCloud(const Camera& camera, const std::vector<float>& depth_m, CloudFrame frame,
                        const std::vector<std::uint8_t>& rgb) {
  return DepthImageToCloud(camera, depth_m, 1.0, frame, rgb);
}

Camera ParseBopCamera(const std::string& json_text, const std::string& image_id,
                      const std::string& source) {
  json document;
  try {
    document = scene::ParseJsonDocument(json_text, "camera");
  } catch (const InputError& e) {
    throw InputError(e.field(), e.message() + " (in " + source + ")");
  }
  if (!document.is_object() || document.empty()) {
    throw InputError(source, "expected an object of images: {\"0\": {\"cam_K\": [...], ...}}");
  }
  std::string id = image_id;
  if (id.empty()) {
    // BOP ids are numbers written as strings: take the smallest, not the first in text order.
    long best = std::numeric_limits<long>::max();
    for (const auto& [key, value] : document.items()) {
      char* end = nullptr;
      const long number = std::strtol(key.c_str(), &end, 10);
      if (end && *end == '\0' && number < best) best = number, id = key;
    }
    if (id.empty()) id = document.begin().key();
  }
  if (!document.contains(id)) {
    std::vector<std::string> ids;
    for (const auto& [key, value] : document.items()) ids.push_back(key);
    throw InputError(source + "[\"" + id + "\"]",
                     "no such image (the file has " + scene::JoinList(ids) + ")");
  }
  const json& image = document.at(id);
  const std::string field = source + "[\"" + id + "\"]";
  if (!image.is_object()) throw InputError(field, "expected an object with cam_K");
  Camera camera;
  const Eigen::Matrix<double, 9, 1> k = ReadNumbers<9>(image, "cam_K", field);
  if (k(1) != 0.0 || k(3) != 0.0 || k(6) != 0.0 || k(7) != 0.0 || k(8) != 1.0) {
    throw InputError(field + ".cam_K",
                     "expected [fx, 0, cx, 0, fy, cy, 0, 0, 1] (row-major, no skew)");
  }
  camera.fx = k(0);
  camera.cx = k(2);
  camera.fy = k(4);
  camera.cy = k(5);
  if (!(camera.fx > 0.0) || !(camera.fy > 0.0)) {
    throw InputError(field + ".cam_K", "focal lengths must be > 0");
  }
  if (image.contains("depth_scale")) {
    camera.depth_scale = scene::ReadNumber(image.at("depth_scale"), field + ".depth_scale");
    if (camera.depth_scale <= 0.0) throw InputError(field + ".depth_scale", "must be > 0");
  }
  for (const char* key : {"width", "height"}) {
    if (!image.contains(key)) continue;
    const json& value = image.at(key);
    if (!value.is_number_integer() || value.get<long>() <= 0 || value.get<long>() > 100000) {
      throw InputError(field + "." + key, "expected a positive whole number of pixels");
    }
    (std::string(key) == "width" ? camera.width : camera.height) = value.get<int>();
  }
  if (image.contains("dist_coeffs")) {
    const Eigen::Matrix<double, 5, 1> d = ReadNumbers<5>(image, "dist_coeffs", field);
    for (int i = 0; i < 5; ++i) camera.distortion[i] = d(i);
  }
  const bool has_r = image.contains("cam_R_w2c");
  const bool has_t = image.contains("cam_t_w2c");
  if (has_r != has_t) {
    throw InputError(field + (has_r ? ".cam_t_w2c" : ".cam_R_w2c"),
                     "missing: cam_R_w2c and cam_t_w2c come together");
  }
  if (has_r) {
    const Eigen::Matrix<double, 9, 1> r = ReadNumbers<9>(image, "cam_R_w2c", field);
    const Eigen::Vector3d t = ReadNumbers<3>(image, "cam_t_w2c", field);
    Eigen::Matrix3d rotation;
    rotation << r(0), r(1), r(2), r(3), r(4), r(5), r(6), r(7), r(8);
    if ((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() > 1e-4 ||
        rotation.determinant() < 0.0) {
      throw InputError(field + ".cam_R_w2c", "is not a rotation matrix (row-major)");
    }
    // BOP files hold rotations to 6 decimals or so: make it exactly orthonormal.
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(rotation,
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();
    world_to_camera.linear() = svd.matrixU() * svd.matrixV().transpose();
    world_to_camera.translation() = t * 1e-3;
    camera.camera_to_table = world_to_camera.inverse();
  }
  try {
    camera.Validate();
  } catch (const InputError& e) {
    throw InputError(field + "." + e.field(), e.message());
  }
  return camera;
}

Camera ReadBopCamera(const std::string& path, const std::string& image_id) {
  return ParseBopCamera(scene::ReadTextFile(path, "camera"), image_id, path);
}

std::string WriteBopCamera(const Camera& camera, int image_id) {
  camera.Validate();
  const Eigen::Isometry3d world_to_camera = camera.camera_to_table.inverse();
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r = world_to_camera.linear();
  const Eigen::Vector3d t = world_to_camera.translation() * 1e3;
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> k = camera.K();
  json image;
  image["cam_K"] = NumberArray(k.data(), 9);
  image["depth_scale"] = camera.depth_scale;
  image["cam_R_w2c"] = NumberArray(r.data(), 9);
  image["cam_t_w2c"] = NumberArray(t.data(), 3);
  image["width"] = camera.width;
  image["height"] = camera.height;
  if (camera.distorted()) image["dist_coeffs"] = NumberArray(camera.distortion.data(), 5);
  json document;
  document[std::to_string(image_id)] = image;
  return document.dump(2) + "\n";
}

void WriteBopCameraFile(const Camera& camera, const std::string& path, int image_id) {
  const std::string text = WriteBopCamera(camera, image_id);
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw InputError("output", "cannot write '" + path + "'");
}

}  // namespace placewise::perception
