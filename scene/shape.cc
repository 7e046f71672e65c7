// Shape clouds: primitives sampled on a grid, meshes sampled over their triangles.
#include <placewise/scene/shape.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <sstream>

#include <placewise/scene/error.h>
#include <placewise/scene/mesh_io.h>

namespace placewise::scene {
namespace {

using Cloud = std::vector<Eigen::Vector3f>;

// Points around a footprint outline: the hull of the plate's disc (radius 0.13 m) stays within
// 1.2 mm of the circle, and polygon distances stay fast.
constexpr int kRingPoints = 24;
// Surface spacing for the interior samples of a shape's cloud.
constexpr double kSpacing = 0.01;
// Clouds of meshes are thinned to this voxel size.
constexpr float kMeshVoxel = 0.004f;

void Add(Cloud& cloud, double x, double y, double z) {
  cloud.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
}

// (bounded: a reader refuses objects past limits::kObjectSide, a caller of the library may not)
int Steps(double length) {
  return static_cast<int>(std::clamp(std::ceil(length / kSpacing), 1.0, 100000.0));
}

void SampleBox(const Eigen::Vector3d& size, Cloud& cloud) {
  const double hx = 0.5 * size.x();
  const double hy = 0.5 * size.y();
  const int nx = Steps(size.x());
  const int ny = Steps(size.y());
  const int nz = Steps(size.z());
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      const double x = -hx + size.x() * i / nx;
      const double y = -hy + size.y() * j / ny;
      Add(cloud, x, y, 0.0);
      Add(cloud, x, y, size.z());
    }
  }
  for (int k = 1; k < nz; ++k) {
    const double z = size.z() * k / nz;
    for (int i = 0; i <= nx; ++i) {
      Add(cloud, -hx + size.x() * i / nx, -hy, z);
      Add(cloud, -hx + size.x() * i / nx, hy, z);
    }
    for (int j = 1; j < ny; ++j) {
      Add(cloud, -hx, -hy + size.y() * j / ny, z);
      Add(cloud, hx, -hy + size.y() * j / ny, z);
    }
  }
}

void SampleCylinder(const Eigen::Vector3d& size, Cloud& cloud) {
  const double rx = 0.5 * size.x();
  const double ry = 0.5 * size.y();
  const int nz = Steps(size.z());
  for (int k = 0; k <= nz; ++k) {
    const double z = size.z() * k / nz;
    for (int i = 0; i < kRingPoints; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kRingPoints;
      Add(cloud, rx * std::cos(a), ry * std::sin(a), z);
    }
  }
  // Caps: concentric rings.
  const int rings = Steps(std::max(rx, ry));
  for (int r = 0; r < rings; ++r) {
    const double f = static_cast<double>(r) / rings;
    const int points = std::max(1, static_cast<int>(kRingPoints * f));
    for (int i = 0; i < points; ++i) {
      const double a = 2.0 * std::numbers::pi * i / points;
      Add(cloud, f * rx * std::cos(a), f * ry * std::sin(a), 0.0);
      Add(cloud, f * rx * std::cos(a), f * ry * std::sin(a), size.z());
    }
  }
}

void SampleEllipsoid(const Eigen::Vector3d& size, Cloud& cloud) {
  const Eigen::Vector3d radii = 0.5 * size;
  const int latitudes = std::max(4, Steps(std::numbers::pi * radii.z()));
  for (int k = 0; k <= latitudes; ++k) {
    // k = latitudes / 2 (when even) or the nearest rings hold the equator; add it explicitly below.
    const double polar = std::numbers::pi * k / latitudes;
    const double ring = std::sin(polar);
    const double z = radii.z() * (1.0 - std::cos(polar));
    const int points = std::max(1, static_cast<int>(std::round(kRingPoints * ring)));
    for (int i = 0; i < points; ++i) {
      const double a = 2.0 * std::numbers::pi * i / points;
      Add(cloud, ring * radii.x() * std::cos(a), ring * radii.y() * std::sin(a), z);
    }
  }
  for (int i = 0; i < kRingPoints; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kRingPoints;
    Add(cloud, radii.x() * std::cos(a), radii.y() * std::sin(a), radii.z());
  }
}

// Area-weighted deterministic samples over the mesh's triangles, plus every vertex.
Cloud SampleMeshFaces(const Mesh& mesh) {
  Cloud cloud = mesh.vertices;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.vertices[t[0]];
    const Eigen::Vector3f& b = mesh.vertices[t[1]];
    const Eigen::Vector3f& c = mesh.vertices[t[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const int n = std::min(50, static_cast<int>(std::ceil(std::sqrt(area) / kSpacing)));
    for (int i = 1; i < n; ++i) {
      for (int j = 1; i + j < n; ++j) {
        const float u = static_cast<float>(i) / n;
        const float v = static_cast<float>(j) / n;
        cloud.push_back(a + u * (b - a) + v * (c - a));
      }
    }
  }
  return cloud;
}

// One point per occupied voxel of side `leaf`: the centroid of the points in it, in the order of
// the voxels' indices (so the result does not depend on the input's order).
Cloud VoxelCentroids(const Cloud& cloud, float leaf) {
  using Key = std::array<long long, 3>;
  std::vector<std::pair<Key, std::size_t>> keyed;
  keyed.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud[i];
    keyed.push_back({Key{static_cast<long long>(std::floor(p.x() / leaf)),
                         static_cast<long long>(std::floor(p.y() / leaf)),
                         static_cast<long long>(std::floor(p.z() / leaf))},
                     i});
  }
  std::sort(keyed.begin(), keyed.end());
  Cloud out;
  for (std::size_t i = 0; i < keyed.size();) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t j = i;
    for (; j < keyed.size() && keyed[j].first == keyed[i].first; ++j) {
      sum += cloud[keyed[j].second].cast<double>();
    }
    out.push_back((sum / static_cast<double>(j - i)).cast<float>());
    i = j;
  }
  return out;
}

