#include "cli/common.h"

#include <cmath>

#include <placewise/arm/stands.h>
#include <placewise/arm/trajectory_io.h>
#include <placewise/scene/error.h>
#include <placewise/scene/polygon.h>

namespace placewise::cli {

std::vector<Eigen::Vector2d> TopDownToolPath(const arm::RobotModel& robot,
                                             const std::vector<arm::Motion>& motions) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector3d& p : arm::ToolPath(robot, motions)) out.push_back(p.head<2>());
  return out;
}

arm::RobotModel LoadRobot(const std::string& urdf, const scene::Scene& scene,
                          const std::vector<double>& base, bool fixed_base) {
  if (!base.empty() && (base.size() != 3 || !std::isfinite(base[0]) ||
                        !std::isfinite(base[1]) || !std::isfinite(base[2]))) {
    throw scene::InputError("base", "needs three numbers: X,Y,YAW (metres, radians)");
  }
  arm::RobotModel robot = urdf.empty()
                              ? (fixed_base ? arm::RobotModel::Panda() : arm::RobotModel::MobilePanda())
                              : arm::RobotModel::FromUrdfFile(urdf);
  if (!fixed_base && robot.mount_joints().size() == 4) {
    const arm::StandOptions options;
    arm::Stand stand = arm::DefaultStand(scene.table.size, options);
    if (!base.empty()) stand = {base[0], base[1], base[2], options.torso_levels.front()};
    robot.set_mount(stand.Mount(), arm::FloorPose(options));
    // The base stands beside the table, never over its top.
    const scene::Polygon2 footprint = robot.BaseFootprint();
    const scene::Polygon2 top = scene::RectanglePolygon(-0.5 * scene.table.size,
                                                        0.5 * scene.table.size);
    if (!footprint.empty() && scene::SignedDistance(footprint, top) < 0.0) {
      throw scene::InputError(
          "base", "the mobile base at (" + Fixed(stand.x, 2) + ", " + Fixed(stand.y, 2) +
                      ") stands over the table top; give a place beside the table (its centre " +
                      "at least 0.30 m outside an edge), or --fixed-base for an arm on the table");
    }
    return robot;
  }
  if (robot.mount_joints().size() > 0) {
    throw scene::InputError("robot", "the URDF has " + std::to_string(robot.mount_joints().size()) +
                                         " mount joints; a mobile robot needs four (x, y, yaw, "
                                         "lift), and --fixed-base a URDF without them");
  }
  Eigen::Isometry3d pose = arm::RobotModel::DefaultBasePose(scene.table.size.x());
  if (!base.empty()) {
    pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(base[0], base[1], 0.0);
    pose.linear() = Eigen::AngleAxisd(base[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  robot.set_base_pose(pose);
  return robot;
}

}  // namespace placewise::cli
