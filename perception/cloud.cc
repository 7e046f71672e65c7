// The PCL translation unit of perception/: cloud files, the voxel grid, the table plane and the
// clusters. Hulls come from scene::ConvexHull2 (CGAL), so no CGAL here.
#include <placewise/perception/cloud.h>
#include <placewise/perception/settle.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/PointIndices.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/scene/error.h>
#include <placewise/scene/limits.h>
#include <placewise/scene/mesh_io.h>
#include <placewise/scene/names.h>
#include <placewise/scene/polygon.h>
#include <placewise/scene/shape.h>
#include "scene/json_util.h"

namespace placewise::perception {
namespace {

using scene::InputError;
using Point = pcl::PointXYZRGB;
using Cloud = pcl::PointCloud<Point>;

// PCL prints its own errors for unreadable files; ours name the file instead.
class QuietPcl {
 public:
  QuietPcl() : level_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(level_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL level_;
};

std::string Extension(const std::string& path) {
  return scene::Lowercase(std::filesystem::path(path).extension().string());
}

// The bytes of a field of a PCL point (its type's size × its count, a count of 0 read as 1);
// 0 for a type PCL does not know.
std::uint64_t FieldBytes(const pcl::PCLPointField& field) {
  return std::uint64_t{pcl::getFieldSize(field.datatype)} * std::max<std::uint32_t>(field.count, 1);
}

// A header's number: decimal digits only (no sign), at most `max`.
std::optional<std::uint64_t> WholeNumber(const std::string& word, std::uint64_t max) {
  if (word.empty() || word.size() > 12) return std::nullopt;
  std::uint64_t value = 0;
  for (char c : word) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (value > max) return std::nullopt;
  return value;
}

// A header line's words, split at spaces, tabs and carriage returns.
std::vector<std::string> HeaderWords(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == '\r') {
      if (!word.empty()) words.push_back(std::move(word));
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) words.push_back(std::move(word));
  return words;
}

constexpr std::size_t kMaxHeaderBytes = 1u << 20;

// PCL's PCD header reader trusts the header's numbers: a negative SIZE (found by the fuzzer) made
// it allocate about 24 GB, an absurd one write past its buffer. So the header is read here first,
// as PCL reads it: a line's first word names it when it starts with a keyword, '#' lines are
// comments, and the header ends at the first other line (not at DATA: PCL reads a POINTS after
// it too, as the fuzzer found). Every SIZE must be 1, 2, 4 or 8 bytes, every COUNT 1 to 2^20,
// WIDTH, HEIGHT and POINTS whole numbers, and the points no more bytes than a file of its size
// can hold (a compressed body expands at most about 100 times). The problem, or nothing.
std::optional<std::string> PcdHeaderProblem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const auto file_bytes = static_cast<std::uint64_t>(std::filesystem::file_size(path));
  std::vector<std::uint64_t> sizes, counts;
  std::optional<std::uint64_t> width, height, points;
  std::string line;
  std::size_t header_bytes = 0;
  bool data = false;  // the lines after DATA are the body's, unless they start with a keyword
  while (std::getline(in, line)) {
    header_bytes += line.size() + 1;
    if (!data && header_bytes > kMaxHeaderBytes) return "the header is longer than 1 MiB";
    const std::vector<std::string> words = HeaderWords(line);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string& key = words[0];
    auto starts = [&](std::string_view name) { return key.compare(0, name.size(), name) == 0; };
    auto value = [&](std::uint64_t max) -> std::optional<std::uint64_t> {
      return words.size() < 2 ? std::nullopt : WholeNumber(words[1], max);
    };
    static constexpr std::string_view kKeywords[] = {"VERSION", "FIELDS", "COLUMNS", "SIZE",
                                                     "TYPE",    "COUNT",  "WIDTH",   "HEIGHT",
                                                     "VIEWPOINT", "POINTS", "DATA"};
    if (std::none_of(std::begin(kKeywords), std::end(kKeywords), starts)) break;
    data = data || starts("DATA");
    if (starts("SIZE") || starts("COUNT")) {
      const bool size = starts("SIZE");
      for (std::size_t i = 1; i < words.size(); ++i) {
        const auto n = WholeNumber(words[i], 1u << 20);
        if (size && (!n || (*n != 1 && *n != 2 && *n != 4 && *n != 8))) {
          return "SIZE " + scene::Printable(words[i], 20) + " of field " + std::to_string(i) +
                 " is not 1, 2, 4 or 8 bytes";
        }
        if (!size && (!n || *n == 0)) {
          return "COUNT " + scene::Printable(words[i], 20) + " of field " + std::to_string(i) +
                 " is not a whole number from 1 to 1048576";
        }
        (size ? sizes : counts).push_back(*n);
      }
    } else if (starts("WIDTH") || starts("HEIGHT") || starts("POINTS")) {
      const auto n = value((std::uint64_t{1} << 32) - 1);
      const std::string name = starts("WIDTH") ? "WIDTH" : starts("HEIGHT") ? "HEIGHT" : "POINTS";
      if (!n) {
        return name + " " + scene::Printable(words.size() < 2 ? "" : words[1], 20) +
               " is not a whole number of points";
      }
      (name == "WIDTH" ? width : name == "HEIGHT" ? height : points) = *n;
    }
  }
  std::uint64_t point_bytes = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    point_bytes += sizes[i] * (i < counts.size() ? counts[i] : 1);
  }
  const std::uint64_t n = std::max(points.value_or(0), width.value_or(0) * height.value_or(1));
  const std::uint64_t most = 100 * file_bytes + (1u << 16);
  if (point_bytes > 0 && n > most / point_bytes) {
    return "the header counts " + std::to_string(n) + " points of " + std::to_string(point_bytes) +
           " bytes, more than a file of " + std::to_string(file_bytes) + " bytes can hold";
  }
  return std::nullopt;
}

