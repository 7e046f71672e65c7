#include <placewise/constraints/placement_problem.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <placewise/scene/error.h>
#include <placewise/scene/names.h>
#include <placewise/scene/shape.h>

namespace placewise::constraints {
namespace {

using scene::Box2;
using scene::Point2;
using scene::Polygon2;

constexpr double kPi = std::numbers::pi;

Point2 RobotAxis(Relation relation) {
  switch (relation) {
    case Relation::kLeftOf:
      return {0.0, 1.0};
    case Relation::kRightOf:
      return {0.0, -1.0};
    case Relation::kInFrontOf:
      return {-1.0, 0.0};
    case Relation::kBehind:
      return {1.0, 0.0};
    default:
      return {0.0, 0.0};
  }
}

Point2 Rotated(const Point2& v, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// The part of the table a region names, in the robot frame (a third of the table's extent).
Box2 RegionBox(Region region, Frame frame, const Eigen::Vector2d& table) {
  const Point2 half = 0.5 * table;
  Box2 box;
  box.min = -half;
  box.max = half;
  Region r = region;
  if (frame == Frame::kUser) {  // across the table, left and right, front and back swap
    switch (region) {
      case Region::kLeftSide:
        r = Region::kRightSide;
        break;
      case Region::kRightSide:
        r = Region::kLeftSide;
        break;
      case Region::kFrontSide:
        r = Region::kBackSide;
        break;
      case Region::kBackSide:
        r = Region::kFrontSide;
        break;
      default:
        break;
    }
  }
  switch (r) {
    case Region::kCenter:
      box.min = -half / 3.0;
      box.max = half / 3.0;
      break;
    case Region::kLeftSide:
      box.min.y() = half.y() / 3.0;
      break;
    case Region::kRightSide:
      box.max.y() = -half.y() / 3.0;
      break;
    case Region::kFrontSide:
      box.max.x() = -half.x() / 3.0;
      break;
    case Region::kBackSide:
      box.min.x() = half.x() / 3.0;
      break;
    case Region::kAnywhere:
      break;
  }
  return box;
}

bool VerticalOverlap(double a_low, double a_high, double b_low, double b_high) {
  return a_low < b_high - scene::kHeightTolerance && b_low < a_high - scene::kHeightTolerance;
}

std::string Display(const scene::Object& object) {
  return object.is_custom() ? object.id : "the " + object.name + " (" + object.id + ")";
}

// False only when no yaw can hold `c` with the footprint's centroid at `centroid`: tested with
// the discs the footprint contains (radius `inner`) and is contained in (`outer`).
bool MayHoldAt(const CompiledConstraint& c, const Point2& centroid, double inner, double outer) {
  const Limits& l = c.limits;
  switch (c.relation()) {
    case Relation::kLeftOf:
    case Relation::kRightOf:
    case Relation::kInFrontOf:
    case Relation::kBehind: {
      const Point2 offset = centroid - c.centroid;
      const double along = offset.dot(c.axis);
      const double across = offset.x() * c.axis.y() - offset.y() * c.axis.x();
      if (along * std::sin(l.max_angle) - std::abs(across) * std::cos(l.max_angle) < 0.0)
        return false;
      const double d = scene::PointSignedDistance(c.footprint, centroid);
      return !(d - inner < l.min_gap || d - outer > l.max_gap);
    }
    case Relation::kNextTo:
    case Relation::kNear: {
      const double d = scene::PointSignedDistance(c.footprint, centroid);
      return !(d - inner < l.min_gap || d - outer > l.max_gap);
    }
    case Relation::kFarFrom:
      return scene::PointSignedDistance(c.footprint, centroid) - inner >= l.min_gap;
    case Relation::kBetween: {
      const SegmentCoordinates<double> s = OnSegment(c, centroid);
      if (s.along < l.t_min * s.length || s.along > l.t_max * s.length) return false;
      return std::abs(s.off) <= l.max_offset;
    }
    case Relation::kOnTopOf:
      return -scene::PointSignedDistance(c.area, centroid) >= c.inset;
    case Relation::kInside:
      return -scene::PointSignedDistance(c.area, centroid) >= 0.0 && c.fit_margin >= 0.0;
    case Relation::kInRegion:
      return -scene::PointSignedDistance(c.area, centroid) >= 0.0;
    case Relation::kAt:
      return (centroid - c.target).norm() <= l.tolerance;
  }
  return true;
}

}  // namespace

int MarginCount(Relation relation) {
  switch (relation) {
    case Relation::kLeftOf:
    case Relation::kRightOf:
    case Relation::kInFrontOf:
    case Relation::kBehind:
      return 3;
    case Relation::kNextTo:
    case Relation::kNear:
    case Relation::kInside:
      return 2;
    case Relation::kFarFrom:
    case Relation::kOnTopOf:
    case Relation::kInRegion:
    case Relation::kAt:
      return 1;
    case Relation::kBetween:
      return 5;
  }
  return 0;
}

int PreferenceCount(Relation relation) {
  switch (relation) {
    case Relation::kNextTo:
    case Relation::kNear:
    case Relation::kFarFrom:
      return 1;
    default:
      return 2;
  }
}

PlacementProblem::PlacementProblem(const scene::Scene& scene, const ConstraintSet& set,
                                   ProblemOptions options)
    : scene_(&scene), set_(set), options_(options) {
  if (const scene::Object* in_scene = scene.Find(set.object)) {
    object_ = *in_scene;
  } else if (scene.held && scene.held->id == set.object) {
    object_ = *scene.held;
  } else if (scene::Catalog::Builtin().Find(set.object)) {
    object_ = scene.NewObject(set.object, set.object);
  } else {
    std::vector<std::string> names = scene.ids();
    if (scene.held) names.push_back(scene.held->id);
    const auto classes = scene::Catalog::Builtin().class_ids();
    names.insert(names.end(), classes.begin(), classes.end());
    throw scene::InputError("object", "unknown object '" + set.object +
                                          "': not in the scene, not held, and not a catalog class" +
                                          scene::DidYouMean(set.object, names));
  }
  ValidateConstraintSet(set_, scene);
  Compile();
}

void PlacementProblem::Compile() {
  const scene::Scene& scene = *scene_;
  const bool in_scene = scene.Find(object_.id) != nullptr;
  auto fail = [&](std::string reason, std::vector<std::size_t> which) {
    if (!infeasibility_) infeasibility_ = StaticInfeasibility{std::move(reason), std::move(which)};
  };
  if (in_scene) {
    const std::vector<std::string> above = scene.ObjectsOn(object_.id);
    if (!above.empty()) {
      fail("cannot move " + object_.id + ": " + scene::JoinList(above) +
               (above.size() == 1 ? " rests" : " rest") + " on it",
           {});
    }
  }

  // Height: from the one support or container the constraints name.
  for (std::size_t i = 0; i < set_.constraints.size(); ++i) {
    const Constraint& c = set_.constraints[i];
    if (!SetsHeight(c)) continue;
    const scene::Object& reference = *scene.Find(c.reference.front());
    if (support_constraint_ >= 0) {
      const Constraint& first = set_.constraints[support_constraint_];
      if (first.reference.front() != reference.id || first.relation != c.relation) {
        fail(object_.id + " cannot be both " + Describe(first) + " and " + Describe(c),
             {static_cast<std::size_t>(support_constraint_), i});
      }
      continue;
    }
    support_constraint_ = static_cast<int>(i);
    support_ = reference.id;
    if (c.relation == Relation::kOnTopOf) {
      if (!reference.is_support()) {
        fail(reference.id + " is not a support: it has no flat top to stand " + object_.id + " on",
             {i});
      }
      z_ = reference.top();
    } else {
      if (!reference.is_container()) {
        fail(reference.id + " is not a container: nothing can go inside it", {i});
      } else {
        const double opening = scene::MinWidth(reference.Opening());
        const double needed = scene::MinWidth(object_.model->footprint);
        if (needed > opening + 0.001) {
          fail(Display(reference) + " is too small for " + object_.id + ": its opening is " +
                   scene::FormatMetres(opening) + " wide, " + object_.id + " needs " +
                   scene::FormatMetres(needed),
               {i});
        }
      }
      z_ = reference.InnerBottom();
      if (options_.inside_layer) z_ = std::max(z_, *options_.inside_layer);
    }
  }

  // Obstacles: everything that shares the object's height band, but the object and its support.
  std::vector<bool> referenced(scene.objects.size(), false);
  for (const Constraint& c : set_.constraints) {
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      if (std::find(c.reference.begin(), c.reference.end(), scene.objects[i].id) !=
          c.reference.end()) {
        referenced[i] = true;
      }
    }
  }
  const double top = z_ + object_.height();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const scene::Object& other = scene.objects[i];
    if (other.id == object_.id || other.id == support_) continue;
    if (!VerticalOverlap(z_, top, other.position.z(), other.top())) continue;
    Obstacle obstacle;
    obstacle.id = other.id;
    obstacle.footprint = other.Footprint();
    obstacle.centroid = scene::Centroid(obstacle.footprint);
    obstacle.radius = scene::RadiusAbout(obstacle.footprint, obstacle.centroid);
    obstacle.referenced = referenced[i];
    obstacle.clearance = options_.clearance;
    if (support_constraint_ >= 0 &&
        set_.constraints[support_constraint_].relation == Relation::kInside) {
      const scene::Resting resting = scene.RestingOn(other);
      if (resting.kind == scene::Resting::Kind::kInside && resting.id == support_) {
        obstacle.clearance = std::min(options_.clearance, options_.contents_clearance);
      }
    }
    max_obstacle_radius_ = std::max(max_obstacle_radius_, obstacle.radius);
    obstacles_.push_back(std::move(obstacle));
  }
  // Keepouts (the robot's base) reach from the table up past anything on it.
  for (const scene::Keepout& keepout : scene.keepouts) {
    Obstacle obstacle;
    obstacle.id = keepout.name;
    obstacle.footprint = keepout.footprint;
    obstacle.centroid = scene::Centroid(obstacle.footprint);
    obstacle.radius = scene::RadiusAbout(obstacle.footprint, obstacle.centroid);
    obstacle.clearance = options_.clearance;
    max_obstacle_radius_ = std::max(max_obstacle_radius_, obstacle.radius);
    obstacles_.push_back(std::move(obstacle));
  }

