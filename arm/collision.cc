#include <placewise/arm/collision.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace placewise::arm {
namespace {

// libccd's GJK is undecided about shapes that touch exactly and misses overlaps below about
// 1 µm, so "touching counts" is implemented as "closer than padding + 10 µm counts".
constexpr double kTouchTolerance = 1e-5;

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

struct Aabb {
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;

  bool Overlaps(const Aabb& o) const {
    return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
  }
  void Extend(const Aabb& o) {
    lo = lo.cwiseMin(o.lo);
    hi = hi.cwiseMax(o.hi);
  }
  // A lower bound of the distance between anything inside the two boxes.
  double DistanceTo(const Aabb& o) const {
    const Eigen::Vector3d gap = (lo - o.hi).cwiseMax(o.lo - hi).cwiseMax(0.0);
    return gap.norm();
  }
};

[[noreturn]] void Fail(const std::string& body, const std::string& what) {
  throw std::invalid_argument("collision body '" + body + "': " + what);
}

std::string Format(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

// Quickhull over a small or medium point set (object clouds, prisms, link hulls).
struct Hull {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
};

std::uint64_t EdgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// Returns nothing when the points do not span a volume (fewer than 4 non-coplanar points).
std::optional<Hull> ConvexHullOf(const std::vector<Eigen::Vector3d>& points) {
  const int n = static_cast<int>(points.size());
  if (n < 4) return std::nullopt;
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : points) box.extend(p);
  const double scale = box.diagonal().norm();
  // Relative tolerances: a point must be this far outside a face plane to count as outside,
  // and the initial simplex this far from flat.
  const double eps = 1e-10 * scale;
  const double degenerate = 1e-9 * scale;
  if (!(scale > 0.0)) return std::nullopt;

  auto argmax = [&](auto&& score) {
    int best = 0;
    double best_score = -1.0;
    for (int i = 0; i < n; ++i) {
      const double s = score(points[i]);
      if (s > best_score) best_score = s, best = i;
    }
    return std::pair{best, best_score};
  };
  int i0 = 0;
  for (int i = 1; i < n; ++i) {
    if (points[i].x() < points[i0].x()) i0 = i;
  }
  const Eigen::Vector3d& p0 = points[i0];
  auto [i1, d1] = argmax([&](const Eigen::Vector3d& p) { return (p - p0).norm(); });
  if (d1 <= degenerate) return std::nullopt;
  const Eigen::Vector3d axis = (points[i1] - p0) / d1;
  auto [i2, d2] = argmax([&](const Eigen::Vector3d& p) { return (p - p0).cross(axis).norm(); });
  if (d2 <= degenerate) return std::nullopt;
  const Eigen::Vector3d normal = (points[i1] - p0).cross(points[i2] - p0).normalized();
  auto [i3, d3] = argmax([&](const Eigen::Vector3d& p) { return std::abs(normal.dot(p - p0)); });
  if (d3 <= degenerate) return std::nullopt;
  if (normal.dot(points[i3] - p0) > 0.0) std::swap(i1, i2);  // the base faces away from i3

  struct Face {
    std::array<int, 3> v;
    Eigen::Vector3d normal;
    double offset;
    std::vector<int> outside;
    bool alive = true;
    int visit = -1;
  };
  std::vector<Face> faces;
  std::unordered_map<std::uint64_t, int> owner;  // directed edge a→b → the face holding it
  auto distance = [&](int f, int p) { return faces[f].normal.dot(points[p]) - faces[f].offset; };
  auto add_face = [&](int a, int b, int c) {
    Face f;
    f.v = {a, b, c};
    const Eigen::Vector3d cross = (points[b] - points[a]).cross(points[c] - points[a]);
    const double length = cross.norm();
    f.normal = length > 0.0 ? Eigen::Vector3d(cross / length) : Eigen::Vector3d::Zero();
    f.offset = f.normal.dot(points[a]);
    const int id = static_cast<int>(faces.size());
    faces.push_back(std::move(f));
    owner[EdgeKey(a, b)] = id;
    owner[EdgeKey(b, c)] = id;
    owner[EdgeKey(c, a)] = id;
    return id;
  };
  // Reassigns each point to the face of `candidates` it is farthest outside, if any.
  auto assign = [&](const std::vector<int>& pts, const std::vector<int>& candidates) {
    for (int p : pts) {
      int best = -1;
      double best_d = eps;
      for (int f : candidates) {
        const double d = distance(f, p);
        if (d > best_d) best_d = d, best = f;
      }
      if (best >= 0) faces[best].outside.push_back(p);
    }
  };

  std::vector<int> initial = {add_face(i0, i1, i2), add_face(i0, i3, i1), add_face(i1, i3, i2),
                              add_face(i2, i3, i0)};
  std::vector<int> rest;
  rest.reserve(n);
  for (int i = 0; i < n; ++i) {
    if (i != i0 && i != i1 && i != i2 && i != i3) rest.push_back(i);
  }
  assign(rest, initial);

  auto neighbour = [&](int a, int b) {
    auto it = owner.find(EdgeKey(b, a));
    if (it == owner.end()) throw std::logic_error("convex hull: broken edge structure");
    return it->second;
  };
  for (int fi = 0; fi < static_cast<int>(faces.size()); ++fi) {
    if (!faces[fi].alive || faces[fi].outside.empty()) continue;
    int apex = faces[fi].outside.front();
    for (int p : faces[fi].outside) {
      if (distance(fi, p) > distance(fi, apex)) apex = p;
    }
    // The faces the apex sees, grown from fi so that they stay connected.
    std::vector<int> visible = {fi};
    faces[fi].visit = fi;
    for (size_t k = 0; k < visible.size(); ++k) {
      const std::array<int, 3> v = faces[visible[k]].v;
      for (int e = 0; e < 3; ++e) {
        const int g = neighbour(v[e], v[(e + 1) % 3]);
        if (faces[g].visit != fi && distance(g, apex) > eps) {
          faces[g].visit = fi;
          visible.push_back(g);
        }
      }
    }
    std::vector<std::pair<int, int>> horizon;
    for (int f : visible) {
      const std::array<int, 3> v = faces[f].v;
      for (int e = 0; e < 3; ++e) {
        const int a = v[e], b = v[(e + 1) % 3];
        if (faces[neighbour(a, b)].visit != fi) horizon.emplace_back(a, b);
      }
    }
    std::vector<int> orphans;
    for (int f : visible) {
      Face& face = faces[f];
      face.alive = false;
      for (int p : face.outside) {
        if (p != apex) orphans.push_back(p);
      }
      face.outside.clear();
      for (int e = 0; e < 3; ++e) owner.erase(EdgeKey(face.v[e], face.v[(e + 1) % 3]));
    }
    std::vector<int> created;
    created.reserve(horizon.size());
    for (const auto& [a, b] : horizon) created.push_back(add_face(a, b, apex));
    assign(orphans, created);
  }

  Hull hull;
  std::vector<int> index(n, -1);
  for (const Face& f : faces) {
    if (!f.alive) continue;
    std::array<int, 3> t;
    for (int e = 0; e < 3; ++e) {
      int& slot = index[f.v[e]];
      if (slot < 0) {
        slot = static_cast<int>(hull.vertices.size());
        hull.vertices.push_back(points[f.v[e]]);
      }
      t[e] = slot;
    }
    hull.triangles.push_back(t);
  }
  return hull;
}

Geometry MakeConvex(const Hull& hull) {
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(hull.vertices);
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(hull.triangles.size() * 4);
  for (const std::array<int, 3>& t : hull.triangles) {
    faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  }
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
}

// Building a hull and its FCL geometry is the dear part of a world, and the same shapes come
// back in every world a plan builds (the scene's objects, the links, grown by the same padding):
// each is built once per process. The geometry is immutable once built, so worlds share it.
struct ConvexEntry {
  std::vector<Eigen::Vector3d> vertices;  // empty: the points span no volume
  Geometry geometry;
};

const ConvexEntry& CachedConvex(const std::vector<Eigen::Vector3d>& points) {
  static std::mutex mutex;
  static std::unordered_map<std::string, ConvexEntry> cache;
  std::string key(points.size() * sizeof(Eigen::Vector3d), '\0');
  for (std::size_t i = 0; i < points.size(); ++i)
    std::memcpy(key.data() + i * sizeof(Eigen::Vector3d), points[i].data(), sizeof(Eigen::Vector3d));
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
  }
  ConvexEntry entry;
  if (std::optional<Hull> hull = ConvexHullOf(points)) {
    entry.vertices = hull->vertices;
    entry.geometry = MakeConvex(*hull);
  }
  const std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() > 20000) cache.clear();  // a bound for long sessions over many scenes
  return cache.emplace(std::move(key), std::move(entry)).first->second;
}