// A PLY cloud, read by placewise's own PLY reader (scene::ParsePlyPoints), not PCL's: PCL's
// trusted its header ("element vertex -2", found by the fuzzer, made it allocate about 48 GB),
// and its header parser reads memory it never wrote on some fuzzed files (valgrind). Ours checks
// every count against the bytes that follow before it allocates, and every value.
PointCloud ReadPlyCloud(const std::string& path) {
  constexpr std::uintmax_t kMaxCloudBytes = 1u << 30;
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error || !std::filesystem::is_regular_file(path, error)) {
    throw InputError("cloud", "cannot read a point cloud from '" + path + "': not a file");
  }
  if (size > kMaxCloudBytes) {
    throw InputError("cloud", "cannot read a point cloud from '" + path + "': it has " +
                                  std::to_string(size) + " bytes, more than the 1 GiB a cloud may have");
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.read(bytes.data(), static_cast<std::streamsize>(size))) {
    throw InputError("cloud", "cannot read a point cloud from '" + path + "'");
  }
  scene::PlyPoints ply;
  try {
    ply = scene::ParsePlyPoints(bytes, path);
  } catch (const InputError& e) {
    // ("mesh 'C.ply': the PLY header …": the reader's words, said of a cloud.)
    std::string why = e.message();
    const std::string own = "mesh '" + path + "': ";
    if (why.rfind(own, 0) == 0) why = why.substr(own.size());
    throw InputError("cloud", "cannot read a point cloud from '" + path + "': " + why);
  }
  PointCloud out;
  out.sensor_origin = ply.viewpoint.cast<double>();
  const auto n = static_cast<Eigen::Index>(ply.vertices.size());
  out.points.resize(3, n);
  for (Eigen::Index i = 0; i < n; ++i) out.points.col(i) = ply.vertices[static_cast<std::size_t>(i)];
  if (!ply.colors.empty()) {
    out.colors.resize(3, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      out.colors.col(i) = ply.colors[static_cast<std::size_t>(i)].cast<std::uint8_t>();
    }
  }
  return out;
}

// The smallest-area rectangle around a convex polygon: one of its sides lies on a hull edge.
struct Rectangle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();   // along the longer side
  Eigen::Vector2d extent = Eigen::Vector2d::Zero();  // longer side first
};

Rectangle MinAreaRectangle(const scene::Polygon2& hull) {
  Rectangle best;
  double best_area = std::numeric_limits<double>::infinity();
  const std::size_t n = hull.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % n] - hull[i];
    if (edge.norm() < 1e-12) continue;
    const Eigen::Vector2d u = edge.normalized();
    const Eigen::Vector2d v(-u.y(), u.x());
    double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
    for (const Eigen::Vector2d& p : hull) {
      u0 = std::min(u0, p.dot(u)), u1 = std::max(u1, p.dot(u));
      v0 = std::min(v0, p.dot(v)), v1 = std::max(v1, p.dot(v));
    }
    const double area = (u1 - u0) * (v1 - v0);
    if (area >= best_area) continue;
    best_area = area;
    best.center = 0.5 * (u0 + u1) * u + 0.5 * (v0 + v1) * v;
    if (u1 - u0 >= v1 - v0) {
      best.axis = u, best.extent = {u1 - u0, v1 - v0};
    } else {
      best.axis = v, best.extent = {v1 - v0, u1 - u0};
    }
  }
  if (n == 1) best.center = hull.front();
  return best;
}

double WrapHalfTurn(double angle) {
  while (angle > 0.5 * std::numbers::pi) angle -= std::numbers::pi;
  while (angle <= -0.5 * std::numbers::pi) angle += std::numbers::pi;
  return angle;
}

