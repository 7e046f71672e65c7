// The one CGAL translation unit of scene/: convex hulls with exact predicates.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

#include <iterator>

#include <placewise/scene/shape.h>

namespace placewise::scene {

Polygon2 ConvexHull2(const std::vector<Point2>& points) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<Kernel::Point_2> in;
  in.reserve(points.size());
  for (const Point2& p : points) in.emplace_back(p.x(), p.y());
  std::vector<Kernel::Point_2> hull;
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(hull));
  Polygon2 out;
  out.reserve(hull.size());
  for (const auto& p : hull) out.emplace_back(p.x(), p.y());
  return out;
}

Polygon2 ConvexFootprint(const Eigen::Matrix3Xd& cloud) {
  std::vector<Point2> projected;
  projected.reserve(cloud.cols());
  for (Eigen::Index i = 0; i < cloud.cols(); ++i) projected.emplace_back(cloud(0, i), cloud(1, i));
  return Simplified(ConvexHull2(projected), kMaxPolygonVertices);
}

}  // namespace placewise::scene
