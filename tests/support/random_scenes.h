// Random valid scenes and placement requests, for the property tests and the benchmarks.
// Deterministic for a given seed.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <random>
#include <string>

#include <placewise/constraints/constraint.h>
#include <placewise/scene/polygon.h>
#include <placewise/scene/scene.h>

namespace placewise::testing {

struct RandomSceneOptions {
  int min_objects = 1;
  int max_objects = 8;
  // Table size drawn per scene; with `area_per_object` > 0 the table is instead sized (3:2) so
  // that each object has about that much table area, but never smaller than `min_table`.
  Eigen::Vector2d min_table{0.6, 0.4};
  Eigen::Vector2d max_table{1.2, 0.8};
  double area_per_object = 0.0;
  double custom_fraction = 0.2;  // custom boxes instead of catalog objects
  double stack_fraction = 0.15;  // objects put on top of a support
  double min_gap = 0.005;        // between objects
  // Where the robot's base stands on a table of the drawn size (a keepout the objects avoid),
  // e.g. the mounted arm's BaseFootprint. Unset: no keepout.
  std::function<scene::Polygon2(const scene::Table&)> robot_base;
};

class RandomScenes {
 public:
  explicit RandomScenes(unsigned seed) : rng_(seed) {}

  scene::Scene Scene(const RandomSceneOptions& options = {});
  // An object to place (a catalog class not in the scene, or a movable object of it) and one or
  // two constraints over random references, relations, frames and regions.
  constraints::ConstraintSet Request(const scene::Scene& scene);

  double Uniform(double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(rng_);
  }
  int Integer(int low, int high) { return std::uniform_int_distribution<int>(low, high)(rng_); }
  bool Chance(double p) { return Uniform(0.0, 1.0) < p; }

 private:
  constraints::Constraint RandomConstraint(const std::vector<std::string>& others);
  bool Fits(const scene::Scene& scene, const std::vector<scene::Polygon2>& footprints,
            const scene::Object& object, double min_gap) const;

  std::mt19937 rng_;
  int counter_ = 0;
};

}  // namespace placewise::testing