  // Constraints as geometry.
  const double radius = object_.model->radius;
  const double inradius =
      std::max(0.0, -scene::PointSignedDistance(object_.model->footprint, object_.model->centroid));
  inradius_ = inradius;
  const Point2 half = 0.5 * scene.table.size;
  centroid_box_.min = -half + Point2::Constant(inradius);
  centroid_box_.max = half - Point2::Constant(inradius);
  const Box2 table_box = centroid_box_;
  for (std::size_t i = 0; i < set_.constraints.size(); ++i) {
    const Constraint& source = set_.constraints[i];
    CompiledConstraint k;
    k.source = source;
    k.index = i;
    k.limits = LimitsOf(source);
    k.sqrt_weight = std::sqrt(source.weight);
    if (source.relation == Relation::kBetween) {
      const scene::Object& b = *scene.Find(source.reference[0]);
      const scene::Object& c = *scene.Find(source.reference[1]);
      k.footprint_b = b.Footprint();
      k.footprint_c = c.Footprint();
      k.b = scene::Centroid(k.footprint_b);
      k.c = scene::Centroid(k.footprint_c);
      if ((k.c - k.b).norm() < 1e-6 && !source.negated)
        fail(b.id + " and " + c.id + " are at the same place: nothing is between them", {i});
      std::vector<Point2> both(k.footprint_b.begin(), k.footprint_b.end());
      both.insert(both.end(), k.footprint_c.begin(), k.footprint_c.end());
      k.footprint = scene::ConvexHull2(both);
      k.centroid = 0.5 * (k.b + k.c);
    } else if (!source.reference.empty()) {
      std::vector<Point2> points;
      for (const std::string& id : source.reference) {
        const Polygon2 footprint = scene.Find(id)->Footprint();
        points.insert(points.end(), footprint.begin(), footprint.end());
      }
      k.footprint = source.reference.size() == 1 ? scene.Find(source.reference.front())->Footprint()
                                                 : scene::ConvexHull2(points);
      k.footprint = scene::Simplified(k.footprint, scene::kMaxPolygonVertices);
      k.centroid = scene::Centroid(k.footprint);
    }
    if (IsDirectional(source.relation)) {
      Point2 axis = RobotAxis(source.relation);
      if (source.frame == Frame::kUser) axis = -axis;
      if (source.frame == Frame::kObject)
        axis = Rotated(axis, scene.Find(source.reference.front())->yaw);
      k.axis = axis;
    }
    Box2 box;  // where the centroid can be for this constraint to hold
    box.min = -half;
    box.max = half;
    switch (source.relation) {
      case Relation::kLeftOf:
      case Relation::kRightOf:
      case Relation::kInFrontOf:
      case Relation::kBehind:
        box = scene::BoundingBox(k.footprint).Expanded(k.limits.max_gap + radius);
        if (std::abs(k.axis.x()) < 1e-12 || std::abs(k.axis.y()) < 1e-12) {
          if (k.axis.x() > 0.5) box.min.x() = std::max(box.min.x(), k.centroid.x());
          if (k.axis.x() < -0.5) box.max.x() = std::min(box.max.x(), k.centroid.x());
          if (k.axis.y() > 0.5) box.min.y() = std::max(box.min.y(), k.centroid.y());
          if (k.axis.y() < -0.5) box.max.y() = std::min(box.max.y(), k.centroid.y());
        }
        break;
      case Relation::kNextTo:
      case Relation::kNear:
        box = scene::BoundingBox(k.footprint).Expanded(k.limits.max_gap + radius);
        break;
      case Relation::kFarFrom:
        break;
      case Relation::kOnTopOf: {
        const scene::Object& support = *scene.Find(source.reference.front());
        k.area = support.Footprint();
        k.inset = support.support_inset.value_or(0.0);
        k.target = scene::Centroid(k.area);
        k.has_target = true;
        box = scene::BoundingBox(k.area).Expanded(-k.inset);
        break;
      }
      case Relation::kInside: {
        const scene::Object& container = *scene.Find(source.reference.front());
        if (container.is_container()) {
          k.area = container.Opening();
          k.target = scene::Centroid(k.area);
          k.has_target = true;
          k.fit_margin = scene::MinWidth(k.area) - scene::MinWidth(object_.model->footprint);
          box = scene::BoundingBox(k.area);
        } else {
          k.area = container.Footprint();
          k.fit_margin = -1.0;
        }
        break;
      }
      case Relation::kBetween: {
        Box2 segment;
        segment.Extend(k.b + k.limits.t_min * (k.c - k.b));
        segment.Extend(k.b + k.limits.t_max * (k.c - k.b));
        box = segment.Expanded(k.limits.max_offset);
        break;
      }
      case Relation::kInRegion: {
        box = RegionBox(source.region, source.frame, scene.table.size);
        k.area = scene::RectanglePolygon(box.min, box.max);
        k.has_target = source.region != Region::kAnywhere;
        k.target = box.center();
        break;
      }
      case Relation::kAt:
        k.target = source.point;
        k.has_target = true;
        box.min = source.point - Point2::Constant(k.limits.tolerance);
        box.max = source.point + Point2::Constant(k.limits.tolerance);
        break;
    }
    // A negated constraint may hold anywhere its relation does not: no bound on the centroid.
    if (source.required && !source.negated) {
      // A distance asked for may reach past the table's edge ("30 cm to the left of the plate"
      // on a narrow table): no centroid on the table could hold it, whatever else stands there.
      bool reachable = !box.Intersection(table_box).empty();
      if (reachable && source.thresholds.min_gap && *source.thresholds.min_gap > 0.0) {
        reachable = false;
        const Box2 area = box.Intersection(table_box);
        constexpr double kStep = 0.01;
        for (double x = area.min.x(); x <= area.max.x() + 1e-9 && !reachable; x += kStep) {
          for (double y = area.min.y(); y <= area.max.y() + 1e-9 && !reachable; y += kStep)
            reachable = MayHoldAt(k, Point2(x, y), inradius, radius);
        }
      }
      if (!reachable) {
        // Past the table's edge: say how big the table is along the way it would have to go.
        std::string extent = scene::FormatMetres(scene.table.size.x()) + " × " +
                             scene::FormatMetres(scene.table.size.y());
        if (IsDirectional(source.relation)) {
          extent = std::abs(k.axis.y()) > std::abs(k.axis.x())
                       ? scene::FormatMetres(scene.table.size.y()) + " wide"
                       : scene::FormatMetres(scene.table.size.x()) + " long";
        }
        const bool first = !infeasibility_;
        fail("no place " + Describe(source) + " is on the table: that is past its edge (the table is " +
                 extent + ")",
             {i});
        if (first) infeasibility_->off_table = true;
      }
      centroid_box_ = centroid_box_.Intersection(box);
    }
    compiled_.push_back(std::move(k));
  }
  if (!infeasibility_ && centroid_box_.empty()) {
    std::vector<std::size_t> which;
    std::vector<std::string> descriptions;
    for (std::size_t i = 0; i < set_.constraints.size(); ++i) {
      if (!set_.constraints[i].required) continue;
      which.push_back(i);
      descriptions.push_back(std::string(RelationName(set_.constraints[i].relation)) + " " +
                             (set_.constraints[i].relation == Relation::kInRegion
                                  ? RegionName(set_.constraints[i].region)
                                  : ReferenceText(set_.constraints[i])));
    }
    fail(
        "the constraints exclude each other: " + scene::JoinList(descriptions) + " cannot all hold",
        which);
  }
  if (!infeasibility_ && scene::MinWidth(object_.model->footprint) >
                             std::min(scene.table.size.x(), scene.table.size.y())) {
    fail(object_.id + " is larger than the table", {});
  }

