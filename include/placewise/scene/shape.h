// Object shapes: a primitive fitted to a model box (box, cylinder, ellipsoid) or a PLY/OBJ mesh,
// sampled as a point cloud and reduced to a footprint on the table plane.
//
//   Shape mug = Shape::Cylinder(0.04, 0.08);
//   std::shared_ptr<const ShapeModel> model = ModelOf(mug);     // cached per shape
//   Polygon2 footprint = model->footprint;                       // object frame, CCW
//
// The object frame has its origin at the centre of the bottom of the bounding box in the resting
// pose, z up. Footprints are hulled with CGAL; only Eigen crosses this header.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>

#include <placewise/scene/polygon.h>

namespace placewise::scene {

enum class ShapeKind { kBox, kCylinder, kEllipsoid, kMesh };

const char* ShapeKindName(ShapeKind kind);

struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  // Extent along the object's x, y, z: box sides; cylinder (elliptic allowed) diameters and
  // height; ellipsoid diameters. For meshes, filled in from the mesh's bounding box.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  // Meshes only: the file (PLY or OBJ) and the factor that turns its units into metres.
  std::string mesh_path;
  double mesh_scale = 1.0;

  static Shape Box(double sx, double sy, double sz);
  static Shape Cylinder(double radius, double height);
  static Shape Mesh(std::string path, double scale = 1.0);

  bool operator==(const Shape&) const = default;
};

struct ShapeModel {
  Shape shape;
  // Surface points in the object frame (3 × N).
  Eigen::Matrix3Xd cloud;
  // Convex hull of the cloud projected on the table plane, object frame, CCW, at most
  // kMaxPolygonVertices vertices.
  Polygon2 footprint;
  double height = 0.0;
  // Centroid of `footprint` and the largest distance from it to a vertex.
  Point2 centroid = Point2::Zero();
  double radius = 0.0;
  // True when the footprint is a disc: turning it changes nothing.
  bool rotation_invariant = false;
  // True when turning by π gives the same footprint (boxes, ellipses): yaw matters modulo π.
  bool half_turn_symmetric = false;
};

// Samples the shape's surface into a cloud (object frame). Meshes are read by ReadMeshFile
// (mesh_io.h); a file that is missing or unreadable throws InputError naming the path.
Eigen::Matrix3Xd SampleSurface(const Shape& shape);

// The shape's model, computed once per distinct shape and shared afterwards (thread-safe).
std::shared_ptr<const ShapeModel> ModelOf(const Shape& shape);

// Convex hull (CGAL) of the points projected on the table plane, CCW.
Polygon2 ConvexHull2(const std::vector<Point2>& points);
Polygon2 ConvexFootprint(const Eigen::Matrix3Xd& cloud);

}  // namespace placewise::scene
