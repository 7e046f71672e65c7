// A placement request compiled against a scene: the object's footprint, every constraint as
// geometry, the obstacles and the hard rules (on the table, clearance ≥ 0.01 m from everything
// but its own support or container, something beneath it). It answers the exact question "does
// this pose hold, by how much" and gives the objective and residuals that solvers minimise.
//
//   PlacementProblem problem(scene, set);                  // throws scene::InputError
//   if (problem.infeasibility()) { ... problem.infeasibility()->reason ... }
//   Verification v = problem.Verify({0.1, 0.2, 0.0});       // v.feasible, v.constraints[i].margin
//   double f = problem.Objective({0.1, 0.2, 0.0});          // lower = more natural
//
// The predicates here are the one source of truth for the solver, the agent, the evaluation
// and the tests.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <placewise/constraints/constraint.h>
#include <placewise/constraints/relations.h>
#include <placewise/scene/polygon.h>
#include <placewise/scene/scene.h>

namespace placewise::constraints {

// The pose of the object's origin on its support plane; z follows from the support.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

struct ConstraintCheck {
  Constraint constraint;
  bool holds = false;
  double margin = 0.0;  // metres; ≥ 0 where it holds
  std::string description;
  // The gap to the reference (a group's hull; for between the nearer of the two), the distance a
  // person would measure; unset for relations without a reference.
  std::optional<double> gap;
};

struct Verification {
  bool feasible = false;  // every required constraint and every hard rule holds
  std::vector<ConstraintCheck> constraints;
  double z = 0.0;
  double table_margin = 0.0;  // least distance of the footprint to the table edge
  bool on_table = false;
  double clearance = std::numeric_limits<double>::infinity();  // least gap to any obstacle
  std::string nearest;                                         // that obstacle ("" when none)
  bool clear = false;
  std::string support = "table";  // what it stands on: "table" or an id
  bool supported = false;
  double objective = 0.0;
};

// The terms that make one feasible pose more natural than another, and how hard the rules
// push in the optimiser. Residuals are in metres, so weights compare like for like.
struct PreferenceWeights {
  double yaw = 0.03;   // turning away from the current (or zero) yaw
  double home = 0.05;  // distance from where the object is (or the robot's side)
  double wedge = 1.0;  // obstacles closer than clearance + wedge_range
  double wedge_range = 0.03;
  double edge = 0.5;  // footprint closer than edge_range to the table edge
  double edge_range = 0.03;
  double violation = 30.0;     // required margins below cost_margin
  double cost_margin = 0.002;  // the residuals keep the answer this far inside every margin
};

struct ProblemOptions {
  double clearance = 0.01;
  PreferenceWeights weights;
  // For `inside`: the height of the layer to put the object on (the top of contents already in
  // the container, see Scene::RestingOn) instead of the inner bottom. Unset: the bottom.
  std::optional<double> inside_layer;
  // The least gap between contents of one container (fruits in a bowl may touch); everything
  // else keeps `clearance`.
  double contents_clearance = 0.0;
};

// The heights of the layers above the bottom of `container` that an object can go on: the tops
// of its contents (not `object` itself) below the rim, ascending, without repeats.
std::vector<double> InsideLayers(const scene::Scene& scene, const std::string& container,
                                 const std::string& object);

// A request that no pose can satisfy, known before searching ("013_apple is not a support").
struct StaticInfeasibility {
  std::string reason;
  std::vector<std::size_t> constraints;  // the constraints responsible
  bool off_table = false;                // where they ask for is past the table's edge
};

struct Obstacle {
  std::string id;
  scene::Polygon2 footprint;
  scene::Point2 centroid = scene::Point2::Zero();
  double radius = 0.0;
  bool referenced = false;  // a reference of some constraint: no "not wedged" preference
  double clearance = 0.01;  // the least gap allowed to it
};

class PlacementProblem {
 public:
  PlacementProblem(const scene::Scene& scene, const ConstraintSet& set,
                   ProblemOptions options = {});

  const std::optional<StaticInfeasibility>& infeasibility() const { return infeasibility_; }