Cloud LoadMesh(const Shape& shape) {
  const Mesh mesh = ReadMeshFile(shape.mesh_path);
  const float scale = static_cast<float>(shape.mesh_scale);
  Cloud cloud = SampleMeshFaces(mesh);
  for (Eigen::Vector3f& p : cloud) p *= scale;
  // Object frame: origin at the bottom centre of the bounding box.
  Eigen::Vector3f min = cloud.front();
  Eigen::Vector3f max = cloud.front();
  for (const Eigen::Vector3f& p : cloud) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  const Eigen::Vector3f origin(0.5f * (min.x() + max.x()), 0.5f * (min.y() + max.y()), min.z());
  for (Eigen::Vector3f& p : cloud) p -= origin;
  if (cloud.size() > 4000) {
    Cloud thinned = VoxelCentroids(cloud, kMeshVoxel);
    // Voxel centroids pull the outline inwards; keep the original vertices, which define the hull.
    for (const Eigen::Vector3f& v : mesh.vertices) thinned.push_back(v * scale - origin);
    cloud.swap(thinned);
  }
  return cloud;
}

std::string CacheKey(const Shape& shape) {
  std::ostringstream key;
  key.precision(17);
  key << static_cast<int>(shape.kind) << ' ' << shape.size.x() << ' ' << shape.size.y() << ' '
      << shape.size.z() << ' ' << shape.mesh_scale << ' ' << shape.mesh_path;
  return key.str();
}

bool IsDisc(const Polygon2& footprint, const Point2& centroid) {
  if (footprint.size() < 12) return false;
  double low = std::numeric_limits<double>::infinity();
  double high = 0.0;
  for (const Point2& p : footprint) {
    const double r = (p - centroid).norm();
    low = std::min(low, r);
    high = std::max(high, r);
  }
  return high - low < 5e-4;
}

// Every vertex turned by π about the centroid lies on the outline. Compared with the outline, not
// the vertices: a hull may keep a vertex on one edge (float noise) that the opposite edge lacks.
bool IsHalfTurnSymmetric(const Polygon2& footprint, const Point2& centroid) {
  for (const Point2& p : footprint) {
    if (std::abs(PointSignedDistance(footprint, 2.0 * centroid - p)) > 5e-4) return false;
  }
  return true;
}

}  // namespace

const char* ShapeKindName(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::kBox:
      return "box";
    case ShapeKind::kCylinder:
      return "cylinder";
    case ShapeKind::kEllipsoid:
      return "ellipsoid";
    case ShapeKind::kMesh:
      return "mesh";
  }
  return "?";
}

Shape Shape::Box(double sx, double sy, double sz) {
  Shape shape;
  shape.kind = ShapeKind::kBox;
  shape.size = Eigen::Vector3d(sx, sy, sz);
  return shape;
}

Shape Shape::Cylinder(double radius, double height) {
  Shape shape;
  shape.kind = ShapeKind::kCylinder;
  shape.size = Eigen::Vector3d(2.0 * radius, 2.0 * radius, height);
  return shape;
}

Shape Shape::Mesh(std::string path, double scale) {
  Shape shape;
  shape.kind = ShapeKind::kMesh;
  shape.mesh_path = std::move(path);
  shape.mesh_scale = scale;
  return shape;
}

Eigen::Matrix3Xd SampleSurface(const Shape& shape) {
  Cloud cloud;
  switch (shape.kind) {
    case ShapeKind::kBox:
      SampleBox(shape.size, cloud);
      break;
    case ShapeKind::kCylinder:
      SampleCylinder(shape.size, cloud);
      break;
    case ShapeKind::kEllipsoid:
      SampleEllipsoid(shape.size, cloud);
      break;
    case ShapeKind::kMesh:
      cloud = LoadMesh(shape);
      break;
  }
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(cloud.size()));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out.col(static_cast<Eigen::Index>(i)) = cloud[i].cast<double>();
  }
  return out;
}

std::shared_ptr<const ShapeModel> ModelOf(const Shape& shape) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const ShapeModel>> cache;
  const std::string key = CacheKey(shape);
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  auto model = std::make_shared<ShapeModel>();
  model->shape = shape;
  model->cloud = SampleSurface(shape);
  model->footprint = ConvexFootprint(model->cloud);
  if (model->footprint.size() < 3) {
    throw InputError("shape", std::string("the ") + ShapeKindName(shape.kind) +
                                  " has no area on the table plane");
  }
  const Eigen::Vector3d low = model->cloud.rowwise().minCoeff();
  const Eigen::Vector3d high = model->cloud.rowwise().maxCoeff();
  model->height = high.z() - low.z();
  if (shape.kind == ShapeKind::kMesh) model->shape.size = high - low;
  model->centroid = Centroid(model->footprint);
  model->radius = RadiusAbout(model->footprint, model->centroid);
  model->rotation_invariant = IsDisc(model->footprint, model->centroid);
  model->half_turn_symmetric = IsHalfTurnSymmetric(model->footprint, model->centroid);
  std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(key, std::move(model)).first->second;
}

}  // namespace placewise::scene
