// Each relation written once, as a template over the scalar type: `RelationTerms` gives the
// predicate's sub-conditions (each a signed margin in metres, ≥ 0 where it holds) and the
// preference residuals (zero where a person would put the object). With
// T = double they are the exact predicates; with T = ceres::Jet they are differentiated by
// Ceres.
//
//   MovingT<double> moving = PlaceFootprint(local_footprint, local_centroid, x, y, yaw);
//   double margins[kMaxMargins], preferences[kMaxPreferences];
//   RelationTerms(compiled, moving, margins, preferences);  // holds ⇔ every margin ≥ 0
#pragma once

#include <cmath>

#include <placewise/constraints/constraint.h>
#include <placewise/scene/polygon.h>

namespace placewise::constraints {

inline constexpr int kMaxMargins = 5;
inline constexpr int kMaxPreferences = 2;
// What a negated constraint writes into the margins it does not use: far above any wall band,
// so they never count.
inline constexpr double kUnusedMargin = 1.0;

// A constraint with its references turned into geometry in the table frame.
struct CompiledConstraint {
  Constraint source;
  std::size_t index = 0;  // position in the constraint set
  Limits limits;
  double sqrt_weight = 1.0;
  // The reference's footprint (a group's convex hull) and its centroid.
  scene::Polygon2 footprint;
  scene::Point2 centroid = scene::Point2::Zero();
  // Directional relations: unit axis in the table frame.
  scene::Point2 axis = scene::Point2::Zero();
  // between: the two references.
  scene::Polygon2 footprint_b;
  scene::Polygon2 footprint_c;
  scene::Point2 b = scene::Point2::Zero();
  scene::Point2 c = scene::Point2::Zero();
  // on_top_of: the support's footprint; inside: the opening; in_region: the region.
  scene::Polygon2 area;
  double inset = 0.0;
  // Where the object's centroid would ideally go (support centre, opening centre, region centre).
  scene::Point2 target = scene::Point2::Zero();
  bool has_target = false;
  // inside: opening width minus the object's narrowest width.
  double fit_margin = 0.0;

