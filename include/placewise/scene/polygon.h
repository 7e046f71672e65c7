// 2-D convex polygons on the table plane: footprints, table regions, container openings.
//
// A `Polygon2` is convex, counter-clockwise, without repeated vertices (what `ConvexHull2` and
// `FootprintOf` return). The signed-distance functions are templates so that the same code
// serves the exact predicates (T = double) and the Ceres residuals (T = ceres::Jet):
//
//   double gap = SignedDistance(FootprintOf(mug), FootprintOf(plate));   // < 0: overlap depth
//   PolygonT<Jet> moving = TransformedT(local_footprint, x, y, yaw);      // pose as Jets
//   Jet g = SignedDistanceT(moving, plate_footprint);
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

namespace placewise::scene {

using Point2 = Eigen::Vector2d;
using Polygon2 = std::vector<Eigen::Vector2d>;

// Footprints are simplified to at most this many vertices, so that templated evaluation can
// keep polygons on the stack.
inline constexpr int kMaxPolygonVertices = 64;

struct Box2 {
  Point2 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Point2 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};

  bool empty() const { return !(min.x() <= max.x() && min.y() <= max.y()); }
  void Extend(const Point2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  Box2 Intersection(const Box2& other) const {
    Box2 out;
    out.min = min.cwiseMax(other.min);
    out.max = max.cwiseMin(other.max);
    return out;
  }
  Box2 Expanded(double by) const {
    Box2 out = *this;
    out.min.array() -= by;
    out.max.array() += by;
    return out;
  }
  Point2 center() const { return 0.5 * (min + max); }
  Point2 extent() const { return max - min; }
};

double Area(const Polygon2& polygon);
// Area centroid; the vertex mean for degenerate (zero-area) polygons.
Point2 Centroid(const Polygon2& polygon);
Box2 BoundingBox(const Polygon2& polygon);
// Largest distance from `center` to a vertex.
double RadiusAbout(const Polygon2& polygon, const Point2& center);
// Smallest width over all directions (rotating calipers): the narrowest slot it passes through.
double MinWidth(const Polygon2& polygon);
// max over vertices of direction · v (the support function).
double Support(const Polygon2& polygon, const Point2& direction);
// True when convex and counter-clockwise (collinear vertices allowed).
bool IsConvexCcw(const Polygon2& polygon);
// Rotates by `yaw` about the origin, then translates by (x, y).
Polygon2 Transformed(const Polygon2& polygon, double x, double y, double yaw);
// Ellipse with the given diameters, centred at `center`, as a CCW polygon of `vertices` points.
Polygon2 EllipsePolygon(const Point2& center, const Point2& diameters, int vertices);
Polygon2 RectanglePolygon(const Point2& min, const Point2& max);
// Drops the vertices that contribute least area until at most `max_vertices` remain.
Polygon2 Simplified(const Polygon2& polygon, int max_vertices);

template <typename T>
using Vec2T = Eigen::Matrix<T, 2, 1>;

// A polygon whose vertices are of scalar type T, kept on the stack.
template <typename T>
struct PolygonT {
  std::array<Vec2T<T>, kMaxPolygonVertices> v;
  int n = 0;
};

template <typename T>
PolygonT<T> TransformedT(const Polygon2& local, const T& x, const T& y, const T& yaw) {
  assert(static_cast<int>(local.size()) <= kMaxPolygonVertices);
  using std::cos;
  using std::sin;
  const T c = cos(yaw);
  const T s = sin(yaw);
  PolygonT<T> out;
  out.n = static_cast<int>(local.size());
  for (int i = 0; i < out.n; ++i) {
    const double px = local[i].x();
    const double py = local[i].y();
    out.v[i] = Vec2T<T>(c * px - s * py + x, s * px + c * py + y);
  }
  return out;
}

// A convex polygon of the object frame under a pose whose scalars are of type T. The vertices
// are kept in double for the combinatorial part of the distance computations; the few vertices
// that decide a distance are re-evaluated in T, so Jets cost O(1) per distance, not O(n + m).
template <typename T>
struct PosedPolygon {
  const Polygon2* local = nullptr;
  T c, s, x, y;            // cos yaw, sin yaw, translation
  PolygonT<double> value;  // the vertices at the pose's values