  // Yaw and the natural position.
  preferred_yaw_ = in_scene || (scene.held && scene.held->id == object_.id) ? object_.yaw : 0.0;
  if (set_.yaw) preferred_yaw_ = *set_.yaw;
  yaw_fixed_ = set_.yaw.has_value() || object_.model->rotation_invariant;
  yaw_period_ = object_.model->half_turn_symmetric ? kPi : 2.0 * kPi;
  home_ = in_scene ? object_.FootprintCentroid() : Point2(-0.25 * scene.table.size.x(), 0.0);

  // Obstacle grid.
  cell_ = std::max(0.05, 2.0 * max_obstacle_radius_);
  grid_origin_ = -half - Point2::Constant(cell_);
  grid_nx_ = static_cast<int>(std::ceil((scene.table.size.x() + 2 * cell_) / cell_)) + 1;
  grid_ny_ = static_cast<int>(std::ceil((scene.table.size.y() + 2 * cell_) / cell_)) + 1;
  cells_.assign(static_cast<std::size_t>(grid_nx_) * grid_ny_, {});
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const Point2 cell = (obstacles_[i].centroid - grid_origin_) / cell_;
    const int cx = std::clamp(static_cast<int>(cell.x()), 0, grid_nx_ - 1);
    const int cy = std::clamp(static_cast<int>(cell.y()), 0, grid_ny_ - 1);
    cells_[static_cast<std::size_t>(cy) * grid_nx_ + cx].push_back(static_cast<int>(i));
  }
}