  Relation relation() const { return source.relation; }
};

int MarginCount(Relation relation);
int PreferenceCount(Relation relation);

// The object being placed: its footprint and centroid under a pose (x, y, yaw of its origin).
template <typename T>
struct MovingT {
  scene::PosedPolygon<T> footprint;
  scene::Vec2T<T> centroid;
};

template <typename T>
MovingT<T> PlaceFootprint(const scene::Polygon2& local, const scene::Point2& local_centroid,
                          const T& x, const T& y, const T& yaw) {
  MovingT<T> out;
  out.footprint = scene::Posed(local, x, y, yaw);
  const T& c = out.footprint.c;
  const T& s = out.footprint.s;
  out.centroid = scene::Vec2T<T>(c * local_centroid.x() - s * local_centroid.y() + x,
                                 s * local_centroid.x() + c * local_centroid.y() + y);
  return out;
}

// A point in the frame of between's segment B→C: how far along it, how far off it (signed).
template <typename T>
struct SegmentCoordinates {
  T along;
  T off;
  double length;
};

template <typename T>
SegmentCoordinates<T> OnSegment(const CompiledConstraint& k, const scene::Vec2T<T>& point) {
  const scene::Point2 segment = k.c - k.b;
  const double length = segment.norm();
  const scene::Point2 u = segment / length;
  const scene::Vec2T<T> d = point - k.b.cast<T>();
  return {d.x() * u.x() + d.y() * u.y(), d.x() * u.y() - d.y() * u.x(), length};
}

namespace internal {

template <typename T>
void PositiveRelationTerms(const CompiledConstraint& k, const MovingT<T>& m, T* margins,
                           T* preferences) {
  using std::abs;
  const Limits& l = k.limits;
  const double w = k.sqrt_weight;
  switch (k.relation()) {
    case Relation::kLeftOf:
    case Relation::kRightOf:
    case Relation::kInFrontOf:
    case Relation::kBehind: {
      const T gap = scene::SignedDistanceT(m.footprint, k.footprint);
      const scene::Vec2T<T> d = m.centroid - k.centroid.cast<T>();
      const T along = d.x() * k.axis.x() + d.y() * k.axis.y();
      const T across = d.x() * k.axis.y() - d.y() * k.axis.x();
      margins[0] = gap - l.min_gap;
      margins[1] = l.max_gap - gap;
      // Distance to the edge of the cone of half-angle max_angle around the axis.
      margins[2] = along * std::sin(l.max_angle) - abs(across) * std::cos(l.max_angle);
      preferences[0] = w * (gap - l.gap);
      preferences[1] = w * across;  // centred on the reference's axis
      return;
    }
    case Relation::kNextTo:
    case Relation::kNear: {
      const T gap = scene::SignedDistanceT(m.footprint, k.footprint);
      margins[0] = gap - l.min_gap;
      margins[1] = l.max_gap - gap;
      preferences[0] = w * (gap - l.gap);
      return;
    }
    case Relation::kFarFrom: {
      const T gap = scene::SignedDistanceT(m.footprint, k.footprint);
      margins[0] = gap - l.min_gap;
      const T shortfall = l.gap - gap;
      preferences[0] = shortfall > T(0) ? T(w * shortfall) : T(0);
      return;
    }
    case Relation::kBetween: {
      const SegmentCoordinates<T> s = OnSegment(k, m.centroid);
      margins[0] = s.along - l.t_min * s.length;
      margins[1] = l.t_max * s.length - s.along;
      margins[2] = l.max_offset - abs(s.off);
      margins[3] = scene::SignedDistanceT(m.footprint, k.footprint_b) - l.min_gap;
      margins[4] = scene::SignedDistanceT(m.footprint, k.footprint_c) - l.min_gap;
      preferences[0] = w * (s.along - 0.5 * s.length);
      preferences[1] = w * s.off;
      return;
    }
    case Relation::kOnTopOf:
    case Relation::kInside:
    case Relation::kInRegion: {
      const T inside = -scene::PointSignedDistanceT(k.area, m.centroid);
      margins[0] = k.relation() == Relation::kOnTopOf ? inside - k.inset : inside;
      if (k.relation() == Relation::kInside) margins[1] = T(k.fit_margin);
      if (!k.has_target) {
        preferences[0] = T(0);
        preferences[1] = T(0);
      } else {
        const double pull = k.relation() == Relation::kInRegion ? 0.5 * w : w;
        preferences[0] = pull * (m.centroid.x() - k.target.x());
        preferences[1] = pull * (m.centroid.y() - k.target.y());
      }
      return;
    }
    case Relation::kAt: {
      using std::sqrt;
      const T dx = m.centroid.x() - k.target.x();
      const T dy = m.centroid.y() - k.target.y();
      margins[0] = l.tolerance - sqrt(dx * dx + dy * dy + 1e-12);
      preferences[0] = w * dx;
      preferences[1] = w * dy;
      return;
    }
  }
}

}  // namespace internal

// The relation's sub-margins (MarginCount of them: the predicate holds ⇔ all ≥ 0) and its
// preference residuals (PreferenceCount of them), sharing the distance computations. A negated
// constraint holds where the relation does not: its first margin is minus the relation's least
// margin, the others are unused, and it prefers nothing.
template <typename T>
void RelationTerms(const CompiledConstraint& k, const MovingT<T>& m, T* margins, T* preferences) {
  internal::PositiveRelationTerms(k, m, margins, preferences);
  if (!k.source.negated) return;
  const int n = MarginCount(k.relation());
  T least = margins[0];
  for (int i = 1; i < n; ++i) {
    if (margins[i] < least) least = margins[i];
  }
  margins[0] = -least;
  for (int i = 1; i < n; ++i) margins[i] = T(kUnusedMargin);
  for (int i = 0; i < PreferenceCount(k.relation()); ++i) preferences[i] = T(0);
}

// The predicate's sub-margins; returns their number.
template <typename T>
int RelationMargins(const CompiledConstraint& k, const MovingT<T>& m, T* out) {
  T preferences[kMaxPreferences];
  RelationTerms(k, m, out, preferences);
  return MarginCount(k.relation());
}

}  // namespace placewise::constraints
