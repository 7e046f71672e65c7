// A robot arm from URDF (urdfdom): the serial chain from the base link to the tool centre
// point, its joint limits, the links' collision primitives, and a parallel gripper.
//
//   RobotModel robot = RobotModel::Panda();              // arm/robots/panda.urdf, built in
//   RobotModel mine = RobotModel::FromUrdfFile("my.urdf", {});
//   robot.set_base_pose(...);                            // where it stands in the table frame
//   Eigen::Isometry3d tcp = robot.ToolPose(q);           // table frame
//
// URDF conventions this expects (and checks, with errors that name the element):
// - one chain of revolute / prismatic / continuous joints from `base_link` (RobotOptions) to the
//   tool link (`tcp_link`, default "panda_tcp" or a link named "tcp"/"tool0"), fixed joints
//   anywhere on it;
// - gripper fingers: prismatic joints whose names are listed in RobotOptions::finger_joints (the
//   second may mimic the first); their upper limit is the opening of one finger;
// - link <collision> geometries: box, cylinder, sphere (meshes are rejected: "link X: mesh
//   collisions are not supported, use box/cylinder/sphere"). A cylinder whose <collision> has
//   name="capsule..." is treated as a capsule (URDF has no capsule element).
// - every link with collision geometry is moved only by chain joints and finger joints (a link
//   below any other moving joint is an error); joints above base_link are fixed or mount
//   joints (prismatic, revolute, continuous: a mobile base and a torso, mount_joints()).
//   Continuous joints get the limits [-pi, pi].
// Acceleration limits are not in URDF: RobotOptions::acceleration_scale × velocity limit.
//
// The TCP frame (Panda: panda_tcp, 0.1034 m beyond the hand's flange, between the fingertips):
// z is the approach direction (out of the hand towards the fingers), y the direction in which
// the fingers open. A top-down grasp is a TCP whose z is the table's -z. The Panda's collision
// links are panda_link0..7, panda_hand, panda_leftfinger and panda_rightfinger (links() order);
// its finger boxes reach 9 mm beyond the TCP along z.
//
// const member functions may be called from several threads at once.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include <placewise/arm/shapes.h>
#include <placewise/scene/polygon.h>

namespace placewise::arm {

struct RobotOptions {
  std::string base_link;  // empty: the URDF's root link
  std::string tcp_link;   // empty: "panda_tcp", "tcp" or "tool0", the first that exists
  std::vector<std::string> finger_joints;  // empty: prismatic joints named *finger_joint*
  double acceleration_scale = 2.0;         // a_max = scale * v_max per joint (1/s)
};

struct JointInfo {
  std::string name;
  bool prismatic = false;
  double lower = 0.0;
  double upper = 0.0;
  double max_velocity = 0.0;
  double max_acceleration = 0.0;
};

// One link with collision geometry, and which chain joint moves it.
struct LinkInfo {
  std::string name;
  std::vector<Primitive> collisions;  // in the link frame
  int parent_joint = -1;  // index into joints() of the nearest moving joint above it; -1: base
  bool finger = false;    // part of the gripper's fingers
};

class RobotModel {
 public:
  // Throws scene::InputError ("robot" field) naming what is wrong: unreadable file, XML error,
  // no chain from base to tcp, a joint without limits, a mesh collision, ...
  static RobotModel FromUrdfFile(const std::string& path, const RobotOptions& options = {});
  static RobotModel FromUrdfString(const std::string& xml, const RobotOptions& options = {},
                                   const std::string& source = "<string>");
  // The built-in 7-joint Franka-Panda-like arm with a parallel gripper.
  static RobotModel Panda();
  // The same arm on a mobile base with a torso lift (arm/robots/mobile_panda.urdf, built in):
  // mount joints base_x_joint, base_y_joint, base_yaw_joint (the base on the floor) and
  // torso_lift_joint (0 to 0.35 m); the arm's base is panda_link0.
  static RobotModel MobilePanda();

  RobotModel(const RobotModel&);
  RobotModel& operator=(const RobotModel&);
  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  ~RobotModel();

