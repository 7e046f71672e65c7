// The arm executor: carries out picks and places in a kinematic simulation of the robot at the
// table. Every motion is planned and checked — inverse kinematics for the grasp and the release
// pose, OMPL in joint space against the scene's collision geometry (FCL), straight tool lines
// for approach, lift, lowering and retreat, time-parameterised within the joint limits — and the
// scene changes as the arm moves: the held object follows the gripper and lands where it is
// released.
//
// It is an execution::Executor: the agent's tools drive it as they drive the immediate one.
//
//   MotionExecutor arm(RobotModel::Panda(), {});
//   execution::Outcome out = arm.Pick(scene, "011_banana");  // scene.held is the banana
//   out = arm.Place(scene, {0.1, 0.2, 0.0}, 0.3);           // the banana is back on the table
//   if (!out.ok()) out.reason;  // "011_banana is out of reach", "no collision-free path ..."
//   arm.trajectory();           // every motion, for --trajectory
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <placewise/arm/grasps.h>
#include <placewise/arm/kinematics.h>
#include <placewise/arm/motion_planner.h>
#include <placewise/arm/robot_model.h>
#include <placewise/arm/stands.h>
#include <placewise/execution/executor.h>
#include <placewise/scene/scene.h>

namespace placewise::arm {

struct ExecutorOptions {
  // OMPL: planner, time budget per motion, seed. Joint-space moves are checked every 0.2 % of
  // the joint space's diagonal (about 0.026 rad for the Panda) against shapes grown by
  // `transit_padding`, so nothing between two checks can touch (see motion_planner.h).
  PlannerOptions planner = [] {
    PlannerOptions p;
    p.resolution = 0.002;
    return p;
  }();
  double transit_padding = 0.01;  // m; straight tool lines (1 cm steps) use none
  IkOptions ik;
  GraspOptions grasps;
  double approach_distance = 0.10;  // pre-grasp / pre-place offset along the approach (m)
  double lift_height = 0.10;        // lift after grasping, raise before lowering (m)
  double table_thickness = 0.04;
  // Fault injection for evaluation, seeded: the chance that a grasped object slips out while it
  // is lifted (it falls back where it was).
  double grasp_slip_probability = 0.0;
  unsigned fault_seed = 1;
  int max_grasps = 16;  // grasp candidates tried per pick
  // A place the held object cannot be let go at as it is held (the fingers would meet a
  // neighbour) but could be held another way: it is put back where it was picked and taken
  // again by one of up to this many other straight-down grasps. 0: never.
  int regrasps = 4;
  // A mobile robot (mount joints x, y, yaw and a lift, as RobotModel::MobilePanda): where it
  // may stand, and whether it drives at all. It works from the stand it has while that stand
  // reaches; otherwise it tucks the arm, drives around the table to the best stand that does
  // (StandsAround, OrderForTarget) and works from there. With drive = false, or an arm without
  // a mount, the base stays where it is.
  StandOptions stands;
  bool drive = true;
  // How many of the best other stands Pick, Place, CanPick and CanPlace try, at most a third
  // of them on one edge of the table (a stand beyond these is neither comfortable nor near).
  int stands_checked = 12;
  // The gripper's closing and opening, recorded as motions of their own.
  double gripper_seconds = 0.5;
};

// One motion the robot made, time-parameterised: the arm moving ("arm"), the base driving
// ("drive": the arm tucked, the mount moving) or the gripper closing or opening ("gripper").
// Every sample carries the arm's joints, the mount (for a robot with one) and the opening.
struct Motion {
  std::string label;  // "pick 011_banana: approach", "drive to (-0.75, 0.20)"
  Trajectory trajectory;                // the arm's joints
  std::vector<Eigen::VectorXd> mount;   // per sample; empty for an arm without a mount
  std::vector<double> opening;          // per sample: the gripper's opening (m)
  std::string kind = "arm";
};

class MotionExecutor : public execution::Executor {
 public:
  MotionExecutor(RobotModel robot, ExecutorOptions options);

  // Picks object `id` of the scene (on the table or a support, nothing on it: the caller
  // checks). On success the object is scene.held. A mobile robot first drives to a stand that
  // reaches it, when its own does not.
  execution::Outcome Pick(scene::Scene& scene, const std::string& id) override;
  // Puts the held object down with its origin at `position` and the given yaw.
  execution::Outcome Place(scene::Scene& scene, const Eigen::Vector3d& position,
                           double yaw) override;
  // Whether object `id` could be picked where it stands: a grasp with a collision-free arm
  // configuration at it and at its pre-grasp (no path is planned).
  bool CanPick(const scene::Scene& scene, const std::string& id) const;
  // Whether the held object could be released at that pose: a grasp-compatible tool pose with a
  // collision-free IK solution there and above it (no path is planned). For the solver's accept.
  bool CanPlace(const scene::Scene& scene, const Eigen::Vector3d& position,
                double yaw) const override;
  std::string name() const override { return "arm " + robot_.name(); }

  // What configuration `q` touches in `scene` with the executor's current hand (what it
  // holds, how wide it is open): "" when nothing, else "panda_link5 would touch 003_cracker_box".
  std::string Collision(const scene::Scene& scene, const Eigen::VectorXd& q) const;

