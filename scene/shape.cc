// The PCL translation unit of scene/: shape clouds and mesh files.
#include <placewise/scene/shape.h>

#include <pcl/PolygonMesh.h>
#include <pcl/common/common.h>
#include <pcl/conversions.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <numbers>
#include <sstream>

#include <placewise/scene/error.h>
#include <placewise/scene/names.h>

namespace placewise::scene {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// Points around a footprint outline: the hull of the plate's disc (radius 0.13 m) stays within
// 1.2 mm of the circle, and polygon distances stay fast.
constexpr int kRingPoints = 24;
// Surface spacing for the interior samples of a shape's cloud.
constexpr double kSpacing = 0.01;
// Clouds of meshes are thinned to this voxel size.
constexpr float kMeshVoxel = 0.004f;

void Add(Cloud& cloud, double x, double y, double z) {
  cloud.push_back(
      pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)));
}

int Steps(double length) { return std::max(1, static_cast<int>(std::ceil(length / kSpacing))); }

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
void SampleMeshFaces(const Cloud& vertices, const pcl::PolygonMesh& mesh, Cloud& cloud) {
  cloud += vertices;
  for (const pcl::Vertices& face : mesh.polygons) {
    if (face.vertices.size() < 3) continue;
    const Eigen::Vector3f a = vertices[face.vertices[0]].getVector3fMap();
    for (std::size_t t = 1; t + 1 < face.vertices.size(); ++t) {
      const Eigen::Vector3f b = vertices[face.vertices[t]].getVector3fMap();
      const Eigen::Vector3f c = vertices[face.vertices[t + 1]].getVector3fMap();
      const double area = 0.5 * (b - a).cross(c - a).norm();
      const int n = std::min(50, static_cast<int>(std::ceil(std::sqrt(area) / kSpacing)));
      for (int i = 1; i < n; ++i) {
        for (int j = 1; i + j < n; ++j) {
          const float u = static_cast<float>(i) / n;
          const float v = static_cast<float>(j) / n;
          const Eigen::Vector3f p = a + u * (b - a) + v * (c - a);
          cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
        }
      }
    }
  }
}

Cloud LoadMesh(const Shape& shape) {
  const std::string& path = shape.mesh_path;
  if (!std::filesystem::exists(path)) {
    throw InputError("shape.mesh", "mesh file '" + path + "' does not exist");
  }
  const std::string extension = Lowercase(std::filesystem::path(path).extension().string());
  pcl::PolygonMesh mesh;
  int status = -1;
  if (extension == ".ply") {
    status = pcl::io::loadPLYFile(path, mesh);
  } else if (extension == ".obj") {
    status = pcl::io::loadOBJFile(path, mesh);
  } else {
    throw InputError("shape.mesh", "mesh file '" + path + "' is neither .ply nor .obj");
  }
  Cloud vertices;
  if (status >= 0) pcl::fromPCLPointCloud2(mesh.cloud, vertices);
  if (status < 0 || vertices.empty()) {
    throw InputError("shape.mesh", "cannot read a mesh with vertices from '" + path + "'");
  }
  // The readers do not check faces against the vertex count.
  for (std::size_t f = 0; f < mesh.polygons.size(); ++f) {
    for (const auto index : mesh.polygons[f].vertices) {
      if (static_cast<long long>(index) < 0 ||
          static_cast<long long>(index) >= static_cast<long long>(vertices.size())) {
        throw InputError("shape.mesh", "mesh '" + path + "': face " + std::to_string(f) +
                                           " uses vertex " + std::to_string(index) + " of " +
                                           std::to_string(vertices.size()));
      }
    }
  }
  for (const auto& p : vertices) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      throw InputError("shape.mesh",
                       "mesh '" + path + "' has a vertex that is not a finite number");
    }
  }
  Cloud cloud;
  SampleMeshFaces(vertices, mesh, cloud);
  for (auto& p : cloud) p.getVector3fMap() *= static_cast<float>(shape.mesh_scale);
  // Object frame: origin at the bottom centre of the bounding box.
  Eigen::Vector4f min;
  Eigen::Vector4f max;
  pcl::getMinMax3D(cloud, min, max);
  const Eigen::Vector3f origin(0.5f * (min.x() + max.x()), 0.5f * (min.y() + max.y()), min.z());
  for (auto& p : cloud) p.getVector3fMap() -= origin;
  if (cloud.size() > 4000) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud.makeShared());
    grid.setLeafSize(kMeshVoxel, kMeshVoxel, kMeshVoxel);
    Cloud thinned;
    grid.filter(thinned);
    // Voxel centroids pull the outline inwards; keep the original vertices, which define the hull.
    Cloud vertices_in_frame = vertices;
    for (auto& p : vertices_in_frame) {
      p.getVector3fMap() = p.getVector3fMap() * static_cast<float>(shape.mesh_scale) - origin;
    }
    thinned += vertices_in_frame;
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
    out.col(static_cast<Eigen::Index>(i)) = cloud[i].getVector3fMap().cast<double>();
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
