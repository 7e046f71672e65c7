// Collision primitives of the arm module: the robot's links, the table, the scene's objects and
// the held object are each a list of primitives in their body frame.
#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace placewise::arm {

struct Primitive {
  enum class Kind { kBox, kCylinder, kCapsule, kSphere, kConvex };
  Kind kind = Kind::kBox;
  // kBox: full extents along x, y, z. kCylinder / kCapsule: (radius, length along local z, 0);
  // a capsule's length excludes its two hemispherical caps. kSphere: (radius, 0, 0).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  // kConvex: points in the primitive's frame; the collision shape is their convex hull.
  std::vector<Eigen::Vector3d> points;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the body frame

  static Primitive Box(const Eigen::Vector3d& extents,
                       const Eigen::Isometry3d& origin = Eigen::Isometry3d::Identity());
  static Primitive Cylinder(double radius, double length,
                            const Eigen::Isometry3d& origin = Eigen::Isometry3d::Identity());
  static Primitive Capsule(double radius, double length,
                           const Eigen::Isometry3d& origin = Eigen::Isometry3d::Identity());
  static Primitive Sphere(double radius,
                          const Eigen::Isometry3d& origin = Eigen::Isometry3d::Identity());
  static Primitive Convex(std::vector<Eigen::Vector3d> points,
                          const Eigen::Isometry3d& origin = Eigen::Isometry3d::Identity());
};

}  // namespace placewise::arm
