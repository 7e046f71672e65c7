#include <placewise/scene/polygon.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <placewise/scene/shape.h>

namespace placewise::scene {
namespace {

constexpr double kEps = 1e-12;

Polygon2 Square(double x0, double y0, double side) {
  return RectanglePolygon(Point2(x0, y0), Point2(x0 + side, y0 + side));
}

Polygon2 Triangle345() { return {Point2(0, 0), Point2(4, 0), Point2(0, 3)}; }

TEST(Polygon, AreaAndCentroidOfASquare) {
  const Polygon2 square = Square(0, 0, 1);
  EXPECT_NEAR(Area(square), 1.0, kEps);
  EXPECT_NEAR(Centroid(square).x(), 0.5, kEps);
  EXPECT_NEAR(Centroid(square).y(), 0.5, kEps);
}

TEST(Polygon, AreaAndCentroidOfATriangle) {
  EXPECT_NEAR(Area(Triangle345()), 6.0, kEps);
  EXPECT_NEAR(Centroid(Triangle345()).x(), 4.0 / 3.0, kEps);
  EXPECT_NEAR(Centroid(Triangle345()).y(), 1.0, kEps);
}

TEST(Polygon, ClockwiseAreaIsNegative) {
  Polygon2 clockwise = Square(0, 0, 2);
  std::reverse(clockwise.begin(), clockwise.end());
  EXPECT_NEAR(Area(clockwise), -4.0, kEps);
  // The centroid does not depend on the orientation.
  EXPECT_NEAR(Centroid(clockwise).x(), 1.0, kEps);
  EXPECT_NEAR(Centroid(clockwise).y(), 1.0, kEps);
}

TEST(Polygon, CentroidFarFromTheOrigin) {
  const Polygon2 square = Square(1000.0, -2000.0, 0.1);
  EXPECT_NEAR(Centroid(square).x(), 1000.05, 1e-9);
  EXPECT_NEAR(Centroid(square).y(), -1999.95, 1e-9);
}

TEST(Polygon, CentroidOfDegeneratePolygonIsTheVertexMean) {
  const Polygon2 segment = {Point2(0, 0), Point2(2, 0), Point2(4, 0)};
  EXPECT_NEAR(Area(segment), 0.0, kEps);
  EXPECT_NEAR(Centroid(segment).x(), 2.0, kEps);
  EXPECT_NEAR(Centroid(segment).y(), 0.0, kEps);
  EXPECT_EQ(Centroid(Polygon2{}), Point2::Zero());
}

TEST(Polygon, BoundingBoxAndRadius) {
  const Box2 box = BoundingBox(Triangle345());
  EXPECT_EQ(box.min, Point2(0, 0));
  EXPECT_EQ(box.max, Point2(4, 3));
  EXPECT_EQ(box.extent(), Point2(4, 3));
  EXPECT_FALSE(box.empty());
  EXPECT_TRUE(BoundingBox(Polygon2{}).empty());
  EXPECT_TRUE(box.Intersection(BoundingBox(Square(5, 5, 1))).empty());
  EXPECT_FALSE(box.Intersection(BoundingBox(Square(3.5, 2.5, 1))).empty());
  EXPECT_NEAR(RadiusAbout(Square(0, 0, 2), Point2(1, 1)), std::sqrt(2.0), kEps);
}

TEST(Polygon, MinWidth) {
  EXPECT_NEAR(MinWidth(Square(0, 0, 1)), 1.0, kEps);
  EXPECT_NEAR(MinWidth(RectanglePolygon(Point2(0, 0), Point2(3, 0.5))), 0.5, kEps);
  // The narrowest direction of the 3-4-5 triangle is across its hypotenuse: 12 / 5.
  EXPECT_NEAR(MinWidth(Triangle345()), 2.4, kEps);
  // Turning a shape does not change its width.
  EXPECT_NEAR(MinWidth(Transformed(Triangle345(), 1.0, -2.0, 0.7)), 2.4, 1e-9);
  EXPECT_EQ(MinWidth({Point2(0, 0), Point2(1, 0)}), 0.0);
}

TEST(Polygon, Support) {
  const Polygon2 square = Square(0, 0, 1);
  EXPECT_NEAR(Support(square, Point2(1, 0)), 1.0, kEps);
  EXPECT_NEAR(Support(square, Point2(-1, 0)), 0.0, kEps);
  EXPECT_NEAR(Support(square, Point2(1, 1)), 2.0, kEps);
  EXPECT_NEAR(Support(Triangle345(), Point2(0.6, 0.8)), 2.4, kEps);
}

TEST(Polygon, IsConvexCcw) {
  EXPECT_TRUE(IsConvexCcw(Square(0, 0, 1)));
  EXPECT_TRUE(IsConvexCcw(Triangle345()));
  Polygon2 clockwise = Square(0, 0, 1);
  std::reverse(clockwise.begin(), clockwise.end());
  EXPECT_FALSE(IsConvexCcw(clockwise));
  // A dart: counter-clockwise but with a reflex vertex at (1, 1).
  EXPECT_FALSE(IsConvexCcw({Point2(0, 0), Point2(2, 1), Point2(0, 2), Point2(1, 1)}));
  // Collinear vertices are allowed.
  EXPECT_TRUE(
      IsConvexCcw({Point2(0, 0), Point2(0.5, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)}));
  EXPECT_FALSE(IsConvexCcw({Point2(0, 0), Point2(1, 0)}));
  EXPECT_FALSE(IsConvexCcw({Point2(0, 0), Point2(1, 0), Point2(2, 0)}));
}

TEST(Polygon, TransformedRotatesThenTranslates) {
  const Polygon2 moved =
      Transformed({Point2(1, 0), Point2(0, 1)}, 10.0, 20.0, std::numbers::pi / 2);
  ASSERT_EQ(moved.size(), 2u);
  EXPECT_NEAR(moved[0].x(), 10.0, kEps);
  EXPECT_NEAR(moved[0].y(), 21.0, kEps);
  EXPECT_NEAR(moved[1].x(), 9.0, kEps);
  EXPECT_NEAR(moved[1].y(), 20.0, kEps);
}

TEST(Polygon, EllipsePolygon) {
  const Polygon2 ellipse = EllipsePolygon(Point2(1, 2), Point2(0.4, 0.2), 24);
  ASSERT_EQ(ellipse.size(), 24u);
  EXPECT_TRUE(IsConvexCcw(ellipse));
  const Box2 box = BoundingBox(ellipse);
  EXPECT_NEAR(box.min.x(), 0.8, kEps);
  EXPECT_NEAR(box.max.x(), 1.2, kEps);
  EXPECT_NEAR(box.min.y(), 1.9, kEps);
  EXPECT_NEAR(box.max.y(), 2.1, kEps);
  // Inscribed 24-gon of the ellipse: area = (n/2) sin(2π/n) a b.
  EXPECT_NEAR(Area(ellipse), 12.0 * std::sin(2 * std::numbers::pi / 24) * 0.2 * 0.1, 1e-12);
}

TEST(Polygon, SimplifiedDropsCollinearVerticesFirst) {
  const Polygon2 square_with_midpoints = {Point2(0, 0),   Point2(0.5, 0), Point2(1, 0),
                                          Point2(1, 0.5), Point2(1, 1),   Point2(0, 1)};
  const Polygon2 simplified = Simplified(square_with_midpoints, 4);
  ASSERT_EQ(simplified.size(), 4u);
  EXPECT_EQ(simplified, Square(0, 0, 1));
  EXPECT_NEAR(Area(simplified), 1.0, kEps);
}

TEST(Polygon, SimplifiedDropsTheLeastAreaVertex) {
  // (0.5, -0.01) adds 0.005 of area, the corner (1, 1) adds 0.5: the bump goes.
  const Polygon2 polygon = {Point2(0, 0), Point2(0.5, -0.01), Point2(1, 0), Point2(1, 1),
                            Point2(0, 1)};
  const Polygon2 simplified = Simplified(polygon, 4);
  EXPECT_EQ(simplified, Square(0, 0, 1));
  // Never below a triangle, and no change when already small enough.
  EXPECT_EQ(Simplified(polygon, 1).size(), 3u);
  EXPECT_EQ(Simplified(polygon, 10), polygon);
}

TEST(Polygon, SimplifiedKeepsAFineCircleClose) {
  const Polygon2 circle = EllipsePolygon(Point2(0, 0), Point2(2, 2), 200);
  const Polygon2 simplified = Simplified(circle, kMaxPolygonVertices);
  ASSERT_EQ(static_cast<int>(simplified.size()), kMaxPolygonVertices);
  EXPECT_TRUE(IsConvexCcw(simplified));
  EXPECT_GT(Area(simplified), 0.99 * Area(circle));
}

TEST(SignedDistance, DisjointSquaresSideBySide) {
  EXPECT_NEAR(SignedDistance(Square(0, 0, 1), Square(1.1, 0, 1)), 0.1, kEps);
  EXPECT_NEAR(SignedDistance(Square(1.1, 0, 1), Square(0, 0, 1)), 0.1, kEps);
  // Offset sideways but still facing each other along y.
  EXPECT_NEAR(SignedDistance(Square(0, 0, 1), Square(0.3, 1.25, 1)), 0.25, kEps);
}

TEST(SignedDistance, DisjointSquaresVertexToVertex) {
  EXPECT_NEAR(SignedDistance(Square(0, 0, 1), Square(2, 2, 1)), std::sqrt(2.0), kEps);
  EXPECT_NEAR(SignedDistance(Square(0, 0, 1), Square(-1.3, 1.4, 1)), std::hypot(0.3, 0.4), kEps);
}

TEST(SignedDistance, VertexToEdge) {
  // A diamond whose lowest vertex is 0.5 above the square's top edge.
  const Polygon2 diamond = {Point2(0.5, 1.5), Point2(1.0, 2.0), Point2(0.5, 2.5), Point2(0.0, 2.0)};
  EXPECT_NEAR(SignedDistance(diamond, Square(0, 0, 1)), 0.5, kEps);
  // The 3-4-5 triangle and a point-like square beyond its hypotenuse at distance 1.
  const Point2 foot = Point2(2.0, 1.5) + Point2(0.6, 0.8);
  const Polygon2 small = {foot, foot + Point2(0.6, 0.8) * 0.01, foot + Point2(-0.8, 0.6) * 0.01};
  EXPECT_NEAR(SignedDistance(Triangle345(), small), 1.0, 1e-12);
}

TEST(SignedDistance, TouchingIsZero) {
  EXPECT_NEAR(SignedDistance(Square(0, 0, 1), Square(1, 0, 1)), 0.0, kEps);
  EXPECT_NEAR(SignedDistance(Square(0, 0, 1), Square(1, 1, 1)), 0.0, kEps);
  EXPECT_NEAR(SignedDistance(Square(0, 0, 1), Square(0.5, 1, 1)), 0.0, kEps);
}

TEST(SignedDistance, OverlapIsMinusPenetrationDepth) {
  EXPECT_NEAR(SignedDistance(Square(0, 0, 1), Square(0.8, 0, 1)), -0.2, kEps);
  // Overlapping by 0.2 along x and 0.5 along y: the shallower way out is 0.2.
  EXPECT_NEAR(SignedDistance(Square(0, 0, 1), Square(0.8, 0.5, 1)), -0.2, kEps);
  EXPECT_NEAR(SignedDistance(Square(0.8, 0.5, 1), Square(0, 0, 1)), -0.2, kEps);
  // Identical squares: move one by its full side to separate them.
  EXPECT_NEAR(SignedDistance(Square(0, 0, 1), Square(0, 0, 1)), -1.0, kEps);
  // A triangle pushed into the square's right edge by 0.3 with its apex.
  const Polygon2 wedge = {Point2(0.7, 0.5), Point2(2.0, 0.0), Point2(2.0, 1.0)};
  EXPECT_NEAR(SignedDistance(wedge, Square(0, 0, 1)), -0.3, kEps);
}

TEST(SignedDistance, Containment) {
  // A 0.2 square centred in the unit square must move 0.6 to get out.
  EXPECT_NEAR(SignedDistance(Square(0.4, 0.4, 0.2), Square(0, 0, 1)), -0.6, kEps);
  EXPECT_NEAR(SignedDistance(Square(0, 0, 1), Square(0.4, 0.4, 0.2)), -0.6, kEps);
  // Off centre: 0.1 from the left edge, so 0.1 + 0.2 to clear it.
  EXPECT_NEAR(SignedDistance(Square(0.1, 0.4, 0.2), Square(0, 0, 1)), -0.3, kEps);
}

TEST(SignedDistance, EmptyPolygonIsInfinitelyFar) {
  EXPECT_EQ(SignedDistance(Polygon2{}, Square(0, 0, 1)), std::numeric_limits<double>::infinity());
  EXPECT_EQ(SignedDistance(Square(0, 0, 1), Polygon2{}), std::numeric_limits<double>::infinity());
}

TEST(PointSignedDistance, InsideAndOutside) {
  const Polygon2 square = Square(0, 0, 1);
  EXPECT_NEAR(PointSignedDistance(square, Point2(0.5, 0.5)), -0.5, kEps);
  EXPECT_NEAR(PointSignedDistance(square, Point2(0.2, 0.5)), -0.2, kEps);
  EXPECT_NEAR(PointSignedDistance(square, Point2(0.5, 0.9)), -0.1, kEps);
  EXPECT_NEAR(PointSignedDistance(square, Point2(2.0, 0.5)), 1.0, kEps);
  EXPECT_NEAR(PointSignedDistance(square, Point2(2.0, 2.0)), std::sqrt(2.0), kEps);
  EXPECT_NEAR(PointSignedDistance(square, Point2(-0.3, -0.4)), 0.5, kEps);
  EXPECT_NEAR(PointSignedDistance(square, Point2(1.0, 0.5)), 0.0, kEps);
  EXPECT_NEAR(PointSignedDistance(Triangle345(), Point2(2.0, 1.5) + 2.0 * Point2(0.6, 0.8)), 2.0,
              kEps);
}

TEST(SignedDistanceT, TransformedTAgreesWithTransformed) {
  const Polygon2 local = Triangle345();
  const PolygonT<double> moving = TransformedT<double>(local, 5.0, -1.0, 0.3);
  const Polygon2 moved = Transformed(local, 5.0, -1.0, 0.3);
  ASSERT_EQ(moving.n, 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR((moving.v[i] - moved[i]).norm(), 0.0, kEps);
  const Polygon2 other = Square(8.0, 2.0, 1.5);
  EXPECT_NEAR(SignedDistanceT(moving, other), SignedDistance(moved, other), kEps);
  EXPECT_NEAR(PointSignedDistanceT<double>(other, Point2(9.0, 3.0)),
              PointSignedDistance(other, Point2(9.0, 3.0)), kEps);
}

// Reference implementations, quadratic and obvious.
double PointSegmentDistance(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

double BruteForceDistance(const Polygon2& a, const Polygon2& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [points, edges] : {std::pair(&a, &b), std::pair(&b, &a)}) {
    for (const Point2& p : *points) {
      for (std::size_t i = 0; i < edges->size(); ++i) {
        best =
            std::min(best, PointSegmentDistance(p, (*edges)[i], (*edges)[(i + 1) % edges->size()]));
      }
    }
  }
  return best;
}

// Largest separation along an outward edge normal of either polygon; > 0 exactly when the
// polygons are disjoint, and minus the penetration depth when they overlap.
double BruteForceSeparation(const Polygon2& a, const Polygon2& b) {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& [own, other] : {std::pair(&a, &b), std::pair(&b, &a)}) {
    for (std::size_t i = 0; i < own->size(); ++i) {
      const Point2 edge = (*own)[(i + 1) % own->size()] - (*own)[i];
      const Point2 normal = Point2(edge.y(), -edge.x()).normalized();
      best = std::max(best, -Support(*other, -normal) - Support(*own, normal));
    }
  }
  return best;
}

Polygon2 RandomConvexPolygon(std::mt19937& random) {
  std::uniform_int_distribution<int> count(3, 24);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  std::uniform_real_distribution<double> scale(0.05, 1.5);
  std::uniform_real_distribution<double> offset(-2.0, 2.0);
  const double sx = scale(random);
  const double sy = scale(random);
  const Point2 center(offset(random), offset(random));
  std::vector<Point2> points(count(random));
  for (Point2& p : points) p = center + Point2(sx * coordinate(random), sy * coordinate(random));
  return ConvexHull2(points);
}

TEST(SignedDistanceT, AgreesWithBruteForceOnRandomConvexPolygons) {
  std::mt19937 random(20240611);
  int disjoint = 0;
  int overlapping = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Polygon2 a = RandomConvexPolygon(random);
    const Polygon2 b = RandomConvexPolygon(random);
    ASSERT_GE(a.size(), 3u);
    ASSERT_GE(b.size(), 3u);
    ASSERT_TRUE(IsConvexCcw(a));
    ASSERT_TRUE(IsConvexCcw(b));
    PolygonT<double> moving;
    moving.n = static_cast<int>(a.size());
    std::copy(a.begin(), a.end(), moving.v.begin());
    const double distance = SignedDistanceT(moving, b);
    const double separation = BruteForceSeparation(a, b);
    if (separation > 0.0) {
      ++disjoint;
      EXPECT_NEAR(distance, BruteForceDistance(a, b), 1e-9) << "trial " << trial;
    } else {
      ++overlapping;
      EXPECT_NEAR(distance, separation, 1e-9) << "trial " << trial;
    }
    EXPECT_NEAR(SignedDistance(b, a), distance, 1e-9) << "trial " << trial;
  }
  // Both branches must be exercised substantially.
  EXPECT_GT(disjoint, 500);
  EXPECT_GT(overlapping, 500);
}

TEST(PointSignedDistance, AgreesWithBruteForceOnRandomConvexPolygons) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Polygon2 polygon = RandomConvexPolygon(random);
    const Point2 p(coordinate(random), coordinate(random));
    double boundary = std::numeric_limits<double>::infinity();
    double separation = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Point2& a = polygon[i];
      const Point2& b = polygon[(i + 1) % polygon.size()];
      boundary = std::min(boundary, PointSegmentDistance(p, a, b));
      const Point2 normal = Point2(b.y() - a.y(), a.x() - b.x()).normalized();
      separation = std::max(separation, normal.dot(p - a));
    }
    const double expected = separation > 0.0 ? boundary : -boundary;
    EXPECT_NEAR(PointSignedDistance(polygon, p), expected, 1e-9) << "trial " << trial;
  }
}

}  // namespace
}  // namespace placewise::scene