// One primitive of a body, with its FCL geometry as given and grown by the query margin.
struct Shape {
  Primitive::Kind kind = Primitive::Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> hull;                       // kConvex: the hull's vertices
  Eigen::Vector3d local_center = Eigen::Vector3d::Zero();  // kConvex: local bounding box
  Eigen::Vector3d local_half = Eigen::Vector3d::Zero();
  Geometry exact;
  // Grown by `margin` in every direction: a superset of the points within `margin` of the
  // shape. For spheres and capsules it is exactly that set, so a hit is final.
  Geometry inflated;
  bool inflation_exact = false;
  double margin = 0.0;

  // World bounding box at `pose` (the body's pose times `origin`), grown by `margin`.
  Aabb BoundsAt(const Eigen::Isometry3d& pose, double grow) const {
    const Eigen::Matrix3d& r = pose.linear();
    Eigen::Vector3d center = pose.translation();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    switch (kind) {
      case Primitive::Kind::kBox:
        half = r.cwiseAbs() * (0.5 * size);
        break;
      case Primitive::Kind::kSphere:
        half.setConstant(size.x());
        break;
      case Primitive::Kind::kCylinder: {
        const Eigen::Vector3d a = r.col(2);
        const Eigen::Vector3d disc = (Eigen::Vector3d::Ones() - a.cwiseProduct(a)).cwiseMax(0.0);
        half = 0.5 * size.y() * a.cwiseAbs() + size.x() * disc.cwiseSqrt();
        break;
      }
      case Primitive::Kind::kCapsule:
        half = 0.5 * size.y() * r.col(2).cwiseAbs() + Eigen::Vector3d::Constant(size.x());
        break;
      case Primitive::Kind::kConvex:
        center = pose * local_center;
        half = r.cwiseAbs() * local_half;
        break;
    }
    half.array() += grow;
    return {center - half, center + half};
  }
};

