#include <placewise/arm/shapes.h>

#include <utility>

namespace placewise::arm {

Primitive Primitive::Box(const Eigen::Vector3d& extents, const Eigen::Isometry3d& origin) {
  Primitive p;
  p.kind = Kind::kBox;
  p.size = extents;
  p.origin = origin;
  return p;
}

Primitive Primitive::Cylinder(double radius, double length, const Eigen::Isometry3d& origin) {
  Primitive p;
  p.kind = Kind::kCylinder;
  p.size = {radius, length, 0.0};
  p.origin = origin;
  return p;
}

Primitive Primitive::Capsule(double radius, double length, const Eigen::Isometry3d& origin) {
  Primitive p = Cylinder(radius, length, origin);
  p.kind = Kind::kCapsule;
  return p;
}

Primitive Primitive::Sphere(double radius, const Eigen::Isometry3d& origin) {
  Primitive p;
  p.kind = Kind::kSphere;
  p.size = {radius, 0.0, 0.0};
  p.origin = origin;
  return p;
}

Primitive Primitive::Convex(std::vector<Eigen::Vector3d> points, const Eigen::Isometry3d& origin) {
  Primitive p;
  p.kind = Kind::kConvex;
  p.points = std::move(points);
  p.origin = origin;
  return p;
}

}  // namespace placewise::arm