void PlacementProblem::CollectNear(const Point2& center, double reach,
                                   std::vector<int>* out) const {
  const double r = reach + max_obstacle_radius_;
  const int x0 = std::clamp(
      static_cast<int>(std::floor((center.x() - r - grid_origin_.x()) / cell_)), 0, grid_nx_ - 1);
  const int x1 = std::clamp(
      static_cast<int>(std::floor((center.x() + r - grid_origin_.x()) / cell_)), 0, grid_nx_ - 1);
  const int y0 = std::clamp(
      static_cast<int>(std::floor((center.y() - r - grid_origin_.y()) / cell_)), 0, grid_ny_ - 1);
  const int y1 = std::clamp(
      static_cast<int>(std::floor((center.y() + r - grid_origin_.y()) / cell_)), 0, grid_ny_ - 1);
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      for (int index : cells_[static_cast<std::size_t>(cy) * grid_nx_ + cx]) {
        const Obstacle& obstacle = obstacles_[index];
        if ((obstacle.centroid - center).norm() - obstacle.radius <= reach) out->push_back(index);
      }
    }
  }
}

std::vector<int> PlacementProblem::ObstaclesNear(const Point2& center, double reach) const {
  std::vector<int> out;
  CollectNear(center, reach, &out);
  return out;
}

