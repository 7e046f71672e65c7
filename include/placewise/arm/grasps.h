// Grasps: where the tool centre point goes to hold an object, in the object frame (origin at the
// bottom centre of its box, z up). From the catalog's annotations where it has them, otherwise
// generated from the shape: top-down centred for small objects, from the side for tall ones, on
// the rim for plates and bowls, each also tilted towards and away from the robot so the far end
// of the table stays reachable. Grasps the gripper cannot open wide enough for are dropped.
//
//   for (const Grasp& g : GraspsFor(*scene.Find("011_banana"), robot.max_opening()))
//     Eigen::Isometry3d tcp = ObjectPose(object) * g.tcp_in_object;
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include <placewise/scene/scene.h>

namespace placewise::arm {

struct Grasp {
  // The TCP in the object frame: z = the approach direction, y = the closing direction.
  Eigen::Isometry3d tcp_in_object = Eigen::Isometry3d::Identity();
  double width = 0.0;  // what the fingers close on (m)
  std::string kind;    // "annotated", "top", "side", "rim"
};

struct GraspOptions {
  double finger_depth = 0.03;  // how far the fingertips reach below the object's top (m)
  // How far the fingertips reach beyond the TCP along the approach (the Panda's: 9 mm), and
  // the gap they keep above the table or the support: a flat object (scissors, a marker) is
  // held higher on its sides rather than with the fingers in the table.
  double fingertip_beyond_tcp = 0.009;
  double fingertip_clearance = 0.003;
  // A flat object's grasps are also tried as high as the fingertips still reach this far past
  // its middle (m).
  double middle_overlap = 0.002;
  double clearance = 0.004;    // open this much wider than the object (2 mm a side)
  double tall_height = 0.12;   // objects taller than this are also grasped from the side
  // rad: the tilted variants of top and rim grasps (each both ways), for reaching far.
  std::vector<double> tilts = {0.5, 1.0};
  // rad: annotated top grasps of a rounded body (an ellipsoid: fruit) are also tried turned
  // this much each way about the vertical, closing a little wider (width / cos).
  double rounded_turn = 0.5;
};

// The object's pose in the table frame: its position (bottom centre) turned by its yaw.
Eigen::Isometry3d ObjectPose(const scene::Object& object);
Eigen::Isometry3d ObjectPose(const Eigen::Vector3d& position, double yaw);

// Candidate grasps, best first, every one with width + clearance ≤ max_opening. Empty when the
// object is too large to grasp or not graspable.
std::vector<Grasp> GraspsFor(const scene::Object& object, double max_opening,
                             const GraspOptions& options = {});

// The grasps reordered for an arm whose shoulder is at `shoulder` (table frame) when the object
// is far: those that leave the wrist nearest the shoulder first (the wrist sits `wrist_offset`
// behind the TCP along the approach). Within `comfortable` of the shoulder the order stays.
void OrderForReach(std::vector<Grasp>& grasps, const Eigen::Isometry3d& object_pose,
                   const Eigen::Vector3d& shoulder, double wrist_offset = 0.21,
                   double comfortable = 0.7);

// A TCP frame from an approach direction and a closing direction (made perpendicular).
Eigen::Matrix3d GraspFrame(const Eigen::Vector3d& approach, const Eigen::Vector3d& closing);

}  // namespace placewise::arm