// Signed distance (approximate off the surface for elliptic shapes) from a point in the object
// frame to the primitive's surface.
double SurfaceDistance(scene::ShapeKind kind, const Eigen::Vector3d& size,
                       const Eigen::Vector3d& p) {
  const double h = 0.5 * size.z();
  switch (kind) {
    case scene::ShapeKind::kBox: {
      const Eigen::Vector3d q = (p - Eigen::Vector3d(0, 0, h)).cwiseAbs() - 0.5 * size;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case scene::ShapeKind::kCylinder: {
      const double rx = 0.5 * size.x(), ry = 0.5 * size.y();
      const double k0 = std::hypot(p.x() / rx, p.y() / ry);
      const double k1 = std::hypot(p.x() / (rx * rx), p.y() / (ry * ry));
      const double radial = k1 > 1e-12 ? k0 * (k0 - 1.0) / k1 : -std::min(rx, ry);
      const Eigen::Vector2d q(radial, std::abs(p.z() - h) - h);
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case scene::ShapeKind::kEllipsoid: {
      const Eigen::Vector3d r = 0.5 * size;
      const Eigen::Vector3d c = p - Eigen::Vector3d(0, 0, r.z());
      const double k0 = c.cwiseQuotient(r).norm();
      const double k1 = c.cwiseQuotient(r.cwiseProduct(r)).norm();
      return k1 > 1e-12 ? k0 * (k0 - 1.0) / k1 : -r.minCoeff();
    }
    case scene::ShapeKind::kMesh:
      break;
  }
  return 0.0;
}

// Fits the pose (x, y, yaw) of a primitive standing on the table to surface points (table frame)
// by Gauss–Newton with Huber weights; `fit_yaw` false keeps yaw (a round footprint).
Eigen::Vector3d FitPose(const scene::Shape& shape, const std::vector<Eigen::Vector3d>& points,
                        Eigen::Vector3d pose, bool fit_yaw) {
  constexpr double kHuber = 0.004;
  const int n = static_cast<int>(points.size());
  auto residuals = [&](const Eigen::Vector3d& x, Eigen::VectorXd& r) {
    const double c = std::cos(x.z()), s = std::sin(x.z());
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d d = points[i] - Eigen::Vector3d(x.x(), x.y(), 0.0);
      const Eigen::Vector3d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
      r[i] = SurfaceDistance(shape.kind, shape.size, local);
    }
  };
  auto cost = [&](const Eigen::VectorXd& r) {
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
      const double a = std::abs(r[i]);
      total += a < kHuber ? 0.5 * a * a : kHuber * (a - 0.5 * kHuber);
    }
    return total;
  };
  const int dims = fit_yaw ? 3 : 2;
  Eigen::VectorXd r(n), r_step(n);
  Eigen::MatrixXd jacobian(n, dims);
  residuals(pose, r);
  double current = cost(r);
  double lambda = 1e-3;
  for (int iteration = 0; iteration < 30; ++iteration) {
    for (int k = 0; k < dims; ++k) {
      const double step = k < 2 ? 1e-5 : 1e-4;
      Eigen::Vector3d plus = pose, minus = pose;
      plus[k] += step, minus[k] -= step;
      Eigen::VectorXd rp(n), rm(n);
      residuals(plus, rp);
      residuals(minus, rm);
      jacobian.col(k) = (rp - rm) / (2.0 * step);
    }
    Eigen::VectorXd w(n);
    for (int i = 0; i < n; ++i) {
      const double a = std::abs(r[i]);
      w[i] = a < kHuber ? 1.0 : kHuber / a;
    }
    const Eigen::MatrixXd jtw = jacobian.transpose() * w.asDiagonal();
    Eigen::MatrixXd normal = jtw * jacobian;
    const Eigen::VectorXd gradient = jtw * r;
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() += lambda * (normal.diagonal().array() + 1e-9).matrix();
      const Eigen::VectorXd delta = damped.ldlt().solve(-gradient);
      Eigen::Vector3d candidate = pose;
      candidate.head(dims) += delta;
      residuals(candidate, r_step);
      const double next = cost(r_step);
      if (next < current) {
        improved = true;
        const double gain = current - next;
        pose = candidate, r = r_step, current = next;
        lambda = std::max(lambda * 0.3, 1e-9);
        if (gain < 1e-12 * (1.0 + current) || delta.norm() < 1e-7) return pose;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  return pose;
}

// The catalog colour `rgb` comes closest to, under a brightness change (shading, exposure).
double ColorDistance(const Eigen::Vector3d& measured, const Eigen::Vector3d& reference) {
  const double denom = reference.squaredNorm();
  const double s = std::clamp(denom > 0.0 ? measured.dot(reference) / denom : 1.0, 0.8, 1.05);
  return (measured - s * reference).norm();
}

struct Measured {
  Eigen::Vector2d extent;  // long, short
  double height = 0.0;
  double fill = 1.0;  // hull area / rectangle area: 1 for boxes, π/4 for round footprints
  std::optional<Eigen::Vector3d> rgb;
};

// How well a class explains a cluster, in (0, 1]: a Gaussian of the root-mean-square of the
// normalised errors in size, height, roundness and colour. A camera sees only part of an object
// (its near side, or over a neighbour), so smaller than the model is more likely than larger.
double ClassScore(const Measured& m, const scene::CatalogEntry& entry,
                  const scene::Catalog& catalog) {
  const Eigen::Vector3d& size = entry.shape.size;
  const double long_side = std::max(size.x(), size.y());
  const double short_side = std::min(size.x(), size.y());
  auto z = [](double measured, double model, double sigma_small, double sigma_large) {
    const double e = measured - model;
    return e / (e < 0.0 ? sigma_small : sigma_large);
  };
  double sum = 0.0;
  int terms = 0;
  auto add = [&](double value, double weight) {
    sum += weight * value * value;
    terms += static_cast<int>(weight);
  };
  add(z(m.extent.x(), long_side, 0.006 + 0.15 * long_side, 0.006 + 0.05 * long_side), 1);
  add(z(m.extent.y(), short_side, 0.006 + 0.15 * short_side, 0.006 + 0.05 * short_side), 1);
  add(z(m.height, size.z(), 0.005 + 0.1 * size.z(), 0.005 + 0.04 * size.z()), 1);
  const double fill = entry.shape.kind == scene::ShapeKind::kBox ? 1.0 : std::numbers::pi / 4.0;
  add((m.fill - fill) / 0.08, 1);
  if (m.rgb) {
    const Eigen::Vector3d reference = catalog.ColorRgb(entry.color).cast<double>();
    add(ColorDistance(*m.rgb, reference) / 20.0, 2);
  }
  return std::exp(-0.5 * sum / terms);
}

std::string NearestColorName(const Eigen::Vector3d& rgb, const scene::Catalog& catalog) {
  std::string best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const std::string& name : catalog.color_names()) {
    const double d = ColorDistance(rgb, catalog.ColorRgb(name).cast<double>());
    if (d < best_distance) best_distance = d, best = name;
  }
  return best;
}

std::string UniqueId(const std::string& base, std::map<std::string, int>& used) {
  const int n = ++used[base];
  return n == 1 ? base : base + "_" + std::to_string(n);
}

Cloud FiniteCloud(const PointCloud& in, int& dropped) {
  Cloud out;
  out.reserve(in.size());
  const bool colors = in.has_colors();
  for (Eigen::Index i = 0; i < in.points.cols(); ++i) {
    const Eigen::Vector3f p = in.points.col(i);
    if (!p.allFinite()) continue;
    Point q;
    q.x = p.x(), q.y = p.y(), q.z = p.z();
    if (colors) {
      q.r = in.colors(0, i), q.g = in.colors(1, i), q.b = in.colors(2, i);
    } else {
      q.r = q.g = q.b = 0;
    }
    out.push_back(q);
  }
  dropped = static_cast<int>(in.size() - out.size());
  return out;
}

// Points of one cluster in the table frame.
struct Fragment {
  std::vector<Eigen::Vector3d> points;
  std::vector<scene::Point2> flat;
  std::vector<Eigen::Vector3d> colors;
  Eigen::Vector3d color_sum = Eigen::Vector3d::Zero();
  scene::Polygon2 hull;

  void Add(const Point& p) { Add(Eigen::Vector3d(p.x, p.y, p.z), Eigen::Vector3d(p.r, p.g, p.b)); }
  void Add(const Eigen::Vector3d& p, const Eigen::Vector3d& rgb) {
    points.push_back(p);
    flat.emplace_back(p.x(), p.y());
    colors.push_back(rgb);
    color_sum += rgb;
  }
  // Least distance from `others` to this footprint (≤ 0 inside).
  double Distance(const std::vector<scene::Point2>& others) const {
    double best = std::numeric_limits<double>::infinity();
    for (const scene::Point2& p : others)
      best = std::min(best, scene::PointSignedDistance(hull, p));
    return best;
  }
  void Absorb(Fragment& other) {
    points.insert(points.end(), other.points.begin(), other.points.end());
    flat.insert(flat.end(), other.flat.begin(), other.flat.end());
    colors.insert(colors.end(), other.colors.begin(), other.colors.end());
    color_sum += other.color_sum;
    hull = scene::ConvexHull2(flat);
    other = Fragment();
  }
};

std::vector<pcl::PointIndices> EuclideanClusters(const Cloud::Ptr& cloud,
                                                 const CloudOptions& options, int min_points) {
  std::vector<pcl::PointIndices> clusters;
  if (cloud->empty()) return clusters;
  pcl::search::KdTree<Point>::Ptr tree(new pcl::search::KdTree<Point>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<Point> extraction;
  extraction.setClusterTolerance(options.cluster_tolerance);
  extraction.setMinClusterSize(min_points);
  extraction.setMaxClusterSize(options.max_cluster_points);
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  extraction.extract(clusters);
  return clusters;
}

// A support with objects standing on its flat top.
struct Stack {
  Fragment support;
  double top = 0.0;
  std::vector<Fragment> above;
};

// Splits a fragment standing at `base` at the lowest flat top — a horizontal layer of points
// within plane_distance of one height — with points more than min_height above it that stand
// over it and are smaller than it. Those points, clustered, are the objects on the support.
std::optional<Stack> SplitAtFlatTop(const Fragment& fragment, double base,
                                    const CloudOptions& options) {
  constexpr double kBin = 0.002;
  double high = base;
  for (const Eigen::Vector3d& p : fragment.points) high = std::max(high, p.z());
  const int bins = static_cast<int>((high - base) / kBin) + 1;
  if (bins < 4) return std::nullopt;
  std::vector<int> histogram(static_cast<std::size_t>(bins), 0);
  for (const Eigen::Vector3d& p : fragment.points) {
    ++histogram[static_cast<std::size_t>(
        std::clamp(static_cast<int>((p.z() - base) / kBin), 0, bins - 1))];
  }
  const int half_band = std::max(1, static_cast<int>(0.5 * options.plane_distance / kBin));
  auto count = [&](int from, int to) {
    int sum = 0;
    for (int b = std::max(0, from); b <= std::min(bins - 1, to); ++b) {
      sum += histogram[static_cast<std::size_t>(b)];
    }
    return sum;
  };
  const int band = 2 * half_band + 1;
  for (int bin = 0; bin < bins; ++bin) {
    const double height = base + (bin + 0.5) * kBin;
    if (height < base + 0.01) continue;
    // A flat top is a spike in the heights: many points in one band, three times as many as in
    // the band beneath. Curved tops (fruit) rise smoothly.
    const int layer = count(bin - half_band, bin + half_band);
    if (layer < 30 || layer < 3 * count(bin - half_band - band, bin - half_band - 1)) continue;
    // The layer's peak, not its shoulder.
    if (bin + 1 < bins &&
        histogram[static_cast<std::size_t>(bin + 1)] > histogram[static_cast<std::size_t>(bin)]) {
      continue;
    }
    const double cut = height + options.min_height;
    std::vector<scene::Point2> layer_points;
    Stack stack;
    stack.top = height;
    Cloud::Ptr upper(new Cloud);
    for (std::size_t i = 0; i < fragment.points.size(); ++i) {
      const Eigen::Vector3d& p = fragment.points[i];
      if (std::abs(p.z() - height) <= half_band * kBin) layer_points.emplace_back(p.x(), p.y());
      if (p.z() <= cut) {
        stack.support.Add(p, fragment.colors[i]);
        continue;
      }
      Point q;
      q.getVector3fMap() = p.cast<float>();
      q.r = static_cast<std::uint8_t>(fragment.colors[i].x());
      q.g = static_cast<std::uint8_t>(fragment.colors[i].y());
      q.b = static_cast<std::uint8_t>(fragment.colors[i].z());
      upper->push_back(q);
    }
    if (static_cast<int>(upper->size()) < options.min_cluster_points) return std::nullopt;
    const scene::Polygon2 layer_hull = scene::ConvexHull2(layer_points);
    if (layer_hull.size() < 3) continue;
    // And a surface, filled with points: not the outline a band across side faces leaves, nor
    // the ring a band across a rounded top leaves.
    const double spacing = options.voxel_leaf > 0.0 ? options.voxel_leaf : 0.005;
    if (static_cast<double>(layer_points.size()) * spacing * spacing <
        0.3 * scene::Area(layer_hull)) {
      continue;
    }
    // What is above must stand over the support — its centre inside what the camera saw of it
    // (the support's far side may hide behind what stands on it) — else it is a taller
    // neighbour's. And be smaller than it: a band across an object's straight sides has the same
    // footprint above as below.
    stack.support.hull = scene::ConvexHull2(stack.support.flat);
    if (stack.support.hull.size() < 3) continue;
    std::vector<scene::Point2> upper_flat;
    for (const Point& q : *upper) upper_flat.emplace_back(q.x, q.y);
    const scene::Polygon2 upper_hull = scene::ConvexHull2(upper_flat);
    if (upper_hull.size() < 3 ||
        scene::PointSignedDistance(stack.support.hull, scene::Centroid(upper_hull)) > 0.0) {
      continue;
    }
    if (scene::Area(upper_hull) > 0.8 * scene::Area(stack.support.hull)) continue;
    // The support reaches at least under what stands on it: its footprint for the classes.
    std::vector<scene::Point2> under = stack.support.flat;
    under.insert(under.end(), upper_flat.begin(), upper_flat.end());
    stack.support.hull = scene::ConvexHull2(under);
    for (const pcl::PointIndices& indices :
         EuclideanClusters(upper, options, options.min_cluster_points)) {
      Fragment& part = stack.above.emplace_back();
      for (const int i : indices.indices) part.Add((*upper)[i]);
      part.hull = scene::ConvexHull2(part.flat);
    }
    if (stack.above.empty()) return std::nullopt;
    return stack;
  }
  return std::nullopt;
}

}  // namespace

void CloudOptions::Validate() const {
  auto positive = [](double value, const char* field) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw InputError(field, "must be finite and > 0, got " + scene::FormatNumber(value));
    }
  };
  if (!std::isfinite(voxel_leaf) || voxel_leaf < 0.0) {
    throw InputError("voxel_leaf",
                     "must be finite and ≥ 0, got " + scene::FormatNumber(voxel_leaf));
  }
  positive(plane_distance, "plane_distance");
  positive(cluster_tolerance, "cluster_tolerance");
  positive(max_height, "max_height");
  if (!std::isfinite(min_height) || min_height < 0.0 || min_height >= max_height) {
    throw InputError("min_height",
                     "must be in [0, max_height), got " + scene::FormatNumber(min_height));
  }
  if (plane_iterations < 1) throw InputError("plane_iterations", "must be ≥ 1");
  if (min_plane_points < 3) throw InputError("min_plane_points", "must be ≥ 3");
  if (min_cluster_points < 1 || max_cluster_points < min_cluster_points) {
    throw InputError("min_cluster_points", "need 1 ≤ min_cluster_points ≤ max_cluster_points");
  }
  if (!std::isfinite(min_score) || min_score < 0.0 || min_score > 1.0) {
    throw InputError("min_score", "must be in [0, 1], got " + scene::FormatNumber(min_score));
  }
  if (cloud_to_table && !cloud_to_table->matrix().allFinite()) {
    throw InputError("cloud_to_table", "must be finite");
  }
  if (!catalog) throw InputError("catalog", "must not be null");
}