void Inflate(Shape& shape, double margin) {
  shape.margin = margin;
  shape.inflation_exact = false;
  switch (shape.kind) {
    case Primitive::Kind::kBox:
      shape.inflated =
          std::make_shared<fcl::Boxd>(shape.size + Eigen::Vector3d::Constant(2 * margin));
      break;
    case Primitive::Kind::kSphere:
      shape.inflated = std::make_shared<fcl::Sphered>(shape.size.x() + margin);
      shape.inflation_exact = true;
      break;
    case Primitive::Kind::kCylinder:
      shape.inflated =
          std::make_shared<fcl::Cylinderd>(shape.size.x() + margin, shape.size.y() + 2 * margin);
      break;
    case Primitive::Kind::kCapsule:
      shape.inflated = std::make_shared<fcl::Capsuled>(shape.size.x() + margin, shape.size.y());
      shape.inflation_exact = true;
      break;
    case Primitive::Kind::kConvex: {
      // The hull grown by a cube of half-side `margin` contains the hull grown by a ball.
      std::vector<Eigen::Vector3d> grown;
      grown.reserve(shape.hull.size() * 8);
      for (const Eigen::Vector3d& v : shape.hull) {
        for (int corner = 0; corner < 8; ++corner) {
          grown.push_back(v + margin * Eigen::Vector3d(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1,
                                                       corner & 4 ? 1 : -1));
        }
      }
      const ConvexEntry& hull = CachedConvex(grown);
      shape.inflated = hull.geometry ? hull.geometry : shape.exact;
      break;
    }
  }
}

