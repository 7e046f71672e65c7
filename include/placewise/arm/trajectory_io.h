// The arm's motions as a JSON document (`--trajectory T.json`), and the tool-centre path they
// trace (for `placewise render --trajectory`).
//
//   {"robot": "mobile_panda", "joint_names": ["panda_joint1", ...],
//    "mount_joint_names": ["base_x_joint", "base_y_joint", "base_yaw_joint", "torso_lift_joint"],
//    "max_opening": 0.08, "duration": 12.3,
//    "motions": [{"label": "pick 011_banana: approach", "kind": "arm", "start": 1.9,
//                 "times": [0.0, 0.02, ...], "positions": [[q1..q7], ...],
//                 "mount": [[x, y, yaw, lift], ...], "opening": [0.06, ...]}, ...]}
//
// Times within a motion start at 0; `start` is when the motion begins (they run back to back).
// `kind` is "arm" (the arm moves), "drive" (the base drives, the arm tucked: `mount` changes) or
// "gripper" (the fingers close on a grasp or open at a release: `opening` changes). `mount` (for
// a robot with mount joints) and `opening` (the total gap between the fingers, each of the two
// finger joints at half of it) are given per sample.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include <placewise/arm/executor.h>
#include <placewise/arm/robot_model.h>

namespace placewise::arm {

std::string TrajectoryJson(const RobotModel& robot, const std::vector<Motion>& motions);

// Reads a document written by TrajectoryJson; throws scene::InputError naming the field.
// `joint_names` must match the robot's joints.
std::vector<Motion> ParseTrajectoryJson(const std::string& text, const RobotModel& robot,
                                        const std::string& source = "trajectory");

// The TCP positions (table frame) along every motion, in order.
std::vector<Eigen::Vector3d> ToolPath(const RobotModel& robot, const std::vector<Motion>& motions);

}  // namespace placewise::arm