int PlacementProblem::ResidualCount(int active_obstacles) const {
  int count = 0;
  for (const CompiledConstraint& c : compiled_)
    count += MarginCount(c.relation()) + PreferenceCount(c.relation());
  return count + 2 + 2 * active_obstacles + 3;
}

Point2 PlacementProblem::pose_centroid(const Pose2& pose) const {
  return Point2(pose.x, pose.y) + Rotated(object_.model->centroid, pose.yaw);
}

Point2 PlacementProblem::OriginFor(const Point2& centroid, double yaw) const {
  return centroid - Rotated(object_.model->centroid, yaw);
}

Box2 PlacementProblem::OriginBox() const {
  return centroid_box_.Expanded(object_.model->centroid.norm());
}

double PlacementProblem::SumOfSquares(const Pose2& pose, bool with_required_violations) const {
  const Point2 centroid = pose_centroid(pose);
  const double reach = object_.model->radius + options_.clearance + options_.weights.wedge_range;
  // Scratch buffers: the searches call this thousands of times per solve.
  thread_local std::vector<int> active;
  thread_local std::vector<double> residuals;
  active.clear();
  CollectNear(centroid, reach, &active);
  residuals.resize(ResidualCount(static_cast<int>(active.size())));
  Residuals(pose.x, pose.y, pose.yaw, active, residuals.data());
  double sum = 0.0;
  int k = 0;
  auto add = [&](bool counted) {
    if (counted) sum += residuals[k] * residuals[k];
    ++k;
  };
  for (const CompiledConstraint& c : compiled_) {
    for (int i = 0; i < MarginCount(c.relation()); ++i)
      add(with_required_violations || !c.source.required);
    for (int i = 0; i < PreferenceCount(c.relation()); ++i) add(true);
  }
  add(with_required_violations);  // table
  add(true);                      // table edge preference
  for (std::size_t i = 0; i < active.size(); ++i) {
    add(with_required_violations);  // clearance
    add(true);                      // not wedged
  }
  while (k < static_cast<int>(residuals.size())) add(true);  // yaw, home
  return sum;
}

double PlacementProblem::Objective(const Pose2& pose) const { return SumOfSquares(pose, false); }

double PlacementProblem::Penalized(const Pose2& pose) const { return SumOfSquares(pose, true); }

double PlacementProblem::Violation(const Pose2& pose) const {
  const MovingT<double> moving =
      PlaceFootprint(object_.model->footprint, object_.model->centroid, pose.x, pose.y, pose.yaw);
  double worst = 0.0;
  for (const CompiledConstraint& c : compiled_) {
    if (!c.source.required) continue;
    double margins[kMaxMargins];
    const int n = RelationMargins(c, moving, margins);
    for (int i = 0; i < n; ++i) worst = std::max(worst, -margins[i]);
  }
  Polygon2 footprint(moving.footprint.value.v.begin(),
                     moving.footprint.value.v.begin() + moving.footprint.value.n);
  worst = std::max(worst, -scene_->table.InsideMargin(footprint));
  const double reach = object_.model->radius + options_.clearance;
  for (int index : ObstaclesNear(moving.centroid, reach)) {
    const double gap = scene::SignedDistanceT(moving.footprint, obstacles_[index].footprint);
    worst = std::max(worst, obstacles_[index].clearance - gap);
  }
  return worst;
}

