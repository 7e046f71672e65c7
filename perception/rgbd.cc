// Ray-cast RGB-D rendering of a scene's primitives; OpenCV only for the image files.
#include <placewise/perception/rgbd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include <placewise/render/png.h>
#include <placewise/scene/catalog.h>
#include <placewise/scene/error.h>

namespace placewise::perception {
namespace {

using scene::InputError;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Hit {
  double t = kInf;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // object frame
};

// An object in the form the ray caster needs: its frame, primitive and colour.
struct Primitive {
  scene::ShapeKind kind = scene::ShapeKind::kBox;
  Eigen::Vector3d position;
  double cos_yaw = 1.0;
  double sin_yaw = 0.0;
  Eigen::Vector3d size;
  scene::Polygon2 footprint;  // object frame; for meshes (the prism)
  double height = 0.0;
  Eigen::Vector3d center;  // of the bounding sphere, table frame
  double radius = 0.0;
  Eigen::Vector3d rgb;

  Eigen::Vector3d ToObject(const Eigen::Vector3d& v) const {
    return {cos_yaw * v.x() + sin_yaw * v.y(), -sin_yaw * v.x() + cos_yaw * v.y(), v.z()};
  }
  Eigen::Vector3d ToTable(const Eigen::Vector3d& v) const {
    return {cos_yaw * v.x() - sin_yaw * v.y(), sin_yaw * v.x() + cos_yaw * v.y(), v.z()};
  }
};

void Keep(Hit& best, double t, const Eigen::Vector3d& normal) {
  if (t > 1e-9 && t < best.t) best = Hit{t, normal};
}

// Axis-aligned box [low, high] (slabs).
void IntersectBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& low,
                  const Eigen::Vector3d& high, Hit& best) {
  double t_near = -kInf;
  double t_far = kInf;
  int axis = 2;
  double sign = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (o[i] < low[i] || o[i] > high[i]) return;
      continue;
    }
    double t0 = (low[i] - o[i]) / d[i];
    double t1 = (high[i] - o[i]) / d[i];
    double entering_sign = -1.0;
    if (t0 > t1) std::swap(t0, t1), entering_sign = 1.0;
    if (t0 > t_near) t_near = t0, axis = i, sign = entering_sign;
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far || t_far < 0.0) return;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  normal[axis] = sign;
  Keep(best, t_near, normal);
}

// Elliptic cylinder, diameters size.x, size.y along x and y, from z = 0 to size.z.
void IntersectCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                       const Eigen::Vector3d& size, Hit& best) {
  const double rx = 0.5 * size.x();
  const double ry = 0.5 * size.y();
  const double h = size.z();
  const double ox = o.x() / rx, oy = o.y() / ry, dx = d.x() / rx, dy = d.y() / ry;
  const double a = dx * dx + dy * dy;
  if (a > 1e-18) {
    const double b = 2.0 * (ox * dx + oy * dy);
    const double c = ox * ox + oy * oy - 1.0;
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / (2.0 * a);
      const double z = o.z() + t * d.z();
      if (z >= 0.0 && z <= h) {
        const double x = ox + t * dx, y = oy + t * dy;
        Keep(best, t, Eigen::Vector3d(x / rx, y / ry, 0.0).normalized());
      }
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (const double cap : {0.0, h}) {
      const double t = (cap - o.z()) / d.z();
      const double x = ox + t * dx, y = oy + t * dy;
      if (x * x + y * y <= 1.0) Keep(best, t, Eigen::Vector3d(0, 0, cap > 0.0 ? 1.0 : -1.0));
    }
  }
}

// Ellipsoid inscribed in the box of `size` standing on z = 0.
void IntersectEllipsoid(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                        const Eigen::Vector3d& size, Hit& best) {
  const Eigen::Vector3d radii = 0.5 * size;
  const Eigen::Vector3d os = (o - Eigen::Vector3d(0, 0, radii.z())).cwiseQuotient(radii);
  const Eigen::Vector3d ds = d.cwiseQuotient(radii);
  const double a = ds.squaredNorm();
  const double b = 2.0 * os.dot(ds);
  const double c = os.squaredNorm() - 1.0;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return;
  const double t = (-b - std::sqrt(disc)) / (2.0 * a);
  const Eigen::Vector3d p = os + t * ds;
  Keep(best, t, p.cwiseQuotient(radii).normalized());
}