  [[nodiscard]] Verification Verify(const Pose2& pose) const;
  // Sum of squared preference residuals: the naturalness of a pose (lower is better).
  double Objective(const Pose2& pose) const;
  // Objective plus the squared violation residuals of the required constraints and hard rules.
  double Penalized(const Pose2& pose) const;
  // The largest shortfall of any required margin or hard rule (0 where the pose is feasible).
  double Violation(const Pose2& pose) const;
  // Verify(pose).feasible, stopping at the first rule that fails (for exhaustive searches).
  // `near`, when given, must hold every obstacle within the object's radius + clearance of its
  // centroid (ObstaclesNear), so that a search can gather them once for several yaws.
  bool Holds(const Pose2& pose, const std::vector<int>* near = nullptr) const;
  // A lower bound of Objective over every pose whose footprint centroid lies within `radius` of
  // `centroid`, whatever the yaw: the centroid-only terms exactly (at radius 0), the gap terms
  // from the object's inner and outer radius. Lets a search visit regions best-first and stop
  // early.
  double CentroidLowerBound(const scene::Point2& centroid, double radius = 0.0) const;
  // The objective's yaw term alone (exact), to add to CentroidLowerBound for a given yaw.
  double YawCost(double yaw) const;
  // False only when no yaw can hold with the footprint centroid at `centroid`: tested with the
  // discs the footprint contains and is contained in.
  bool CentroidMayHold(const scene::Point2& centroid, const std::vector<int>* near = nullptr) const;
  // Appends the obstacles a footprint centred at `centroid` could touch, whatever its yaw.
  void ObstaclesAround(const scene::Point2& centroid, std::vector<int>* out) const;