  const RobotModel& robot() const { return robot_; }
  // Whether the base drives (a mount of x, y, yaw and a lift, and options.drive); where it
  // stands; how often it drove and how far (metres along the table).
  bool mobile() const;
  Stand stand() const;
  int base_moves() const { return base_moves_; }
  double driven() const { return driven_; }
  // Places that took putting the object back and taking it another way.
  int regrasps() const { return regrasps_; }
  const Eigen::VectorXd& configuration() const { return q_; }
  double opening() const { return opening_; }
  const std::vector<Motion>& trajectory() const { return motions_; }
  // The grasp holding the object, in the object frame (set while something is held).
  const std::optional<Grasp>& held_grasp() const { return grasp_; }

  struct Plan;
  class StandGuard;
  struct Release {
    std::vector<Eigen::VectorXd> lower;    // from above the release down to it
    std::vector<Eigen::VectorXd> retreat;  // from the release back along the approach
    scene::Scene after;                    // the scene once the object stands there
    bool reachable = false;
  };

 private:
  // The same from the current stand only.
  // `only`: take it by that grasp (a regrasp), not the first that works.
  execution::Outcome PickHere(scene::Scene& scene, const std::string& id,
                              const Grasp* only = nullptr);
  execution::Outcome PlaceHere(scene::Scene& scene, const Eigen::Vector3d& position, double yaw);
  bool CanPickHere(const scene::Scene& scene, const std::string& id,
                   const Grasp* only = nullptr) const;
  bool CanPlaceHere(const scene::Scene& scene, const Eigen::Vector3d& position, double yaw) const;
  // The stands that might reach `target`, best first, the current one left out, at most
  // options.stands_checked of them (a third per edge).
  std::vector<Stand> StandsFor(const scene::Scene& scene, const Eigen::Vector3d& target) const;
  // Tucks the arm (home) and drives to `to` around the table, every sample checked; records
  // the motions. False, having moved nothing, when the arm cannot tuck or the way is blocked.
  bool DriveTo(const scene::Scene& scene, const Stand& to, std::string* why);
  // Whether `reaches` holds from some other stand for `target` (the mount put back after).
  bool ReachesFromAnotherStand(const scene::Scene& scene, const Eigen::Vector3d& target,
                               const std::function<bool()>& reaches) const;
  // Drives to the best other stand where `reaches` holds and does `work` there (up to three
  // stands while the work finds no path); unreachable, naming `what`, when none will do.
  execution::Outcome FromAnotherStand(scene::Scene& scene, const Eigen::Vector3d& target,
                                      const std::function<bool()>& reaches,
                                      const std::function<execution::Outcome()>& work,
                                      const std::string& what);
  void SetStand(const Stand& stand) const;
  // A motion of the arm at the current stand and opening; the gripper moving to `opening` at q.
  void Record(std::string label, Trajectory trajectory);
  void RecordGripper(std::string label, const Eigen::VectorXd& q, double opening);
  std::optional<Release> PlanRelease(
      const scene::Scene& scene, Plan& carry, const Grasp& grasp, const Eigen::Vector3d& position,
      double turn, const std::function<void(int, const std::string&)>& failed) const;
  // Whether the held object, held by `grasp` (fingers at `opening`), can be let go at the place.
  bool ReleasesWith(const scene::Scene& scene, const Grasp& grasp, double opening,
                    const Eigen::Vector3d& position, double yaw) const;
  // Another grasp that lets it go there, when it can also be put back where it was picked.
  std::optional<Grasp> RegraspFor(const scene::Scene& scene, const Eigen::Vector3d& position,
                                  double yaw) const;
  execution::Outcome Regrasp(scene::Scene& scene, const Grasp& other,
                             const Eigen::Vector3d& position, double yaw);
  JointPath Transit(Plan& plan, const Eigen::VectorXd& from, const Eigen::VectorXd& to) const;
  Eigen::Vector3d Shoulder() const;
  void Limit(std::vector<Grasp>& grasps, const Eigen::Isometry3d& object_pose) const;
  Plan LiftWorld(const scene::Scene& scene, const scene::Object& object) const;
  Plan CarryWorld(const scene::Scene& scene) const;
  Plan CarryWorld(const scene::Scene& scene, const Grasp& grasp, double opening) const;

  // Mutable: the const reach checks try other stands (and put the mount back).
  mutable RobotModel robot_;
  ExecutorOptions options_;
  IkSolver ik_;
  // Makes the grasp match what the scene says is held: an object held from the start (a scene
  // file's "held", or after a session's :undo) is taken to be held by its first grasp.
  void Adopt(const scene::Scene& scene) const;

  Eigen::VectorXd q_;
  // How the hand holds the object: a cache of Adopt, hence mutable.
  mutable double opening_;
  mutable std::optional<Grasp> grasp_;
  mutable std::string held_id_;
  // Where the held object stood when it was picked (for a regrasp).
  struct Origin {
    Eigen::Vector3d position;
    double yaw = 0.0;
  };
  std::optional<Origin> origin_;
  bool regrasping_ = false;
  int regrasps_ = 0;
  std::vector<Motion> motions_;
  std::mt19937 faults_;
  int base_moves_ = 0;
  double driven_ = 0.0;
};

}  // namespace placewise::arm
