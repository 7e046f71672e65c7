#include <placewise/scene/polygon.h>

#include <numbers>

namespace placewise::scene {
namespace {

double Cross(const Point2& a, const Point2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

double Area(const Polygon2& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    twice += Cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return 0.5 * twice;
}

Point2 Centroid(const Polygon2& polygon) {
  if (polygon.empty()) return Point2::Zero();
  // Relative to the first vertex for numerical stability far from the origin (the area too: its
  // cross products cancel badly there).
  const Point2 origin = polygon[0];
  Point2 sum = Point2::Zero();
  double twice_area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point2 a = polygon[i] - origin;
    const Point2 b = polygon[(i + 1) % polygon.size()] - origin;
    const double cross = Cross(a, b);
    sum += (a + b) * cross;
    twice_area += cross;
  }
  if (std::abs(twice_area) < 2e-14) {
    Point2 mean = Point2::Zero();
    for (const Point2& p : polygon) mean += p;
    return mean / static_cast<double>(polygon.size());
  }
  return origin + sum / (3.0 * twice_area);
}

Box2 BoundingBox(const Polygon2& polygon) {
  Box2 box;
  for (const Point2& p : polygon) box.Extend(p);
  return box;
}

double RadiusAbout(const Polygon2& polygon, const Point2& center) {
  double radius = 0.0;
  for (const Point2& p : polygon) radius = std::max(radius, (p - center).norm());
  return radius;
}

double MinWidth(const Polygon2& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Point2 edge = polygon[(i + 1) % n] - polygon[i];
    const double length = edge.norm();
    if (length < 1e-12) continue;
    double widest = 0.0;
    for (const Point2& p : polygon) {
      widest = std::max(widest, std::abs(Cross(edge, p - polygon[i])) / length);
    }
    best = std::min(best, widest);
  }
  return best;
}

double Support(const Polygon2& polygon, const Point2& direction) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Point2& p : polygon) best = std::max(best, direction.dot(p));
  return best;
}

bool IsConvexCcw(const Polygon2& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = polygon[i];
    const Point2& b = polygon[(i + 1) % n];
    const Point2& c = polygon[(i + 2) % n];
    if (Cross(b - a, c - b) < -1e-12) return false;
  }
  return Area(polygon) > 0.0;
}

Polygon2 Transformed(const Polygon2& polygon, double x, double y, double yaw) {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  Polygon2 out;
  out.reserve(polygon.size());
  for (const Point2& p : polygon) {
    out.emplace_back(c * p.x() - s * p.y() + x, s * p.x() + c * p.y() + y);
  }
  return out;
}

Polygon2 EllipsePolygon(const Point2& center, const Point2& diameters, int vertices) {
  Polygon2 out;
  out.reserve(vertices);
  for (int i = 0; i < vertices; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / vertices;
    out.emplace_back(center.x() + 0.5 * diameters.x() * std::cos(angle),
                     center.y() + 0.5 * diameters.y() * std::sin(angle));
  }
  return out;
}

Polygon2 RectanglePolygon(const Point2& min, const Point2& max) {
  return {min, Point2(max.x(), min.y()), max, Point2(min.x(), max.y())};
}

Polygon2 Simplified(const Polygon2& polygon, int max_vertices) {
  Polygon2 out = polygon;
  while (static_cast<int>(out.size()) > std::max(3, max_vertices)) {
    const std::size_t n = out.size();
    std::size_t weakest = 0;
    double weakest_area = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const Point2& prev = out[(i + n - 1) % n];
      const Point2& next = out[(i + 1) % n];
      const double area = std::abs(Cross(out[i] - prev, next - prev));
      if (area < weakest_area) {
        weakest_area = area;
        weakest = i;
      }
    }
    out.erase(out.begin() + static_cast<std::ptrdiff_t>(weakest));
  }
  return out;
}

double SignedDistance(const Polygon2& a, const Polygon2& b) {
  PolygonT<double> moving;
  moving.n = static_cast<int>(a.size());
  assert(moving.n <= kMaxPolygonVertices);
  std::copy(a.begin(), a.end(), moving.v.begin());
  return SignedDistanceT(moving, b);
}

double PointSignedDistance(const Polygon2& polygon, const Point2& point) {
  return PointSignedDistanceT<double>(polygon, point);
}

}  // namespace placewise::scene
