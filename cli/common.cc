#include "cli/common.h"

#include <cmath>

#include <placewise/arm/trajectory_io.h>
#include <placewise/scene/error.h>

namespace placewise::cli {

std::vector<Eigen::Vector2d> TopDownToolPath(const arm::RobotModel& robot,
                                             const std::vector<arm::Motion>& motions) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector3d& p : arm::ToolPath(robot, motions)) out.push_back(p.head<2>());
  return out;
}

arm::RobotModel LoadRobot(const std::string& urdf, const scene::Scene& scene,
                          const std::vector<double>& base) {
  arm::RobotModel robot =
      urdf.empty() ? arm::RobotModel::Panda() : arm::RobotModel::FromUrdfFile(urdf);
  Eigen::Isometry3d pose = arm::RobotModel::DefaultBasePose(scene.table.size.x());
  if (!base.empty()) {
    if (base.size() != 3 || !std::isfinite(base[0]) || !std::isfinite(base[1]) ||
        !std::isfinite(base[2])) {
      throw scene::InputError("base", "needs three numbers: X,Y,YAW (metres, radians)");
    }
    pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(base[0], base[1], 0.0);
    pose.linear() = Eigen::AngleAxisd(base[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  robot.set_base_pose(pose);
  return robot;
}

}  // namespace placewise::cli