CloudScene AnalyseCloud(const PointCloud& input, const CloudOptions& options,
                        const std::string& source) {
  options.Validate();
  const scene::Catalog& catalog = *options.catalog;
  if (input.size() == 0) throw InputError(source, "the cloud has no points");
  if (input.colors.cols() != 0 && !input.has_colors()) {
    throw InputError(source, "has " + std::to_string(input.colors.cols()) + " colours for " +
                                 std::to_string(input.size()) + " points");
  }
  CloudScene result;
  Cloud finite = FiniteCloud(input, result.dropped_points);
  if (finite.empty()) {
    throw InputError(
        source, "every one of its " + std::to_string(input.size()) + " points is NaN or infinite");
  }
  if (result.dropped_points > 0) {
    result.imported.warnings.push_back(
        source + ": dropped " + std::to_string(result.dropped_points) + " of " +
        std::to_string(input.size()) + " points that are NaN or infinite");
  }
  Cloud::Ptr cloud(new Cloud);
  if (options.voxel_leaf > 0.0) {
    pcl::VoxelGrid<Point> grid;
    grid.setInputCloud(finite.makeShared());
    const float leaf = static_cast<float>(options.voxel_leaf);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.filter(*cloud);
  } else {
    *cloud = std::move(finite);
  }

  pcl::SACSegmentation<Point> segmentation;
  segmentation.setOptimizeCoefficients(true);
  segmentation.setModelType(pcl::SACMODEL_PLANE);
  segmentation.setMethodType(pcl::SAC_RANSAC);
  segmentation.setDistanceThreshold(options.plane_distance);
  segmentation.setMaxIterations(options.plane_iterations);
  segmentation.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  if (cloud->size() >= 3) {
    QuietPcl quiet;
    segmentation.segment(inliers, coefficients);
  }
  result.plane_points = static_cast<int>(inliers.indices.size());
  if (result.plane_points < options.min_plane_points || coefficients.values.size() != 4) {
    throw InputError(source, "no table plane found: the largest plane has " +
                                 std::to_string(result.plane_points) + " of " +
                                 std::to_string(cloud->size()) +
                                 " points after the voxel filter, min_plane_points is " +
                                 std::to_string(options.min_plane_points) + " (plane_distance " +
                                 scene::FormatMetres(options.plane_distance) + ")");
  }

  // The table frame.
  Eigen::Isometry3d to_table = Eigen::Isometry3d::Identity();
  Eigen::Vector2d table_size;
  if (options.cloud_to_table) {
    to_table = *options.cloud_to_table;
    Eigen::Vector2d reach = Eigen::Vector2d::Zero();
    for (const int i : inliers.indices) {
      const Eigen::Vector3d p = to_table * (*cloud)[i].getVector3fMap().cast<double>();
      reach = reach.cwiseMax(p.head<2>().cwiseAbs());
    }
    table_size = 2.0 * reach;
  } else {
    Eigen::Vector3d normal(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    double offset = coefficients.values[3];
    const double length = normal.norm();
    normal /= length, offset /= length;
    // Towards the sensor; a sensor origin on the plane (a file without one, a cloud already in a
    // table frame) says nothing, and then the side with more points off the plane is up.
    double side = normal.dot(input.sensor_origin) + offset;
    if (std::abs(side) < options.min_height) {
      side = 0.0;
      for (const Point& p : *cloud) {
        const double d = normal.dot(p.getVector3fMap().cast<double>()) + offset;
        if (std::abs(d) > options.min_height) side += d > 0.0 ? 1.0 : -1.0;
      }
    }
    if (side < 0.0) normal = -normal, offset = -offset;
    const Eigen::Vector3d e1 = normal.unitOrthogonal();
    const Eigen::Vector3d e2 = normal.cross(e1);
    std::vector<scene::Point2> projected;
    projected.reserve(inliers.indices.size());
    for (const int i : inliers.indices) {
      const Eigen::Vector3d p = (*cloud)[i].getVector3fMap().cast<double>();
      projected.emplace_back(p.dot(e1), p.dot(e2));
    }
    const Rectangle table = MinAreaRectangle(scene::ConvexHull2(projected));
    const Eigen::Vector3d origin = -offset * normal + table.center.x() * e1 + table.center.y() * e2;
    Eigen::Vector3d x_axis = table.axis.x() * e1 + table.axis.y() * e2;
    if ((input.sensor_origin - origin).dot(x_axis) > 0.0) x_axis = -x_axis;
    Eigen::Matrix3d table_to_cloud;
    table_to_cloud.col(0) = x_axis;
    table_to_cloud.col(1) = normal.cross(x_axis);
    table_to_cloud.col(2) = normal;
    to_table.linear() = table_to_cloud.transpose();
    to_table.translation() = -(table_to_cloud.transpose() * origin);
    table_size = table.extent;
  }
  result.cloud_to_table = to_table;
  scene::Scene& scene = result.imported.scene;
  scene.table.size = table_size;

  // Points above the table, over it.
  Cloud::Ptr above(new Cloud);
  const Eigen::Affine3f to_table_f = to_table.cast<float>();
  const Eigen::Vector2d half = 0.5 * table_size + Eigen::Vector2d::Constant(0.02);
  for (const Point& p : *cloud) {
    Point q = p;
    q.getVector3fMap() = to_table_f * p.getVector3fMap();
    if (q.z > options.min_height && q.z < options.max_height && std::abs(q.x) <= half.x() &&
        std::abs(q.y) <= half.y()) {
      above->push_back(q);
    }
  }
  const std::vector<pcl::PointIndices> clusters = EuclideanClusters(above, options, 1);

  // Surfaces seen at a grazing angle come out as sparse strips that Euclidean clustering splits
  // off their object: a cluster whose points lie within the tolerance of a larger cluster's
  // footprint joins it. Fragments are kept until then, and only whole clusters must be large.
  std::vector<Fragment> fragments;
  for (const pcl::PointIndices& indices : clusters) {
    Fragment fragment;
    for (const int i : indices.indices) fragment.Add((*above)[i]);
    fragment.hull = scene::ConvexHull2(fragment.flat);
    fragments.push_back(std::move(fragment));
  }
  std::sort(fragments.begin(), fragments.end(),
            [](const Fragment& a, const Fragment& b) { return a.points.size() > b.points.size(); });
  for (std::size_t j = 1; j < fragments.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      if (fragments[i].points.empty() || fragments[i].hull.size() < 3) continue;
      if (fragments[i].Distance(fragments[j].flat) > options.cluster_tolerance) continue;
      fragments[i].Absorb(fragments[j]);
      break;
    }
  }

  std::map<std::string, int> used_ids;
  int unknown = 0;
  // One object from a fragment standing at height `base` (the table, or a support's top).
  auto make_object = [&](const Fragment& fragment, double base) {
    const std::vector<Eigen::Vector3d>& points = fragment.points;
    const Rectangle rectangle = MinAreaRectangle(fragment.hull);
    Measured measured;
    measured.extent = rectangle.extent;
    for (const Eigen::Vector3d& p : points) measured.height = std::max(measured.height, p.z());
    measured.height -= base;
    measured.fill = scene::Area(fragment.hull) / std::max(1e-12, rectangle.extent.prod());
    if (input.has_colors()) {
      measured.rgb = fragment.color_sum / static_cast<double>(points.size());
    }
    const scene::CatalogEntry* best = nullptr;
    double best_score = -1.0;
    for (const scene::CatalogEntry& entry : catalog.entries()) {
      const double score = ClassScore(measured, entry, catalog);
      if (score > best_score) best_score = score, best = &entry;
    }
    ClusterReport report;
    report.points = static_cast<int>(points.size());
    report.extent = measured.extent;
    report.height = measured.height;
    if (measured.rgb) report.rgb = measured.rgb->array().round().cast<int>().matrix();
    report.best_class = best ? best->class_id : "";
    report.score = best_score;
    const double axis_angle = std::atan2(rectangle.axis.y(), rectangle.axis.x());

    scene::Object object;
    if (best && best_score >= options.min_score) {
      object = scene::MakeObject(UniqueId(best->class_id, used_ids), best->class_id, catalog);
      const Eigen::Vector3d& size = object.shape.size;
      const double yaw =
          WrapHalfTurn(size.x() >= size.y() ? axis_angle : axis_angle - 0.5 * std::numbers::pi);
      Eigen::Vector3d pose(rectangle.center.x(), rectangle.center.y(), yaw);
      if (options.refine_pose && object.shape.kind != scene::ShapeKind::kMesh) {
        // A subsample keeps the fit fast on large objects; every point still shapes the hull.
        std::vector<Eigen::Vector3d> sample;
        const std::size_t stride = std::max<std::size_t>(1, points.size() / 800);
        for (std::size_t i = 0; i < points.size(); i += stride) {
          sample.push_back(points[i] - Eigen::Vector3d(0, 0, base));
        }
        const bool round = std::abs(size.x() - size.y()) < 0.005;
        const Eigen::Vector3d fitted = FitPose(object.shape, sample, pose, !round);
        // A fit that wanders off the cluster found a wrong minimum: keep the rectangle's pose.
        if ((fitted.head<2>() - pose.head<2>()).norm() < 0.05) pose = fitted;
      }
      object.position = Eigen::Vector3d(pose.x(), pose.y(), base);
      object.yaw = WrapHalfTurn(pose.z());
    } else {
      const std::string id = "unknown_" + std::to_string(++unknown);
      const bool round = measured.fill < 0.5 * (1.0 + std::numbers::pi / 4.0);
      const scene::Shape shape =
          round ? scene::Shape::Cylinder(0.25 * (measured.extent.x() + measured.extent.y()),
                                         measured.height)
                : scene::Shape::Box(measured.extent.x(), measured.extent.y(), measured.height);
      object = scene::MakeCustomObject(id, shape);
      object.position = Eigen::Vector3d(rectangle.center.x(), rectangle.center.y(), base);
      object.yaw = axis_angle;
      if (measured.rgb) object.color = NearestColorName(*measured.rgb, catalog);
      result.imported.warnings.push_back(
          id + ": no catalog class fits the cluster of " + std::to_string(report.points) +
          " points (" + scene::FormatMetres(measured.extent.x()) + " × " +
          scene::FormatMetres(measured.extent.y()) + ", " + scene::FormatMetres(measured.height) +
          " high; best " + report.best_class + ", score " + scene::FormatNumber(best_score) +
          "): kept as a custom " + (round ? "cylinder" : "box"));
    }
    report.id = object.id;
    report.class_id = object.class_id;
    result.clusters.push_back(report);
    scene.objects.push_back(std::move(object));
    return scene.objects.back().top();
  };
  // A cluster may be a support with objects on its flat top: split it there, the support first,
  // then what stands on it at the support's top height (the scene's rule for resting objects).
  std::function<void(const Fragment&, double, int)> add = [&](const Fragment& fragment, double base,
                                                              int depth) {
    if (static_cast<int>(fragment.points.size()) < options.min_cluster_points) return;
    if (fragment.hull.size() < 3) return;
    std::optional<Stack> stack;
    if (depth < 3) stack = SplitAtFlatTop(fragment, base, options);
    if (!stack) {
      make_object(fragment, base);
      return;
    }
    const double top = make_object(stack->support, base);
    // The support's model top, when it agrees with the measured one, so that the objects on it
    // rest on it exactly.
    const double rest = std::abs(top - stack->top) < 0.01 ? top : stack->top;
    for (const Fragment& upper : stack->above) add(upper, rest, depth + 1);
  };
  for (const Fragment& fragment : fragments) add(fragment, 0.0, 0);
  // Clusters of neighbours a few millimetres apart can overlap a little, or stand a hair off
  // their support: kept, snapped, and said.
  const std::vector<std::string> settled = Settle(result.imported.scene);
  result.imported.warnings.insert(result.imported.warnings.end(), settled.begin(), settled.end());
  return result;
}

