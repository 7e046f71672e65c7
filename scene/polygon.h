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

namespace internal {

// Streams the edges of the convex polygon (origin-relative) and accumulates the signed distance
// of the origin to it: positive outside (Euclidean distance), negative inside (minus the distance
// to the boundary).
template <typename T>
class OriginDistance {
 public:
  void AddEdge(const Vec2T<T>& p, const Vec2T<T>& e) {
    const T length2 = e.squaredNorm();
    if (!(length2 > T(1e-24))) return;
    using std::sqrt;
    const T cross = e.x() * p.y() - e.y() * p.x();
    const T s = cross / sqrt(length2);
    if (!has_edge_ || s > max_s_) max_s_ = s;
    has_edge_ = true;
    if (s > T(0)) {
      T t = -p.dot(e) / length2;
      if (t < T(0)) t = T(0);
      if (t > T(1)) t = T(1);
      const T d2 = (p + t * e).squaredNorm();
      if (!has_outside_ || d2 < min_d2_) min_d2_ = d2;
      has_outside_ = true;
    }
  }
  T Result() const {
    if (!has_edge_) return T(std::numeric_limits<double>::infinity());
    if (!(max_s_ > T(0))) return max_s_;
    using std::sqrt;
    return sqrt(min_d2_);
  }

 private:
  T max_s_ = T(0);
  T min_d2_ = T(0);
  bool has_edge_ = false;
  bool has_outside_ = false;
};

template <typename T>
int LowestVertex(const Vec2T<T>* v, int n) {
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (v[i].y() < v[best].y() || (v[i].y() == v[best].y() && v[i].x() < v[best].x())) best = i;
  }
  return best;
}

}  // namespace internal

// Signed distance between a convex polygon `a` (scalar T) and a convex polygon `b` (double):
// the least distance between them when disjoint, minus the penetration depth when they overlap.
// Computed as the distance of the origin to the Minkowski difference a ⊕ (−b), in O(n + m).
template <typename T>
T SignedDistanceT(const PolygonT<T>& a, const Polygon2& b) {
  const int n = a.n;
  const int m = static_cast<int>(b.size());
  if (n == 0 || m == 0) return T(std::numeric_limits<double>::infinity());
  // c = −b is still counter-clockwise; its lowest vertex is b's highest.
  int ic = 0;
  for (int j = 1; j < m; ++j) {
    if (b[j].y() > b[ic].y() || (b[j].y() == b[ic].y() && b[j].x() > b[ic].x())) ic = j;
  }
  const int ia = internal::LowestVertex(a.v.data(), n);
  auto av = [&](int i) -> const Vec2T<T>& { return a.v[(ia + i) % n]; };
  auto cv = [&](int j) -> Point2 { return -b[(ic + j) % m]; };

  internal::OriginDistance<T> distance;
  Vec2T<T> p = av(0) + cv(0).template cast<T>();
  int i = 0;
  int j = 0;
  while (i < n || j < m) {
    const Vec2T<T> ea = av(i + 1) - av(i);
    const Point2 ec = cv(j + 1) - cv(j);
    const T cross = ea.x() * T(ec.y()) - ea.y() * T(ec.x());
    Vec2T<T> e = Vec2T<T>::Zero();
    bool advanced = false;
    if (cross >= T(0) && i < n) {
      e += ea;
      ++i;
      advanced = true;
    }
    if (cross <= T(0) && j < m) {
      e += ec.template cast<T>();
      ++j;
      advanced = true;
    }
    if (!advanced) {  // one polygon is exhausted; walk the other.
      if (i < n) {
        e += ea;
        ++i;
      } else {
        e += ec.template cast<T>();
        ++j;
      }
    }
    distance.AddEdge(p, e);
    p += e;
  }
  return distance.Result();
}

// Signed distance of a point to a convex polygon: positive outside, negative inside.
template <typename T>
T PointSignedDistanceT(const Polygon2& polygon, const Vec2T<T>& point) {
  const int n = static_cast<int>(polygon.size());
  internal::OriginDistance<T> distance;
  for (int i = 0; i < n; ++i) {
    const Point2& a = polygon[i];
    const Point2& b = polygon[(i + 1) % n];
    distance.AddEdge(a.template cast<T>() - point, (b - a).template cast<T>());
  }
  return distance.Result();
}

double SignedDistance(const Polygon2& a, const Polygon2& b);
double PointSignedDistance(const Polygon2& polygon, const Point2& point);

}  // namespace placewise::scene