  const std::string& name() const;
  // The chain's moving joints, base to tip (7 for the Panda); fingers are not among them.
  const std::vector<JointInfo>& joints() const;
  int dof() const;
  Eigen::VectorXd lower() const;
  Eigen::VectorXd upper() const;
  Eigen::VectorXd max_velocity() const;
  Eigen::VectorXd max_acceleration() const;
  // A comfortable start configuration inside the limits: the Panda's "ready" pose
  // (0, -0.785, 0, -2.356, 0, 1.571, 0.785) when the chain is panda_joint1..7, else zero
  // clamped into the limits.
  Eigen::VectorXd home() const;
  void set_home(const Eigen::VectorXd& q);

  // Gripper: the total opening between the fingers, 0 .. max_opening (0.08 m for the Panda).
  double max_opening() const;
  // Length from the TCP back along its z axis to the fingers' base (how deep a grasp reaches).
  double finger_length() const;

  // The base link's pose in the table frame. Default for the Panda: on the −x edge of a 0.9 m
  // table, at (−0.40, 0, 0) facing +x — see DefaultBasePose.
  const Eigen::Isometry3d& base_pose() const;
  void set_base_pose(const Eigen::Isometry3d& pose);
  // A base mounted on the table top at the middle of the robot's side (−x edge) of a table of
  // `table_length` (x extent) metres, 5 cm in from the edge, facing +x. From there the Panda
  // reaches the whole table top of a 0.9 x 0.6 m table (arm_bench --reach); its base takes the
  // table's edge around it (BaseFootprint: a keepout for the placements). Mount it elsewhere
  // with set_base_pose (CLI: --base).
  static Eigen::Isometry3d DefaultBasePose(double table_length);
  // A mobile robot's mount: the prismatic and revolute joints between the URDF's root and
  // base_link (a planar base's x, y and yaw, a torso lift), root first; empty for a fixed arm.
  // Their values place the arm for whole motions (the executor chooses them per pick and
  // place); the planners never move them, and the links above base_link move with them only.
  const std::vector<JointInfo>& mount_joints() const;
  const Eigen::VectorXd& mount() const;
  // Sets the mount joints (within their limits, else std::invalid_argument) with the URDF's
  // root at `root_pose` in the table frame (a mobile base: the floor under it); base_pose()
  // follows.
  void set_mount(const Eigen::VectorXd& values, const Eigen::Isometry3d& root_pose);
  // The URDF root's pose in the table frame (base_pose() for a URDF rooted at its base_link).
  Eigen::Isometry3d root_pose() const;

  // Where the links that no joint moves (the Panda's panda_link0) stand, seen from above: the
  // convex hull of their collision primitives projected onto the table plane, table frame.
  // Empty when the base has no collision geometry.
  scene::Polygon2 BaseFootprint() const;

  // Forward kinematics, table frame. `q` has dof() entries (checked: std::invalid_argument).
  Eigen::Isometry3d ToolPose(const Eigen::VectorXd& q) const;
  // The geometric Jacobian of the TCP (rows: linear x y z, angular x y z), table frame.
  Eigen::MatrixXd Jacobian(const Eigen::VectorXd& q) const;
  // Every link with collision geometry, in links() order, at q with the given gripper opening
  // (clamped to 0 .. max_opening(); each of two fingers moves half of it).
  std::vector<Eigen::Isometry3d> LinkPoses(const Eigen::VectorXd& q, double opening) const;
  const std::vector<LinkInfo>& links() const;
  // Pairs (i < j) of links() indices whose contact is ignored, like MoveIt's "adjacent" and
  // "default" pairs: links of one rigid body (joined by fixed joints, e.g. panda_link7 and
  // panda_hand through the geometry-less panda_link8), links of two bodies joined by one moving
  // joint (parent/child, fingers and hand), and pairs that may overlap at home with the gripper
  // closed or open (the closed fingers touch). The home test is a conservative bounding-capsule
  // distance with a 1 cm margin (each primitive inside a capsule: exact for capsules and spheres),
  // so home is free of self-collision for any exact checker with padding below 1 cm.
  const std::vector<std::pair<int, int>>& allowed_self_contacts() const;

  // True when q is within the limits (with `tolerance`).
  bool WithinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;

  struct Impl;

 private:
  explicit RobotModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace placewise::arm
