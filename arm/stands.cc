#include <placewise/arm/stands.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace placewise::arm {
namespace {

constexpr double kPi = std::numbers::pi;

// The rectangle the base's centre drives on: `standoff` outside the table's edges. Positions on
// it are measured by arc length s, counter-clockwise from its (-x, -y) corner: the -x edge
// (facing +x), then +y (facing -y), +x (facing -x), -y (facing +y).
struct Track {
  double a = 0.0;  // half extents of the rectangle
  double b = 0.0;

  double Perimeter() const { return 4.0 * (a + b); }

  double S(const Stand& stand) const {
    const double dx[4] = {std::abs(stand.x + a), std::abs(stand.y - b), std::abs(stand.x - a),
                          std::abs(stand.y + b)};
    const int edge = static_cast<int>(std::min_element(dx, dx + 4) - dx);
    switch (edge) {
      case 0:
        return std::clamp(stand.y + b, 0.0, 2.0 * b);
      case 1:
        return 2.0 * b + std::clamp(stand.x + a, 0.0, 2.0 * a);
      case 2:
        return 2.0 * b + 2.0 * a + std::clamp(b - stand.y, 0.0, 2.0 * b);
      default:
        return 4.0 * b + 2.0 * a + std::clamp(a - stand.x, 0.0, 2.0 * a);
    }
  }

  // The corners in order of s: (-a, b) at s = 2b, (a, b), (a, -b), (-a, -b) at s = 0 (= P).
  Eigen::Vector2d Corner(int k) const {
    switch (((k % 4) + 4) % 4) {
      case 0:
        return {-a, -b};
      case 1:
        return {-a, b};
      case 2:
        return {a, b};
      default:
        return {a, -b};
    }
  }
  double CornerS(int k) const {
    const double s[4] = {0.0, 2.0 * b, 2.0 * b + 2.0 * a, 4.0 * b + 2.0 * a};
    return s[((k % 4) + 4) % 4];
  }
  // The heading that faces the table from edge e (0: -x edge, 1: +y, 2: +x, 3: -y).
  static double Facing(int e) {
    const double yaw[4] = {0.0, -kPi / 2, kPi, kPi / 2};
    return yaw[((e % 4) + 4) % 4];
  }
};

Track TrackOf(const Eigen::Vector2d& table_size, const StandOptions& options) {
  return {0.5 * table_size.x() + options.standoff, 0.5 * table_size.y() + options.standoff};
}

// `to` turned by whole turns to lie within π of `from`.
double Nearest(double from, double to) {
  return from + std::remainder(to - from, 2.0 * kPi);
}

}  // namespace

Eigen::VectorXd Stand::Mount() const {
  Eigen::VectorXd out(4);
  out << x, y, yaw, torso;
  return out;
}

Stand Stand::FromMount(const Eigen::VectorXd& mount) {
  return {mount[0], mount[1], mount[2], mount.size() > 3 ? mount[3] : 0.0};
}

Eigen::Isometry3d FloorPose(const StandOptions& options) {
  Eigen::Isometry3d floor = Eigen::Isometry3d::Identity();
  floor.translation().z() = -options.table_height;
  return floor;
}

Stand DefaultStand(const Eigen::Vector2d& table_size, const StandOptions& options) {
  return {-0.5 * table_size.x() - options.standoff, 0.0, 0.0, options.torso_levels.front()};
}

std::vector<Stand> StandsAround(const Eigen::Vector2d& table_size, const StandOptions& options) {
  const Track track = TrackOf(table_size, options);
  std::vector<Stand> out;
  const auto along = [&](double half, auto&& make) {
    const int n = static_cast<int>(std::floor(half / options.along_step + 1e-9));
    for (int k = -n; k <= n; ++k) {
      for (const double torso : options.torso_levels) make(k * options.along_step, torso);
    }
  };
  along(0.5 * table_size.y(), [&](double t, double torso) {
    out.push_back({-track.a, t, Track::Facing(0), torso});
  });
  along(0.5 * table_size.x(), [&](double t, double torso) {
    out.push_back({t, track.b, Track::Facing(1), torso});
  });
  along(0.5 * table_size.y(), [&](double t, double torso) {
    out.push_back({track.a, t, Track::Facing(2), torso});
  });
  along(0.5 * table_size.x(), [&](double t, double torso) {
    out.push_back({t, -track.b, Track::Facing(3), torso});
  });
  return out;
}

Eigen::Vector2d ArmBaseOf(const Stand& stand, const StandOptions& options) {
  return Eigen::Vector2d(stand.x, stand.y) +
         options.arm_forward * Eigen::Vector2d(std::cos(stand.yaw), std::sin(stand.yaw));
}

double DriveLength(const Stand& a, const Stand& b, const Eigen::Vector2d& table_size,
                   const StandOptions& options) {
  const Track track = TrackOf(table_size, options);
  const double d = std::abs(track.S(a) - track.S(b));
  return std::min(d, track.Perimeter() - d);
}

void OrderForTarget(std::vector<Stand>& stands, const Eigen::Vector3d& target,
                    const Stand& current, const Eigen::Vector2d& table_size,
                    const StandOptions& options) {
  std::vector<std::pair<double, Stand>> keyed;
  for (const Stand& s : stands) {
    const double reach = (target.head<2>() - ArmBaseOf(s, options)).norm();
    if (reach > options.max_reach) continue;
    const double key = std::abs(reach - options.comfortable_reach) +
                       options.drive_weight * DriveLength(current, s, table_size, options) +
                       0.01 * s.torso;
    keyed.push_back({key, s});
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& l, const auto& r) { return l.first < r.first; });
  stands.clear();
  for (const auto& [key, s] : keyed) stands.push_back(s);
}

std::vector<Eigen::VectorXd> DrivePath(const Stand& a, const Stand& b,
                                       const Eigen::Vector2d& table_size,
                                       const StandOptions& options) {
  const Track track = TrackOf(table_size, options);
  const double perimeter = track.Perimeter();
  const double sa = track.S(a);
  const double sb = track.S(b);
  double forward = sb - sa;
  if (forward < 0.0) forward += perimeter;
  const bool ahead = forward <= perimeter - forward;

  std::vector<Eigen::VectorXd> path;
  Stand at = a;
  path.push_back(at.Mount());
  if (b.torso != a.torso) {
    at.torso = b.torso;
    path.push_back(at.Mount());
  }
  // The corners passed on the way, in order, each a turn in place to face the next edge.
  const double travel = ahead ? forward : perimeter - forward;
  std::vector<std::pair<double, int>> corners;  // distance from a, corner index
  for (int k = 0; k < 4; ++k) {
    double d = ahead ? track.CornerS(k) - sa : sa - track.CornerS(k);
    if (d <= 1e-9) d += perimeter;
    if (d < travel - 1e-9) corners.push_back({d, k});
  }
  std::sort(corners.begin(), corners.end());
  for (const auto& [d, k] : corners) {
    const Eigen::Vector2d c = track.Corner(k);
    at.x = c.x();
    at.y = c.y();
    path.push_back(at.Mount());
    // Corner k joins edge k - 1 (before it in s) and edge k (after it).
    const int next_edge = ahead ? k : k - 1;
    at.yaw = Nearest(at.yaw, Track::Facing(next_edge));
    path.push_back(at.Mount());
  }
  at.x = b.x;
  at.y = b.y;
  at.yaw = Nearest(at.yaw, b.yaw);
  path.push_back(at.Mount());
  return path;
}

}  // namespace placewise::arm