double PlacementProblem::CentroidLowerBound(const Point2& centroid, double radius) const {
  const double outer = object_.model->radius;
  const double inner = inradius_;
  // The distance from the interval [low, high] to `value`.
  auto outside = [](double value, double low, double high) {
    return value < low ? low - value : std::max(0.0, value - high);
  };
  // Each term is weight × |f| with f 1-Lipschitz in the centroid, so over a disc of `radius`
  // around it the term is at least weight × (|f| − radius).
  double bound = 0.0;
  auto add = [&](double weight, double magnitude) {
    const double least = weight * std::max(0.0, std::abs(magnitude) - radius);
    bound += least * least;
  };
  for (const CompiledConstraint& c : compiled_) {
    if (c.source.negated) continue;  // it prefers nothing
    const double w = c.sqrt_weight;
    const Limits& l = c.limits;
    switch (c.relation()) {
      case Relation::kLeftOf:
      case Relation::kRightOf:
      case Relation::kInFrontOf:
      case Relation::kBehind: {
        const double d = scene::PointSignedDistance(c.footprint, centroid);
        const Point2 offset = centroid - c.centroid;
        add(w, outside(l.gap, d - outer, d - inner));
        add(w, offset.x() * c.axis.y() - offset.y() * c.axis.x());
        break;
      }
      case Relation::kNextTo:
      case Relation::kNear:
        add(w, outside(l.gap, scene::PointSignedDistance(c.footprint, centroid) - outer,
                       scene::PointSignedDistance(c.footprint, centroid) - inner));
        break;
      case Relation::kFarFrom:
        add(w, std::max(0.0, l.gap - (scene::PointSignedDistance(c.footprint, centroid) - inner)));
        break;
      case Relation::kBetween: {
        const SegmentCoordinates<double> s = OnSegment(c, centroid);
        add(w, s.along - 0.5 * s.length);
        add(w, s.off);
        break;
      }
      case Relation::kOnTopOf:
      case Relation::kInside:
      case Relation::kInRegion:
        if (c.has_target)
          add(c.relation() == Relation::kInRegion ? 0.5 * w : w, (centroid - c.target).norm());
        break;
      case Relation::kAt:
        add(w, (centroid - c.target).norm());
        break;
    }
  }
  // The footprint reaches at least `inner` beyond its centroid towards the nearest table edge.
  const Point2 half = 0.5 * scene_->table.size;
  const double edge = std::min({half.x() - centroid.x(), centroid.x() + half.x(),
                                half.y() - centroid.y(), centroid.y() + half.y()}) -
                      inner;
  add(options_.weights.edge, std::max(0.0, options_.weights.edge_range - edge));
  add(options_.weights.home, (centroid - home_).norm());
  return bound;
}

void PlacementProblem::ObstaclesAround(const Point2& centroid, std::vector<int>* out) const {
  CollectNear(centroid, object_.model->radius + options_.clearance, out);
}

double PlacementProblem::YawCost(double yaw) const {
  const double w = options_.weights.yaw;
  const double turn = yaw - preferred_yaw_;
  const double r = yaw_period_ < 4.0 ? w * std::sin(turn) : 2.0 * w * std::sin(0.5 * turn);
  return r * r;
}

bool PlacementProblem::CentroidMayHold(const Point2& centroid, const std::vector<int>* near) const {
  if (infeasibility_) return false;
  const double outer = object_.model->radius;
  const double inner = inradius_;
  const Point2 half = 0.5 * scene_->table.size;
  if (std::min({half.x() - centroid.x(), centroid.x() + half.x(), half.y() - centroid.y(),
                centroid.y() + half.y()}) < inner) {
    return false;
  }
  for (const CompiledConstraint& c : compiled_) {
    // A negated constraint is checked by the exact predicate only (conservatively here).
    if (!c.source.required || c.source.negated) continue;
    if (!MayHoldAt(c, centroid, inner, outer)) return false;
  }
  thread_local std::vector<int> gathered;
  if (!near) {
    gathered.clear();
    ObstaclesAround(centroid, &gathered);
  }
  for (int index : near ? *near : gathered) {
    if (scene::PointSignedDistance(obstacles_[index].footprint, centroid) <
        inner + obstacles_[index].clearance)
      return false;
  }
  return true;
}