PointCloud ReadPointCloud(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw InputError("cloud", "cloud file '" + path + "' does not exist");
  }
  const std::string extension = Extension(path);
  if (extension == ".ply") return ReadPlyCloud(path);
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int status = -1;
  int version = 0;
  // What PCL's readers return is used as it is, by their own body readers too: a header whose
  // SIZE is absurd (found by the fuzzer) made PCL's ASCII reader write past its buffer. Every
  // field must have a type of 1 to 8 bytes and at most 2^20 values, and lie within the point,
  // after the one before it; a point at most 1 MiB.
  auto fields_fit = [](const pcl::PCLPointCloud2& cloud) {
    std::uint64_t end = 0;
    for (const pcl::PCLPointField& field : cloud.fields) {
      if (FieldBytes(field) == 0 || field.count > (1u << 20) || field.offset < end) return false;
      end = std::uint64_t{field.offset} + FieldBytes(field);
    }
    return end <= cloud.point_step && cloud.point_step <= (1u << 20);
  };
  {
    QuietPcl quiet;
    try {
      if (extension == ".pcd") {
        if (const auto problem = PcdHeaderProblem(path)) {
          throw InputError("cloud", "cannot read a point cloud from '" + path + "': " + *problem);
        }
        pcl::PCDReader reader;
        // PCL's reader crashes on a file whose header has no fields: check the header first.
        int data_type = 0;
        unsigned int data_index = 0;
        status = reader.readHeader(path, blob, origin, orientation, version, data_type, data_index);
        if (status >= 0 && (blob.fields.empty() || !fields_fit(blob))) status = -1;
        if (status >= 0 && blob.width * blob.height > 0) {
          status = reader.read(path, blob, origin, orientation, version);
        }
      } else {
        throw InputError("cloud", "cloud file '" + path + "' is neither .pcd nor .ply");
      }
    } catch (const pcl::PCLException&) {
      status = -1;
    } catch (const InputError&) {
      throw;
    } catch (const std::exception&) {
      // PCL's header reader indexes its fields unchecked: a malformed header (found by the
      // fuzzer) throws std::out_of_range from inside it.
      status = -1;
    }
  }
  if (status < 0) throw InputError("cloud", "cannot read a point cloud from '" + path + "'");
  bool has_xyz[3] = {false, false, false};
  bool has_rgb = false;
  for (const pcl::PCLPointField& field : blob.fields) {
    if (field.name == "x") has_xyz[0] = true;
    if (field.name == "y") has_xyz[1] = true;
    if (field.name == "z") has_xyz[2] = true;
    if (field.name == "rgb" || field.name == "rgba") has_rgb = true;
  }
  if (!has_xyz[0] || !has_xyz[1] || !has_xyz[2]) {
    throw InputError("cloud", "'" + path + "' has no x, y, z fields");
  }
  // PCL converts what its reader returns as it is: a PCD with no POINTS line (found by the
  // fuzzer) gives no points, and the conversion takes the address of point 0 of an empty cloud;
  // a blob whose data holds fewer points than it counts would be read past the end. So every
  // field must fit in a point, every point in the data, and nothing is converted of no points.
  const std::uint64_t points = std::uint64_t{blob.width} * blob.height;
  for (const pcl::PCLPointField& field : blob.fields) {
    if (FieldBytes(field) == 0 || std::uint64_t{field.offset} + FieldBytes(field) > blob.point_step) {
      throw InputError("cloud", "'" + path + "': field '" + scene::Printable(field.name, 40) +
                                    "' does not fit in a point of " +
                                    std::to_string(blob.point_step) + " bytes");
    }
  }
  if (points > 0 && (blob.row_step < std::uint64_t{blob.width} * blob.point_step ||
                     blob.data.size() < std::uint64_t{blob.height} * blob.row_step)) {
    throw InputError("cloud", "'" + path + "': the header counts " + std::to_string(points) +
                                  " points, but the data holds " +
                                  std::to_string(blob.data.size()) + " bytes");
  }
  PointCloud out;
  out.sensor_origin = origin.head<3>().cast<double>();
  if (points == 0) {
    out.points.resize(3, 0);
    return out;
  }
  if (has_rgb) {
    Cloud cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    out.points.resize(3, static_cast<Eigen::Index>(cloud.size()));
    out.colors.resize(3, static_cast<Eigen::Index>(cloud.size()));
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Index c = static_cast<Eigen::Index>(i);
      out.points.col(c) = cloud[i].getVector3fMap();
      out.colors.col(c) << cloud[i].r, cloud[i].g, cloud[i].b;
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    out.points.resize(3, static_cast<Eigen::Index>(cloud.size()));
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      out.points.col(static_cast<Eigen::Index>(i)) = cloud[i].getVector3fMap();
    }
  }
  return out;
}