Shape MakeShape(const std::string& body, const Primitive& p, double margin) {
  if (!p.origin.matrix().allFinite()) Fail(body, "primitive origin is not finite");
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  Shape shape;
  shape.kind = p.kind;
  shape.size = p.size;
  shape.origin = p.origin;
  switch (p.kind) {
    case Primitive::Kind::kBox:
      if (!positive(p.size.x()) || !positive(p.size.y()) || !positive(p.size.z())) {
        Fail(body, "box extents must be positive, got " + Format(p.size));
      }
      shape.exact = std::make_shared<fcl::Boxd>(p.size);
      break;
    case Primitive::Kind::kSphere:
      if (!positive(p.size.x())) {
        Fail(body, "sphere radius must be positive, got " + std::to_string(p.size.x()));
      }
      shape.exact = std::make_shared<fcl::Sphered>(p.size.x());
      break;
    case Primitive::Kind::kCylinder:
    case Primitive::Kind::kCapsule: {
      const char* name = p.kind == Primitive::Kind::kCylinder ? "cylinder" : "capsule";
      if (!positive(p.size.x()) || !positive(p.size.y())) {
        Fail(body, std::string(name) + " radius and length must be positive, got " +
                       std::to_string(p.size.x()) + " and " + std::to_string(p.size.y()));
      }
      if (p.kind == Primitive::Kind::kCylinder) {
        shape.exact = std::make_shared<fcl::Cylinderd>(p.size.x(), p.size.y());
      } else {
        shape.exact = std::make_shared<fcl::Capsuled>(p.size.x(), p.size.y());
      }
      break;
    }
    case Primitive::Kind::kConvex: {
      for (const Eigen::Vector3d& v : p.points) {
        if (!v.allFinite()) Fail(body, "convex point " + Format(v) + " is not finite");
      }
      const ConvexEntry& hull = CachedConvex(p.points);
      if (!hull.geometry) {
        Fail(body, "a convex shape needs at least 4 non-coplanar points, got " +
                       std::to_string(p.points.size()) + " spanning no volume");
      }
      shape.hull = hull.vertices;
      Eigen::AlignedBox3d box;
      for (const Eigen::Vector3d& v : shape.hull) box.extend(v);
      shape.local_center = box.center();
      shape.local_half = 0.5 * box.sizes();
      shape.exact = hull.geometry;
      break;
    }
  }
  Inflate(shape, margin);
  return shape;
}

// Whether two shapes at these world poses are closer than 2 × their margin (the margin of
// each is the same): inflated test first, exact contact and distance only where inflating as a
// box or a cylinder overestimates.
bool ShapesCollide(const Shape& a, const Eigen::Isometry3d& ta, const Shape& b,
                   const Eigen::Isometry3d& tb) {
  const fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(a.inflated.get(), ta, b.inflated.get(), tb, request, result);
  if (!result.isCollision()) return false;
  if (a.inflation_exact && b.inflation_exact) return true;
  result.clear();
  fcl::collide(a.exact.get(), ta, b.exact.get(), tb, request, result);
  if (result.isCollision()) return true;
  const fcl::DistanceRequestd distance_request;
  fcl::DistanceResultd distance_result;
  const double d =
      fcl::distance(a.exact.get(), ta, b.exact.get(), tb, distance_request, distance_result);
  return d < a.margin + b.margin;
}

double ShapeDistance(const Shape& a, const Eigen::Isometry3d& ta, const Shape& b,
                     const Eigen::Isometry3d& tb) {
  const fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  const double d = fcl::distance(a.exact.get(), ta, b.exact.get(), tb, request, result);
  return std::max(d, 0.0);  // FCL reports -1 for overlapping shapes
}

std::pair<std::string, std::string> PairKey(const std::string& a, const std::string& b) {
  return a < b ? std::pair{a, b} : std::pair{b, a};
}

}  // namespace

struct CollisionWorld::Impl {
  struct StaticBody {
    std::string id;
    Eigen::Isometry3d pose;
    std::vector<Shape> shapes;
  };
  struct MovingBody {
    std::string name;
    std::vector<Shape> shapes;
  };
  // One static shape placed in the table frame, flattened for the query loop.
  struct PlacedStatic {
    int body;
    const Shape* shape;
    Eigen::Isometry3d pose;
  };

  std::vector<StaticBody> statics;
  std::vector<MovingBody> moving;
  std::set<std::pair<std::string, std::string>> allowed;
  double padding = 0.0;

  // Derived from the above by Rebuild().
  std::vector<PlacedStatic> placed;
  std::vector<Aabb> placed_bounds;                // parallel to `placed`, grown by the margin
  std::vector<std::vector<char>> static_allowed;  // [moving][static body]
  std::vector<std::pair<int, int>> moving_pairs;  // checked moving pairs, i < j

  double margin() const { return 0.5 * (padding + kTouchTolerance); }

  bool IsAllowed(const std::string& a, const std::string& b) const {
    return allowed.count(PairKey(a, b)) > 0;
  }