  Vec2T<T> Vertex(int i) const {
    const Point2& p = (*local)[i];
    return Vec2T<T>(c * p.x() - s * p.y() + x, s * p.x() + c * p.y() + y);
  }
};

namespace internal {

inline double ValueOf(double x) { return x; }
template <typename Jet>
double ValueOf(const Jet& x) {
  return x.a;
}

// Which feature of the Minkowski difference a ⊕ (−b) (or of a polygon, for point distances)
// decides a signed distance, so that it can be evaluated again in another scalar type.
struct DistanceFeature {
  double value = std::numeric_limits<double>::infinity();
  int ia = 0;           // start vertex of the edge: index into a (or the polygon)
  int ib = 0;           // index into b (Minkowski difference only)
  bool edge_a = false;  // the edge is made of an edge of a ...
  bool edge_b = false;  // ... and/or of −b
  int endpoint = -1;    // −1: the supporting line (inside, or the closest point inside the edge);
                        // 0 / 1: the edge's start / end vertex
};

// Streams the edges (origin-relative) of a convex polygon and keeps the feature that decides
// the signed distance of the origin: positive outside (Euclidean), negative inside (minus the
// distance to the boundary).
class OriginDistance {
 public:
  template <typename Tag>
  void AddEdge(const Point2& p, const Point2& e, const Tag& tag) {
    const double cross = e.x() * p.y() - e.y() * p.x();
    if (cross > 0.0) {
      // The origin is outside this edge: its distance to the segment is a candidate.
      const double length2 = e.squaredNorm();
      if (!(length2 > 1e-24)) return;
      const double t = std::clamp(-p.dot(e) / length2, 0.0, 1.0);
      const double d2 = (p + t * e).squaredNorm();
      if (!has_outside_ || d2 < min_d2_) {
        min_d2_ = d2;
        tag(&outside_);
        outside_.endpoint = t <= 0.0 ? 0 : (t >= 1.0 ? 1 : -1);
      }
      has_outside_ = true;
    } else if (!has_outside_) {
      // Inside every edge so far: keep the nearest supporting line (the penetration depth).
      const double length2 = e.squaredNorm();
      if (!(length2 > 1e-24)) return;
      const double s = cross / std::sqrt(length2);
      if (!has_inside_ || s > max_s_) {
        max_s_ = s;
        tag(&inside_);
      }
      has_inside_ = true;
    }
  }
  DistanceFeature Result() const {
    if (has_outside_) {
      DistanceFeature f = outside_;
      f.value = std::sqrt(min_d2_);
      return f;
    }
    if (!has_inside_) return DistanceFeature{};
    DistanceFeature f = inside_;
    f.value = max_s_;
    f.endpoint = -1;
    return f;
  }

 private:
  double max_s_ = 0.0;
  double min_d2_ = 0.0;
  bool has_inside_ = false;
  bool has_outside_ = false;
  DistanceFeature inside_;
  DistanceFeature outside_;
};

inline int LowestVertex(const Point2* v, int n) {
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (v[i].y() < v[best].y() || (v[i].y() == v[best].y() && v[i].x() < v[best].x())) best = i;
  }
  return best;
}

// The deciding feature of the signed distance between convex polygons a and b: the distance of
// the origin to the Minkowski difference a ⊕ (−b), built edge by edge in angular order, O(n + m).
inline DistanceFeature ConvexDistanceFeature(const Point2* a, int n, const Polygon2& b) {
  const int m = static_cast<int>(b.size());
  if (n == 0 || m == 0) return DistanceFeature{};
  // −b is still counter-clockwise; its lowest vertex is b's highest.
  int jb = 0;
  for (int j = 1; j < m; ++j) {
    if (b[j].y() > b[jb].y() || (b[j].y() == b[jb].y() && b[j].x() > b[jb].x())) jb = j;
  }
  const int ja = LowestVertex(a, n);
  OriginDistance distance;
  int i = 0;
  int j = 0;
  int va = ja;
  int vb = jb;
  Point2 p = a[ja] - b[jb];
  while (i < n || j < m) {
    const int na = va + 1 == n ? 0 : va + 1;
    const int nb = vb + 1 == m ? 0 : vb + 1;
    const Point2 ea = a[na] - a[va];
    const Point2 ec = b[vb] - b[nb];  // edge of −b
    const double cross = ea.x() * ec.y() - ea.y() * ec.x();
    bool use_a = cross >= 0.0 && i < n;
    bool use_b = cross <= 0.0 && j < m;
    if (!use_a && !use_b) {  // one polygon is exhausted; walk the other
      use_a = i < n;
      use_b = !use_a;
    }
    Point2 e = Point2::Zero();
    if (use_a) e += ea;
    if (use_b) e += ec;
    distance.AddEdge(p, e, [&](DistanceFeature* f) {
      f->ia = va;
      f->ib = vb;
      f->edge_a = use_a;
      f->edge_b = use_b;
    });
    if (use_a) {
      va = na;
      ++i;
    }
    if (use_b) {
      vb = nb;
      ++j;
    }
    p += e;
  }
  return distance.Result();
}

// The signed distance along a feature, evaluated in T: `vertex(i)` gives a's vertex i in T.
template <typename T, typename VertexOfA>
T EvaluateFeature(const DistanceFeature& f, const VertexOfA& vertex, int n, const Polygon2& b) {
  using std::sqrt;
  const int m = static_cast<int>(b.size());
  const Vec2T<T> p = vertex(f.ia) - b[f.ib].template cast<T>();
  Vec2T<T> e = Vec2T<T>::Zero();
  if (f.edge_a) e += vertex((f.ia + 1) % n) - vertex(f.ia);
  if (f.edge_b) e += (b[f.ib] - b[(f.ib + 1) % m]).template cast<T>();
  if (f.endpoint == 0) return sqrt(p.squaredNorm());
  if (f.endpoint == 1) return sqrt((p + e).squaredNorm());
  return (e.x() * p.y() - e.y() * p.x()) / sqrt(e.squaredNorm());
}

inline DistanceFeature PointDistanceFeature(const Polygon2& polygon, const Point2& point) {
  const int n = static_cast<int>(polygon.size());
  OriginDistance distance;
  for (int i = 0; i < n; ++i) {
    distance.AddEdge(polygon[i] - point, polygon[(i + 1) % n] - polygon[i],
                     [&](DistanceFeature* f) { f->ia = i; });
  }
  return distance.Result();
}

}  // namespace internal