  const scene::Object& object() const { return object_; }
  const scene::Scene& scene() const { return *scene_; }
  const ConstraintSet& request() const { return set_; }
  const std::vector<CompiledConstraint>& constraints() const { return compiled_; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  const ProblemOptions& options() const { return options_; }
  double z() const { return z_; }
  const std::string& support() const { return support_; }
  double preferred_yaw() const { return preferred_yaw_; }
  bool yaw_fixed() const { return yaw_fixed_; }
  // Yaw matters modulo this (π for boxes and ellipses, 2π in general).
  double yaw_period() const { return yaw_period_; }
  // Where the object's centroid can possibly be (a conservative box), and the same for its origin.
  const scene::Box2& centroid_box() const { return centroid_box_; }
  scene::Box2 OriginBox() const;
  scene::Point2 home() const { return home_; }
  // Origin position that puts the footprint centroid at `centroid` for a given yaw.
  scene::Point2 OriginFor(const scene::Point2& centroid, double yaw) const;
  // Relation-aware seeds: centroid positions where each constraint would be met naturally.
  std::vector<Pose2> Anchors() const;

  // Obstacles whose bounding circle comes within `reach` of the circle (center, radius).
  std::vector<int> ObstaclesNear(const scene::Point2& center, double reach) const;

  // All residuals at a pose, with clearance and wedge terms for the listed obstacles only.
  // Order: per constraint its margins then its preferences; table (violation, edge); per
  // obstacle (violation, wedge); yaw; home (2). The rules' residuals are zero where their
  // margin is at least `band` (default: weights.cost_margin) and grow from there.
  int ResidualCount(int active_obstacles) const;
  template <typename T>
  void Residuals(const T& x, const T& y, const T& yaw, const std::vector<int>& active, T* out,
                 double band = -1.0) const;

 private:
  void Compile();
  double SumOfSquares(const Pose2& pose, bool with_required_violations) const;
  scene::Point2 pose_centroid(const Pose2& pose) const;
  void CollectNear(const scene::Point2& center, double reach, std::vector<int>* out) const;

  const scene::Scene* scene_;
  ConstraintSet set_;
  ProblemOptions options_;
  scene::Object object_;
  std::optional<StaticInfeasibility> infeasibility_;
  std::vector<CompiledConstraint> compiled_;
  std::vector<Obstacle> obstacles_;
  double z_ = 0.0;
  double inradius_ = 0.0;  // of the object's footprint about its centroid
  std::string support_ = "table";
  int support_constraint_ = -1;  // index of the on_top_of / inside constraint, if any
  double preferred_yaw_ = 0.0;
  bool yaw_fixed_ = false;
  double yaw_period_ = 2.0 * 3.14159265358979323846;
  scene::Box2 centroid_box_;
  scene::Point2 home_ = scene::Point2::Zero();
  // Uniform grid over the obstacles' centroids.
  double cell_ = 0.1;
  scene::Point2 grid_origin_ = scene::Point2::Zero();
  int grid_nx_ = 0;
  int grid_ny_ = 0;
  double max_obstacle_radius_ = 0.0;
  std::vector<std::vector<int>> cells_;
};

// Whether the constraints hold for an object where it stands in the scene (goals over a final
// scene): each relation's predicate at the object's pose, and for on_top_of / inside that the
// object really rests on / in the reference. Throws scene::InputError when the object is not
// in the scene or a reference is unknown.
std::vector<ConstraintCheck> CheckInScene(const scene::Scene& scene, const ConstraintSet& set);
bool HoldsInScene(const scene::Scene& scene, const ConstraintSet& set);

template <typename T>
void PlacementProblem::Residuals(const T& x, const T& y, const T& yaw,
                                 const std::vector<int>& active, T* out, double band) const {
  using std::sin;
  const PreferenceWeights& w = options_.weights;
  const MovingT<T> moving =
      PlaceFootprint(object_.model->footprint, object_.model->centroid, x, y, yaw);
  auto hinge = [](const T& value) { return value > T(0) ? value : T(0); };
  // The rules' walls: zero where the margin is at least cost_margin, then a quadratic ramp that
  // tells the optimiser a wall is near before it is hit, then linear (C1 throughout).
  if (!(band > 0.0)) band = w.cost_margin;
  auto wall = [band](const T& margin) {
    const T v = band - margin;
    if (!(v > T(0))) return T(0);
    if (v < T(band)) return T(v * v / (2.0 * band));
    return T(v - 0.5 * band);
  };
  int k = 0;
  for (const CompiledConstraint& c : compiled_) {
    T margins[kMaxMargins];
    const int n = MarginCount(c.relation());
    RelationTerms(c, moving, margins, out + k + n);
    const double scale = c.source.required ? w.violation : c.sqrt_weight;
    for (int i = 0; i < n; ++i) out[k + i] = scale * wall(margins[i]);
    k += n + PreferenceCount(c.relation());
  }
  // Table: the footprint's worst vertex, found in double and evaluated in T.
  const Eigen::Vector2d half = 0.5 * scene_->table.size;
  int worst_vertex = 0;
  int worst_side = 0;
  double worst = std::numeric_limits<double>::infinity();
  for (int i = 0; i < moving.footprint.value.n; ++i) {
    const scene::Point2& p = moving.footprint.value.v[i];
    const double sides[4] = {half.x() - p.x(), p.x() + half.x(), half.y() - p.y(),
                             p.y() + half.y()};
    for (int side = 0; side < 4; ++side) {
      if (sides[side] < worst) {
        worst = sides[side];
        worst_vertex = i;
        worst_side = side;
      }
    }
  }
  const scene::Vec2T<T> vertex = moving.footprint.Vertex(worst_vertex);
  const T table = worst_side == 0   ? half.x() - vertex.x()
                  : worst_side == 1 ? vertex.x() + half.x()
                  : worst_side == 2 ? half.y() - vertex.y()
                                    : vertex.y() + half.y();
  out[k++] = w.violation * wall(table);
  out[k++] = w.edge * hinge(w.edge_range - table);
  // Obstacles: beyond the reach of both hinges the residuals are exactly zero.
  const double reach = options_.clearance + std::max(w.cost_margin, w.wedge_range);
  const scene::Point2 centroid(scene::internal::ValueOf(moving.centroid.x()),
                               scene::internal::ValueOf(moving.centroid.y()));
  for (int index : active) {
    const Obstacle& obstacle = obstacles_[index];
    if ((obstacle.centroid - centroid).norm() - obstacle.radius - object_.model->radius >= reach) {
      out[k++] = T(0);
      out[k++] = T(0);
      continue;
    }
    const T gap = scene::SignedDistanceT(moving.footprint, obstacle.footprint) - obstacle.clearance;
    out[k++] = w.violation * wall(gap);
    out[k++] = obstacle.referenced ? T(0) : T(w.wedge) * hinge(w.wedge_range - gap);
  }
  const T turn = yaw - preferred_yaw_;
  out[k++] = yaw_period_ < 4.0 ? T(w.yaw) * sin(turn) : T(2.0 * w.yaw) * sin(0.5 * turn);
  out[k++] = w.home * (moving.centroid.x() - home_.x());
  out[k++] = w.home * (moving.centroid.y() - home_.y());
}

}  // namespace placewise::constraints