bool PlacementProblem::Holds(const Pose2& pose, const std::vector<int>* near) const {
  if (infeasibility_) return false;
  const MovingT<double> moving =
      PlaceFootprint(object_.model->footprint, object_.model->centroid, pose.x, pose.y, pose.yaw);
  for (const CompiledConstraint& c : compiled_) {
    if (!c.source.required) continue;
    double margins[kMaxMargins];
    const int n = RelationMargins(c, moving, margins);
    for (int i = 0; i < n; ++i) {
      if (margins[i] < 0.0) return false;
    }
  }
  const Polygon2 footprint(moving.footprint.value.v.begin(),
                           moving.footprint.value.v.begin() + moving.footprint.value.n);
  if (scene_->table.InsideMargin(footprint) < 0.0) return false;
  thread_local std::vector<int> gathered;
  if (!near) {
    gathered.clear();
    ObstaclesAround(moving.centroid, &gathered);
  }
  for (int index : near ? *near : gathered) {
    if (scene::SignedDistanceT(moving.footprint, obstacles_[index].footprint) <
        obstacles_[index].clearance)
      return false;
  }
  return true;
}

Verification PlacementProblem::Verify(const Pose2& pose) const {
  Verification v;
  const MovingT<double> moving =
      PlaceFootprint(object_.model->footprint, object_.model->centroid, pose.x, pose.y, pose.yaw);
  bool constraints_hold = true;
  for (const CompiledConstraint& c : compiled_) {
    double margins[kMaxMargins];
    const int n = RelationMargins(c, moving, margins);
    ConstraintCheck check;
    check.constraint = c.source;
    check.margin = *std::min_element(margins, margins + n);
    check.holds = check.margin >= 0.0;
    check.description = Describe(c.source);
    if (c.relation() == Relation::kBetween) {
      check.gap = std::min(scene::SignedDistanceT(moving.footprint, c.footprint_b),
                           scene::SignedDistanceT(moving.footprint, c.footprint_c));
    } else if (!c.source.reference.empty()) {
      check.gap = scene::SignedDistanceT(moving.footprint, c.footprint);
    }
    if (c.source.required && !check.holds) constraints_hold = false;
    v.constraints.push_back(std::move(check));
  }
  v.z = z_;
  const Polygon2 footprint(moving.footprint.value.v.begin(),
                           moving.footprint.value.v.begin() + moving.footprint.value.n);
  v.table_margin = scene_->table.InsideMargin(footprint);
  v.on_table = v.table_margin >= 0.0;
  // Exact least gap: visit obstacles by their circle bound until none can be nearer.
  std::vector<std::pair<double, int>> bounds;
  bounds.reserve(obstacles_.size());
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const double bound = (obstacles_[i].centroid - moving.centroid).norm() - obstacles_[i].radius -
                         object_.model->radius;
    bounds.emplace_back(bound, static_cast<int>(i));
  }
  std::sort(bounds.begin(), bounds.end());
  v.clear = true;
  for (const auto& [bound, index] : bounds) {
    // No obstacle further out can be nearer, or closer than the clearance it needs.
    if (bound >= v.clearance && bound >= options_.clearance) break;
    const double gap = scene::SignedDistanceT(moving.footprint, obstacles_[index].footprint);
    if (gap < v.clearance) {
      v.clearance = gap;
      v.nearest = obstacles_[index].id;
    }
    if (gap < obstacles_[index].clearance) v.clear = false;
  }
  v.support = support_;
  if (support_constraint_ >= 0) {
    v.supported = v.constraints[support_constraint_].holds;
  } else {
    v.supported = v.on_table;
  }
  v.feasible = !infeasibility_ && constraints_hold && v.on_table && v.clear && v.supported;
  v.objective = Objective(pose);
  return v;
}