void WritePointCloud(const PointCloud& in, const std::string& path) {
  const std::string extension = Extension(path);
  if (extension != ".pcd" && extension != ".ply") {
    throw InputError("output", "cloud file '" + path + "' is neither .pcd nor .ply");
  }
  if (in.colors.cols() != 0 && !in.has_colors()) {
    throw InputError("cloud", "has " + std::to_string(in.colors.cols()) + " colours for " +
                                  std::to_string(in.size()) + " points");
  }
  int status = -1;
  QuietPcl quiet;
  auto save = [&](const auto& cloud) {
    if (extension == ".pcd") {
      status = cloud.empty() ? pcl::io::savePCDFileASCII(path, cloud)
                             : pcl::io::savePCDFileBinary(path, cloud);
    } else {
      status = pcl::io::savePLYFileBinary(path, cloud);
    }
  };
  const Eigen::Vector4f origin(static_cast<float>(in.sensor_origin.x()),
                               static_cast<float>(in.sensor_origin.y()),
                               static_cast<float>(in.sensor_origin.z()), 0.0f);
  try {
    if (in.has_colors()) {
      Cloud cloud;
      cloud.resize(in.size());
      for (std::size_t i = 0; i < in.size(); ++i) {
        const Eigen::Index c = static_cast<Eigen::Index>(i);
        cloud[i].getVector3fMap() = in.points.col(c);
        cloud[i].r = in.colors(0, c), cloud[i].g = in.colors(1, c), cloud[i].b = in.colors(2, c);
      }
      cloud.sensor_origin_ = origin;
      save(cloud);
    } else {
      pcl::PointCloud<pcl::PointXYZ> cloud;
      cloud.resize(in.size());
      for (std::size_t i = 0; i < in.size(); ++i) {
        cloud[i].getVector3fMap() = in.points.col(static_cast<Eigen::Index>(i));
      }
      cloud.sensor_origin_ = origin;
      save(cloud);
    }
  } catch (const pcl::PCLException&) {
    status = -1;
  }
  if (status < 0) throw InputError("output", "cannot write '" + path + "'");
}

CloudSource::CloudSource(std::string path, CloudOptions options)
    : path_(std::move(path)), options_(std::move(options)) {}

CloudSource::CloudSource(PointCloud cloud, CloudOptions options)
    : cloud_(std::move(cloud)), options_(std::move(options)) {}

std::string CloudSource::Describe() const {
  if (cloud_) return "cloud in memory (" + std::to_string(cloud_->size()) + " points)";
  return "cloud " + path_;
}

ImportedScene CloudSource::DoLoad() const {
  if (cloud_) return AnalyseCloud(*cloud_, options_, "cloud").imported;
  return AnalyseCloud(ReadPointCloud(path_), options_, path_).imported;
}

}  // namespace placewise::perception