// Prism of a convex CCW polygon from z = 0 to `height` (Cyrus–Beck clipping).
void IntersectPrism(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                    const scene::Polygon2& polygon, double height, Hit& best) {
  double t_near = -kInf;
  double t_far = kInf;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  auto clip = [&](const Eigen::Vector3d& n, double offset) {  // inside: n·p ≤ offset
    const double denom = n.dot(d);
    const double dist = offset - n.dot(o);
    if (std::abs(denom) < 1e-15) return dist >= 0.0;
    const double t = dist / denom;
    if (denom < 0.0) {
      if (t > t_near) t_near = t, normal = n;
    } else {
      t_far = std::min(t_far, t);
    }
    return true;
  };
  if (!clip(Eigen::Vector3d(0, 0, 1), height) || !clip(Eigen::Vector3d(0, 0, -1), 0.0)) return;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const scene::Point2& a = polygon[i];
    const scene::Point2& b = polygon[(i + 1) % polygon.size()];
    const Eigen::Vector3d n = Eigen::Vector3d(b.y() - a.y(), a.x() - b.x(), 0.0).normalized();
    if (!clip(n, n.x() * a.x() + n.y() * a.y())) return;
  }
  if (t_near > t_far || t_far < 0.0) return;
  Keep(best, t_near, normal);
}

Hit Intersect(const Primitive& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  Hit hit;
  // Bounding sphere first: most rays miss most objects.
  const Eigen::Vector3d oc = origin - p.center;
  const double b = oc.dot(dir);
  const double c = oc.squaredNorm() - p.radius * p.radius;
  if (b * b - dir.squaredNorm() * c < 0.0) return hit;
  const Eigen::Vector3d o = p.ToObject(origin - p.position);
  const Eigen::Vector3d d = p.ToObject(dir);
  switch (p.kind) {
    case scene::ShapeKind::kBox:
      IntersectBox(o, d, Eigen::Vector3d(-0.5 * p.size.x(), -0.5 * p.size.y(), 0.0),
                   Eigen::Vector3d(0.5 * p.size.x(), 0.5 * p.size.y(), p.size.z()), hit);
      break;
    case scene::ShapeKind::kCylinder:
      IntersectCylinder(o, d, p.size, hit);
      break;
    case scene::ShapeKind::kEllipsoid:
      IntersectEllipsoid(o, d, p.size, hit);
      break;
    case scene::ShapeKind::kMesh:
      IntersectPrism(o, d, p.footprint, p.height, hit);
      break;
  }
  return hit;
}

Primitive PrimitiveOf(const scene::Object& object) {
  Primitive p;
  p.kind = object.shape.kind;
  p.position = object.position;
  p.cos_yaw = std::cos(object.yaw);
  p.sin_yaw = std::sin(object.yaw);
  p.size = object.shape.size;
  p.footprint = object.model->footprint;
  p.height = object.model->height;
  double reach = 0.0;
  for (const scene::Point2& v : p.footprint) reach = std::max(reach, v.norm());
  reach = std::max(reach, 0.5 * std::hypot(p.size.x(), p.size.y()));
  p.center = object.position + Eigen::Vector3d(0, 0, 0.5 * p.height);
  p.radius = std::hypot(reach, 0.5 * std::max(p.height, p.size.z())) + 1e-6;
  const Eigen::Vector3i rgb = scene::Catalog::Builtin().ColorRgb(object.color);
  p.rgb = rgb.cast<double>();
  return p;
}

std::uint8_t Channel(double value) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
}

}  // namespace

std::vector<std::uint16_t> RgbdImage::DepthRaw(double depth_scale) const {
  std::vector<std::uint16_t> raw(depth_m.size(), 0);
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    const double value = std::round(depth_m[i] * 1e3 / depth_scale);
    if (depth_m[i] > 0.0f && value <= 65535.0) raw[i] = static_cast<std::uint16_t>(value);
  }
  return raw;
}

