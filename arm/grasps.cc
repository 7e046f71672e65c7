#include <placewise/arm/grasps.h>

#include <algorithm>
#include <cmath>

#include <placewise/scene/catalog.h>

namespace placewise::arm {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d At(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = position;
  return pose;
}

// A top-down grasp turned about the object's z by `yaw`, tilted about the closing axis by `tilt`
// (positive: the approach leans along +x of the turned frame).
Grasp TopGrasp(const Eigen::Vector3d& point, double yaw, double tilt, double width,
               const std::string& kind) {
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d closing = turn * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d approach = Eigen::AngleAxisd(tilt, closing) * down;
  return {At(point, GraspFrame(approach, closing)), width, kind};
}

}  // namespace

Eigen::Matrix3d GraspFrame(const Eigen::Vector3d& approach, const Eigen::Vector3d& closing) {
  const Eigen::Vector3d z = approach.normalized();
  Eigen::Vector3d y = closing - closing.dot(z) * z;
  y.normalize();
  Eigen::Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

Eigen::Isometry3d ObjectPose(const Eigen::Vector3d& position, double yaw) {
  return At(position, Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix());
}

Eigen::Isometry3d ObjectPose(const scene::Object& object) {
  return ObjectPose(object.position, object.yaw);
}

std::vector<Grasp> GraspsFor(const scene::Object& object, double max_opening,
                             const GraspOptions& options) {
  std::vector<Grasp> out;
  if (!object.graspable) return out;
  auto fits = [&](double width) { return width + options.clearance <= max_opening; };
  const scene::CatalogEntry* entry =
      // A catalog object lying on its side: its annotated grasps are for the upright pose.
      object.is_custom() || object.lying ? nullptr
                                         : scene::Catalog::Builtin().Find(object.class_id);
  // A rounded body (a banana, a fruit) is held as well with the fingers turned a little about
  // the vertical: the hand's ends then swing clear of a neighbour beside the grasp.
  const bool rounded = object.shape.kind == scene::ShapeKind::kEllipsoid;
  if (entry) {
    for (const scene::GraspSpec& g : entry->grasps) {
      if (!fits(g.width)) continue;
      out.push_back({At(g.position, GraspFrame(g.approach, g.closing)), g.width, "annotated"});
    }
    const bool vertical_annotations = std::all_of(
        entry->grasps.begin(), entry->grasps.end(),
        [](const scene::GraspSpec& g) { return g.approach.normalized().z() < -0.99; });
    if (rounded && vertical_annotations && options.rounded_turn > 0.0) {
      for (const double turn : {options.rounded_turn, -options.rounded_turn}) {
        const Eigen::Matrix3d about_z =
            Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        for (const scene::GraspSpec& g : entry->grasps) {
          const double width = g.width / std::cos(turn);
          if (!fits(width)) continue;
          out.push_back(
              {At(g.position, GraspFrame(g.approach, about_z * g.closing)), width, "annotated"});
        }
      }
    }
  }
  const Eigen::Vector3d size = object.shape.size;
  const double height = object.height();
  const double sx = size.x();
  const double sy = size.y();
  // A disc is held at several turns; an elliptic footprint (a marker) only across its axes,
  // where parallel fingers hold it without twisting it, like a box.
  const bool round = object.shape.kind == scene::ShapeKind::kCylinder && object.model &&
                     object.model->rotation_invariant;
  const double grip_z =
      std::max({height * 0.5, height - options.finger_depth,
                std::min(height, options.fingertip_beyond_tcp + options.fingertip_clearance)});
  std::vector<double> tilts = {0.0};
  for (double t : options.tilts) {
    tilts.push_back(-t);
    tilts.push_back(t);
  }

  // Rims of plates and bowls: too wide to hold across, held by the edge.
  const bool dish = object.HasCategory("dish") || object.is_container();
  if (dish && !fits(std::min(sx, sy))) {
    const double radius = 0.5 * std::min(sx, sy);
    const double rim = 0.012;  // the rim the fingers close on
    const double z = std::max(0.5 * height, height - 0.008);
    for (int k = 0; k < 8; ++k) {
      const double angle = k * kPi / 4.0;
      const Eigen::Vector3d radial(std::cos(angle), std::sin(angle), 0.0);
      const Eigen::Vector3d point = radial * (radius - 0.5 * rim) + Eigen::Vector3d(0, 0, z);
      // Fingers close along the radial direction; the approach leans outwards when tilted.
      for (double tilt : tilts) {
        const Eigen::Vector3d tangent(-radial.y(), radial.x(), 0.0);
        const Eigen::Vector3d approach =
            Eigen::AngleAxisd(-tilt, tangent) * (-Eigen::Vector3d::UnitZ());
        out.push_back({At(point, GraspFrame(approach, radial)), rim, "rim"});
      }
    }
  }

  // Top-down, centred: across the narrower side of a box, at several turns for a round one.
  const Eigen::Vector3d centre(0.0, 0.0, grip_z);
  std::vector<std::pair<double, double>> turns;  // (yaw of the closing axis, width)
  if (round) {
    const double width = std::min(sx, sy);
    if (fits(width)) {
      for (int k = 0; k < 4; ++k) turns.emplace_back(k * kPi / 4.0, width);
    }
  } else {
    if (fits(sy)) turns.emplace_back(0.0, sy);        // closing along y
    if (fits(sx)) turns.emplace_back(kPi / 2.0, sx);  // closing along x
  }
  std::stable_sort(turns.begin(), turns.end(),
                   [](const auto& a, const auto& b) { return a.second < b.second; });
  // A flat object is also held as high as the fingertips still pass its middle by 2 mm: the hand
  // then clears a neighbour a few millimetres taller than the usual grasp would let it. That is
  // tried first: what it will be put down beside is not known at the pick.
  std::vector<Eigen::Vector3d> centres = {centre};
  const double high_z =
      std::min(height, 0.5 * height + options.fingertip_beyond_tcp - options.middle_overlap);
  if (high_z > grip_z + 0.001) centres.insert(centres.begin(), Eigen::Vector3d(0.0, 0.0, high_z));
  for (double tilt : tilts) {
    for (const Eigen::Vector3d& at : centres) {
      for (const auto& [yaw, width] : turns) {
        out.push_back(TopGrasp(at, yaw, tilt, width, "top"));
        // The same grasp turned half a turn: a different wrist configuration.
        out.push_back(TopGrasp(at, yaw + kPi, tilt, width, "top"));
      }
    }
  }

  // Side grasps for tall objects: horizontal approach, fingers across the narrower side, the
  // fingertips `finger_depth` past the near face (the palm stays clear of a deep object).
  if (height > options.tall_height) {
    for (int axis = 0; axis < 2; ++axis) {
      const double width = axis == 0 ? sy : sx;  // approaching along x closes along y
      const double depth = 0.5 * (axis == 0 ? sx : sy);
      if (!fits(width)) continue;
      for (double sign : {1.0, -1.0}) {
        const Eigen::Vector3d approach =
            axis == 0 ? Eigen::Vector3d(sign, 0, 0) : Eigen::Vector3d(0, sign, 0);
        const Eigen::Vector3d closing =
            axis == 0 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
        const double back = std::max(0.0, depth - options.finger_depth);
        const Eigen::Vector3d point = Eigen::Vector3d(0.0, 0.0, 0.55 * height) - back * approach;
        out.push_back({At(point, GraspFrame(approach, closing)), width, "side"});
      }
    }
  }
  return out;
}

void OrderForReach(std::vector<Grasp>& grasps, const Eigen::Isometry3d& object_pose,
                   const Eigen::Vector3d& shoulder, double wrist_offset, double comfortable) {
  auto wrist_distance = [&](const Grasp& g) {
    const Eigen::Isometry3d tcp = object_pose * g.tcp_in_object;
    const Eigen::Vector3d wrist = tcp.translation() - wrist_offset * tcp.linear().col(2);
    return (wrist - shoulder).norm();
  };
  if (grasps.empty() || wrist_distance(grasps.front()) <= comfortable) return;
  std::stable_sort(grasps.begin(), grasps.end(), [&](const Grasp& a, const Grasp& b) {
    return wrist_distance(a) < wrist_distance(b);
  });
}

}  // namespace placewise::arm