  void Rebuild() {
    placed.clear();
    placed_bounds.clear();
    for (int s = 0; s < static_cast<int>(statics.size()); ++s) {
      for (const Shape& shape : statics[s].shapes) {
        const Eigen::Isometry3d pose = statics[s].pose * shape.origin;
        placed.push_back({s, &shape, pose});
        placed_bounds.push_back(shape.BoundsAt(pose, shape.margin));
      }
    }
    static_allowed.assign(moving.size(), std::vector<char>(statics.size(), 0));
    for (size_t m = 0; m < moving.size(); ++m) {
      for (size_t s = 0; s < statics.size(); ++s) {
        static_allowed[m][s] = IsAllowed(moving[m].name, statics[s].id);
      }
    }
    moving_pairs.clear();
    for (int i = 0; i < static_cast<int>(moving.size()); ++i) {
      for (int j = i + 1; j < static_cast<int>(moving.size()); ++j) {
        if (moving[i].shapes.empty() || moving[j].shapes.empty()) continue;
        if (IsAllowed(moving[i].name, moving[j].name)) continue;
        moving_pairs.emplace_back(i, j);
      }
    }
  }

  std::vector<Shape> MakeShapes(const std::string& body,
                                const std::vector<Primitive>& primitives) const {
    std::vector<Shape> shapes;
    shapes.reserve(primitives.size());
    for (const Primitive& p : primitives) shapes.push_back(MakeShape(body, p, margin()));
    return shapes;
  }
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

void CollisionWorld::AddStatic(const std::string& id, const std::vector<Primitive>& shapes,
                               const Eigen::Isometry3d& pose) {
  if (!pose.matrix().allFinite()) Fail(id, "pose is not finite");
  Impl::StaticBody body{id, pose, impl_->MakeShapes(id, shapes)};
  auto it = std::find_if(impl_->statics.begin(), impl_->statics.end(),
                         [&](const Impl::StaticBody& s) { return s.id == id; });
  if (it != impl_->statics.end()) {
    *it = std::move(body);
  } else {
    impl_->statics.push_back(std::move(body));
  }
  impl_->Rebuild();
}

void CollisionWorld::RemoveStatic(const std::string& id) {
  std::erase_if(impl_->statics, [&](const Impl::StaticBody& s) { return s.id == id; });
  impl_->Rebuild();
}

bool CollisionWorld::HasStatic(const std::string& id) const {
  return std::any_of(impl_->statics.begin(), impl_->statics.end(),
                     [&](const Impl::StaticBody& s) { return s.id == id; });
}

int CollisionWorld::AddMoving(const std::string& name, const std::vector<Primitive>& shapes) {
  impl_->moving.push_back({name, impl_->MakeShapes(name, shapes)});
  impl_->Rebuild();
  return static_cast<int>(impl_->moving.size()) - 1;
}

void CollisionWorld::SetMovingShapes(int index, const std::vector<Primitive>& shapes) {
  if (index < 0 || index >= moving_count()) {
    throw std::out_of_range("CollisionWorld::SetMovingShapes: no moving body " +
                            std::to_string(index));
  }
  Impl::MovingBody& body = impl_->moving[index];
  body.shapes = impl_->MakeShapes(body.name, shapes);
  impl_->Rebuild();
}

int CollisionWorld::moving_count() const { return static_cast<int>(impl_->moving.size()); }

void CollisionWorld::Allow(const std::string& a, const std::string& b) {
  impl_->allowed.insert(PairKey(a, b));
  impl_->Rebuild();
}

void CollisionWorld::Disallow(const std::string& a, const std::string& b) {
  impl_->allowed.erase(PairKey(a, b));
  impl_->Rebuild();
}

void CollisionWorld::set_padding(double metres) {
  if (!std::isfinite(metres) || metres < 0.0) {
    throw std::invalid_argument(
        "CollisionWorld::set_padding: padding must be finite and >= 0, got " +
        std::to_string(metres));
  }
  impl_->padding = metres;
  const double margin = impl_->margin();
  for (Impl::StaticBody& body : impl_->statics) {
    for (Shape& shape : body.shapes) Inflate(shape, margin);
  }
  for (Impl::MovingBody& body : impl_->moving) {
    for (Shape& shape : body.shapes) Inflate(shape, margin);
  }
  impl_->Rebuild();
}

bool CollisionWorld::InCollision(const std::vector<Eigen::Isometry3d>& poses,
                                 Contact* first) const {
  const Impl& w = *impl_;
  if (poses.size() != w.moving.size()) {
    throw std::invalid_argument("CollisionWorld::InCollision: " + std::to_string(poses.size()) +
                                " poses for " + std::to_string(w.moving.size()) + " moving bodies");
  }
  // Every moving shape placed, and each body's bounds, computed once per query.
  struct Placed {
    Eigen::Isometry3d pose;
    Aabb bounds;
  };
  std::vector<Placed> shapes;
  std::vector<int> begin(w.moving.size() + 1, 0);
  std::vector<Aabb> body_bounds(w.moving.size());
  for (size_t m = 0; m < w.moving.size(); ++m) {
    if (!poses[m].matrix().allFinite()) {
      throw std::invalid_argument("CollisionWorld::InCollision: the pose of '" + w.moving[m].name +
                                  "' is not finite");
    }
    begin[m] = static_cast<int>(shapes.size());
    for (const Shape& shape : w.moving[m].shapes) {
      const Eigen::Isometry3d pose = poses[m] * shape.origin;
      const Aabb bounds = shape.BoundsAt(pose, shape.margin);
      if (shapes.size() == static_cast<size_t>(begin[m])) {
        body_bounds[m] = bounds;
      } else {
        body_bounds[m].Extend(bounds);
      }
      shapes.push_back({pose, bounds});
    }
  }
  begin[w.moving.size()] = static_cast<int>(shapes.size());

  auto report = [&](const std::string& a, const std::string& b) {
    if (first != nullptr) *first = {a, b};
    return true;
  };
  for (size_t m = 0; m < w.moving.size(); ++m) {
    const std::vector<Shape>& mine = w.moving[m].shapes;
    if (mine.empty()) continue;
    const std::vector<char>& allowed = w.static_allowed[m];
    for (size_t s = 0; s < w.placed.size(); ++s) {
      const Impl::PlacedStatic& other = w.placed[s];
      if (!body_bounds[m].Overlaps(w.placed_bounds[s]) || allowed[other.body]) continue;
      for (size_t k = 0; k < mine.size(); ++k) {
        const Placed& p = shapes[begin[m] + k];
        if (p.bounds.Overlaps(w.placed_bounds[s]) &&
            ShapesCollide(mine[k], p.pose, *other.shape, other.pose)) {
          return report(w.moving[m].name, w.statics[other.body].id);
        }
      }
    }
  }
  for (const auto& [i, j] : w.moving_pairs) {
    if (!body_bounds[i].Overlaps(body_bounds[j])) continue;
    for (int a = begin[i]; a < begin[i + 1]; ++a) {
      for (int b = begin[j]; b < begin[j + 1]; ++b) {
        if (shapes[a].bounds.Overlaps(shapes[b].bounds) &&
            ShapesCollide(w.moving[i].shapes[a - begin[i]], shapes[a].pose,
                          w.moving[j].shapes[b - begin[j]], shapes[b].pose)) {
          return report(w.moving[i].name, w.moving[j].name);
        }
      }
    }
  }
  return false;
}

double CollisionWorld::StaticDistance(int index, const Eigen::Isometry3d& pose) const {
  const Impl& w = *impl_;
  if (index < 0 || index >= moving_count()) {
    throw std::out_of_range("CollisionWorld::StaticDistance: no moving body " +
                            std::to_string(index));
  }
  if (!pose.matrix().allFinite()) {
    throw std::invalid_argument("CollisionWorld::StaticDistance: pose is not finite");
  }
  double best = std::numeric_limits<double>::infinity();
  for (const Shape& shape : w.moving[index].shapes) {
    const Eigen::Isometry3d placed = pose * shape.origin;
    const Aabb bounds = shape.BoundsAt(placed, 0.0);
    for (const Impl::PlacedStatic& other : w.placed) {
      if (w.static_allowed[index][other.body]) continue;
      if (bounds.DistanceTo(other.shape->BoundsAt(other.pose, 0.0)) >= best) continue;
      best = std::min(best, ShapeDistance(shape, placed, *other.shape, other.pose));
      if (best <= 0.0) return 0.0;
    }
  }
  return best;
}

}  // namespace placewise::arm