// Signed distance between a convex polygon `a` (scalar T) and a convex polygon `b` (double):
// the least distance between them when disjoint, minus the penetration depth when they overlap.
template <typename T>
T SignedDistanceT(const PolygonT<T>& a, const Polygon2& b) {
  std::array<Point2, kMaxPolygonVertices> values;
  for (int i = 0; i < a.n; ++i)
    values[i] = Point2(internal::ValueOf(a.v[i].x()), internal::ValueOf(a.v[i].y()));
  const internal::DistanceFeature f = internal::ConvexDistanceFeature(values.data(), a.n, b);
  if constexpr (std::is_same_v<T, double>) {
    return f.value;
  } else {
    if (!std::isfinite(f.value)) return T(f.value);
    return internal::EvaluateFeature<T>(
        f, [&](int i) { return a.v[i]; }, a.n, b);
  }
}

template <typename T>
T SignedDistanceT(const PosedPolygon<T>& a, const Polygon2& b) {
  const internal::DistanceFeature f =
      internal::ConvexDistanceFeature(a.value.v.data(), a.value.n, b);
  if constexpr (std::is_same_v<T, double>) {
    return f.value;
  } else {
    if (!std::isfinite(f.value)) return T(f.value);
    return internal::EvaluateFeature<T>(
        f, [&](int i) { return a.Vertex(i); }, a.value.n, b);
  }
}

// Signed distance of a point to a convex polygon: positive outside, negative inside.
template <typename T>
T PointSignedDistanceT(const Polygon2& polygon, const Vec2T<T>& point) {
  const Point2 value(internal::ValueOf(point.x()), internal::ValueOf(point.y()));
  const internal::DistanceFeature f = internal::PointDistanceFeature(polygon, value);
  if constexpr (std::is_same_v<T, double>) {
    return f.value;
  } else {
    if (!std::isfinite(f.value)) return T(f.value);
    const int n = static_cast<int>(polygon.size());
    using std::sqrt;
    const Vec2T<T> p = polygon[f.ia].template cast<T>() - point;
    const Vec2T<T> e = (polygon[(f.ia + 1) % n] - polygon[f.ia]).template cast<T>();
    if (f.endpoint == 0) return sqrt(p.squaredNorm());
    if (f.endpoint == 1) return sqrt((p + e).squaredNorm());
    return (e.x() * p.y() - e.y() * p.x()) / sqrt(e.squaredNorm());
  }
}

template <typename T>
PosedPolygon<T> Posed(const Polygon2& local, const T& x, const T& y, const T& yaw) {
  assert(static_cast<int>(local.size()) <= kMaxPolygonVertices);
  using std::cos;
  using std::sin;
  PosedPolygon<T> out;
  out.local = &local;
  out.c = cos(yaw);
  out.s = sin(yaw);
  out.x = x;
  out.y = y;
  const double c = internal::ValueOf(out.c);
  const double s = internal::ValueOf(out.s);
  const double tx = internal::ValueOf(x);
  const double ty = internal::ValueOf(y);
  out.value.n = static_cast<int>(local.size());
  for (int i = 0; i < out.value.n; ++i) {
    const Point2& p = local[i];
    out.value.v[i] = Point2(c * p.x() - s * p.y() + tx, s * p.x() + c * p.y() + ty);
  }
  return out;
}

double SignedDistance(const Polygon2& a, const Polygon2& b);
double PointSignedDistance(const Polygon2& polygon, const Point2& point);

}  // namespace placewise::scene
