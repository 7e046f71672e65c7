// Collision checking with FCL: static bodies (the table, the scene's objects) and moving bodies
// (robot links, the held object) whose poses are given per query. FCL stays in collision.cc.
//
//   CollisionWorld world;
//   world.AddStatic("table", {Primitive::Box({0.9, 0.6, 0.04}, down)},
//                   Eigen::Isometry3d::Identity());
//   int hand = world.AddMoving("panda_hand", robot.links()[7].collisions);
//   world.Allow("panda_leftfinger", "013_apple");           // touching what is grasped
//   Contact c;
//   if (world.InCollision(poses, &c)) ...                   // poses: one per moving body
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include <placewise/arm/shapes.h>

namespace placewise::arm {

struct Contact {
  std::string a;  // a moving body
  std::string b;  // a static or another moving body
};

class CollisionWorld {
 public:
  CollisionWorld();
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  // Adds or replaces a static body. Throws std::invalid_argument on a degenerate primitive
  // (non-positive or non-finite size, fewer than 4 non-coplanar convex points), naming the body.
  // A kConvex primitive's hull is computed here (quickhull; thousands of points are fine).
  void AddStatic(const std::string& id, const std::vector<Primitive>& shapes,
                 const Eigen::Isometry3d& pose);
  void RemoveStatic(const std::string& id);  // no-op for an unknown id
  bool HasStatic(const std::string& id) const;

  // Adds a moving body; returns its index (the position of its pose in every query). Moving
  // bodies are never removed; an empty `shapes` body collides with nothing (a placeholder).
  // Degenerate primitives throw as in AddStatic.
  int AddMoving(const std::string& name, const std::vector<Primitive>& shapes);
  // Replaces a moving body's shapes (the held object attached to the hand changes). Throws
  // std::out_of_range on a bad index.
  void SetMovingShapes(int index, const std::vector<Primitive>& shapes);
  int moving_count() const;

  // Contacts between these two bodies (by name, moving or static, order irrelevant) are ignored
  // until Disallow. The names need not exist yet: the pair applies to bodies added later.
  void Allow(const std::string& a, const std::string& b);
  void Disallow(const std::string& a, const std::string& b);

  // Whether any moving body, at `poses` (one per moving body, table frame), touches a static
  // body or another moving body, pairs allowed above excepted. Fills `first` when given.
  // Touching counts: shapes closer than `padding` (default 0) + 10 µm are in collision (FCL's
  // GJK misses contacts below about 1 µm). The distance test is exact for every primitive: each
  // shape is grown by half the margin (spheres and capsules exactly, boxes, cylinders and hulls
  // to an enclosing shape), and only where that overestimates does an FCL distance query decide.
  // Throws std::invalid_argument on a wrong number of poses or a non-finite pose. About 2 µs
  // for a 7-joint arm (12 moving bodies) over a table with 24 objects. Concurrent queries
  // are safe: they share no scratch state.
  bool InCollision(const std::vector<Eigen::Isometry3d>& poses, Contact* first = nullptr) const;
  // Throws std::invalid_argument on a negative padding.
  void set_padding(double metres);

  // Least distance between moving body `index` at `pose` and every static body (for reports),
  // allowed pairs excepted: 0 when touching or overlapping, +infinity with nothing to measure.
  // Throws std::out_of_range on a bad index.
  double StaticDistance(int index, const Eigen::Isometry3d& pose) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace placewise::arm