Camera DefaultCamera(const scene::Table& table, int width, int height) {
  if (width <= 0 || height <= 0) {
    throw InputError("camera.size", "width and height must be > 0, got " + std::to_string(width) +
                                        " × " + std::to_string(height));
  }
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = camera.fy = 0.82 * width;
  camera.cx = 0.5 * (width - 1);
  camera.cy = 0.5 * (height - 1);
  const double elevation = std::numbers::pi / 4.0;
  const Eigen::Vector3d back(-std::cos(elevation), 0.0, std::sin(elevation));
  Eigen::Matrix3d rotation;  // columns: the camera's x (right), y (down), z (forward)
  const Eigen::Vector3d forward = -back;
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  rotation.col(0) = right;
  rotation.col(1) = forward.cross(right);
  rotation.col(2) = forward;
  std::vector<Eigen::Vector3d> corners;
  for (const double z : {0.0, 0.3}) {
    for (const double sx : {-0.5, 0.5}) {
      for (const double sy : {-0.5, 0.5}) {
        corners.emplace_back(sx * table.size.x(), sy * table.size.y(), z);
      }
    }
  }
  const double margin = 0.03 * width;
  for (double distance = 0.3;; distance += 0.01) {
    camera.camera_to_table.linear() = rotation;
    camera.camera_to_table.translation() = distance * back;
    const std::vector<Eigen::Vector2d> pixels = Project(camera, corners);
    const bool inside = std::all_of(pixels.begin(), pixels.end(), [&](const Eigen::Vector2d& p) {
      return p.x() >= margin && p.x() <= width - 1 - margin && p.y() >= margin &&
             p.y() <= height - 1 - margin;
    });
    if (inside || distance > 100.0) break;
  }
  return camera;
}

RgbdImage RenderRgbd(const scene::Scene& scene, const Camera& camera, const RgbdOptions& options) {
  camera.Validate();
  std::vector<Primitive> primitives;
  primitives.reserve(scene.objects.size());
  for (const scene::Object& object : scene.objects) primitives.push_back(PrimitiveOf(object));
  RgbdImage image;
  image.width = camera.width;
  image.height = camera.height;
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  image.rgb.assign(3 * pixels, 0);
  image.depth_m.assign(pixels, 0.0f);
  const Eigen::Matrix2Xd rays = PixelRays(camera);
  const Eigen::Matrix3d rotation = camera.camera_to_table.linear();
  const Eigen::Vector3d origin = camera.camera_to_table.translation();
  const Eigen::Vector2d half_table = 0.5 * scene.table.size;
  for (std::size_t i = 0; i < pixels; ++i) {
    const Eigen::Index col = static_cast<Eigen::Index>(i);
    // Unnormalised, with z = 1 in the camera frame: the ray parameter is the depth.
    const Eigen::Vector3d dir = rotation * Eigen::Vector3d(rays(0, col), rays(1, col), 1.0);
    double best_t = kInf;
    Eigen::Vector3d rgb = options.background_rgb.cast<double>();
    if (dir.z() < 0.0) {
      const double t = -origin.z() / dir.z();
      const Eigen::Vector3d p = origin + t * dir;
      if (t > 0.0 && std::abs(p.x()) <= half_table.x() && std::abs(p.y()) <= half_table.y()) {
        best_t = t;
        rgb = options.table_rgb.cast<double>();
      }
    }
    for (const Primitive& primitive : primitives) {
      const Hit hit = Intersect(primitive, origin, dir);
      if (hit.t >= best_t) continue;
      best_t = hit.t;
      const Eigen::Vector3d normal = primitive.ToTable(hit.normal);
      const double facing = std::abs(normal.dot(dir.normalized()));
      rgb = primitive.rgb * (0.8 + 0.2 * facing);
    }
    if (best_t < kInf) image.depth_m[i] = static_cast<float>(best_t);
    for (int c = 0; c < 3; ++c) image.rgb[3 * i + c] = Channel(rgb[c]);
  }
  return image;
}

PointCloud CloudOf(const RgbdImage& image, const Camera& camera, CloudFrame frame) {
  return DepthToCloud(camera, image.depth_m, frame, image.rgb);
}

void WriteRgbd(const RgbdImage& image, const Camera& camera, const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError("output", "cannot create '" + dir + "': " + error.message());
  const std::filesystem::path base(dir);
  const std::vector<std::uint16_t> raw = image.DepthRaw(camera.depth_scale);
  render::WritePngFile((base / "rgb.png").string(), image.width, image.height,
                       render::PngFormat::kRgb8, image.rgb.data());
  render::WritePngFile((base / "depth.png").string(), image.width, image.height,
                       render::PngFormat::kGray16, raw.data());
  WriteBopCameraFile(camera, (base / "scene_camera.json").string());
}

}  // namespace placewise::perception