std::vector<Pose2> PlacementProblem::Anchors() const {
  std::vector<Pose2> out;
  const Polygon2& local = object_.model->footprint;
  const Point2& local_centroid = object_.model->centroid;
  // The object's extent from its centroid towards `direction`, at a yaw.
  auto extent = [&](const Point2& direction, double yaw) {
    return scene::Support(local, Rotated(direction, -yaw)) -
           Rotated(direction, -yaw).dot(local_centroid);
  };
  std::vector<double> yaws = {preferred_yaw_};
  if (!yaw_fixed_) yaws.push_back(preferred_yaw_ + 0.5 * kPi);
  auto add = [&](const Point2& centroid, double yaw) {
    const Point2 origin = OriginFor(centroid, yaw);
    out.push_back({origin.x(), origin.y(), yaw});
  };
  for (const CompiledConstraint& c : compiled_) {
    if (c.source.negated) continue;  // no natural place of its own
    const Limits& l = c.limits;
    switch (c.relation()) {
      case Relation::kAt:
        for (double yaw : yaws) add(c.target, yaw);
        break;
      case Relation::kLeftOf:
      case Relation::kRightOf:
      case Relation::kInFrontOf:
      case Relation::kBehind:
        for (double yaw : yaws) {
          const double reach =
              scene::Support(c.footprint, c.axis) - c.axis.dot(c.centroid) + extent(-c.axis, yaw);
          add(c.centroid + c.axis * (reach + l.gap), yaw);
        }
        break;
      case Relation::kNextTo:
      case Relation::kNear:
      case Relation::kFarFrom: {
        // Around the reference, and where the way from it to the home point crosses the
        // preferred gap.
        std::vector<Point2> directions;
        for (int d = 0; d < 8; ++d)
          directions.emplace_back(std::cos(d * kPi / 4), std::sin(d * kPi / 4));
        if ((home_ - c.centroid).norm() > 1e-6)
          directions.push_back((home_ - c.centroid).normalized());
        for (const Point2& direction : directions) {
          for (double yaw : yaws) {
            const double reach = scene::Support(c.footprint, direction) -
                                 direction.dot(c.centroid) + extent(-direction, yaw);
            add(c.centroid + direction * (reach + l.gap), yaw);
          }
        }
        break;
      }
      case Relation::kBetween:
        for (double yaw : yaws) {
          add(0.5 * (c.b + c.c), yaw);
          const Point2 u = (c.c - c.b).normalized();
          add(0.5 * (c.b + c.c) + Point2(-u.y(), u.x()) * 0.5 * l.max_offset, yaw);
          add(0.5 * (c.b + c.c) - Point2(-u.y(), u.x()) * 0.5 * l.max_offset, yaw);
        }
        break;
      case Relation::kOnTopOf:
      case Relation::kInside:
      case Relation::kInRegion: {
        const Point2 center =
            c.has_target ? c.target : (c.area.empty() ? Point2::Zero() : scene::Centroid(c.area));
        // The point of the area nearest to home, a little inside it.
        const scene::Box2 box = scene::BoundingBox(c.area);
        const Point2 near_home = home_.cwiseMax(box.min + Point2::Constant(0.02))
                                     .cwiseMin(box.max - Point2::Constant(0.02));
        for (double yaw : yaws) {
          add(center, yaw);
          if (!box.empty() && (near_home - center).norm() > 0.01) add(near_home, yaw);
        }
        break;
      }
    }
  }
  // Where the object is, or the robot's side of the table for a new one: the tie-breaker of
  // every objective.
  for (double yaw : yaws) add(home_, yaw);
  return out;
}

std::vector<double> InsideLayers(const scene::Scene& scene, const std::string& container,
                                 const std::string& object) {
  std::vector<double> layers;
  const scene::Object* box = scene.Find(container);
  if (!box || !box->is_container()) return layers;
  for (const scene::Object& content : scene.objects) {
    if (content.id == object || content.id == container) continue;
    const scene::Resting r = scene.RestingOn(content);
    if (r.kind != scene::Resting::Kind::kInside || r.id != container) continue;
    if (content.top() < box->top() - scene::kHeightTolerance) layers.push_back(content.top());
  }
  std::sort(layers.begin(), layers.end());
  std::vector<double> unique;
  for (double h : layers) {
    if (unique.empty() || h > unique.back() + scene::kHeightTolerance) unique.push_back(h);
  }
  return unique;
}

std::vector<ConstraintCheck> CheckInScene(const scene::Scene& scene, const ConstraintSet& set) {
  const scene::Object* object = scene.Find(set.object);
  if (!object) {
    throw scene::InputError("object", "'" + set.object + "' is not on the table");
  }
  ConstraintSet planar = set;
  planar.yaw.reset();
  const PlacementProblem problem(scene, planar);
  std::vector<ConstraintCheck> checks =
      problem.Verify({object->position.x(), object->position.y(), object->yaw}).constraints;
  const scene::Resting resting = scene.RestingOn(*object);
  for (ConstraintCheck& check : checks) {
    const Relation relation = check.constraint.relation;
    if (!SetsHeight(check.constraint)) continue;
    const scene::Resting::Kind wanted = relation == Relation::kOnTopOf
                                            ? scene::Resting::Kind::kOnTop
                                            : scene::Resting::Kind::kInside;
    if (resting.kind != wanted || resting.id != check.constraint.reference.front()) {
      check.holds = false;
      check.margin = std::min(check.margin, -std::abs(object->position.z() - problem.z()));
    }
  }
  return checks;
}

bool HoldsInScene(const scene::Scene& scene, const ConstraintSet& set) {
  for (const ConstraintCheck& check : CheckInScene(scene, set)) {
    if (check.constraint.required && !check.holds) return false;
  }
  return true;
}

}  // namespace placewise::constraints
