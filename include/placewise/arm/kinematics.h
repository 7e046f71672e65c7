// Inverse kinematics and straight-line tool motions for a RobotModel.
//
//   IkSolver ik(robot);
//   std::vector<Eigen::VectorXd> qs = ik.Solve(target, current);   // nearest to current first
//   std::optional<JointPath> down = CartesianLine(robot, ik, q, target, valid);
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <vector>

#include <placewise/arm/robot_model.h>

namespace placewise::arm {

struct IkOptions {
  // Many short descents beat a few long ones: a converging descent needs ~15 evaluations, one
  // that needs hundreds is usually stuck near a joint limit. 40 x 50 solves 99.99 % of random
  // reachable Panda poses.
  int seeds = 40;                    // random restarts after the current configuration
  int max_iterations = 50;           // pose evaluations per seed
  double position_tolerance = 2e-4;  // m
  double angle_tolerance = 2e-3;     // rad
  unsigned seed = 1;                 // of the random restarts (deterministic)
  int max_solutions = 4;             // stop after this many distinct solutions
};

// Damped least squares (Levenberg-Marquardt) on RobotModel::Jacobian, clamped to the joint
// limits at every step; `current` is the first seed, then options.seeds uniform random ones.
// `robot` is borrowed and must outlive the solver.
class IkSolver {
 public:
  // Throws std::invalid_argument on non-positive tolerances, iterations or max_solutions, or
  // negative seeds.
  explicit IkSolver(const RobotModel& robot, IkOptions options = {});

  // Joint configurations within the limits that put the TCP at `target` (table frame), nearest
  // (joint-space distance) to `current` first; empty when none was found. Deterministic.
  std::vector<Eigen::VectorXd> Solve(const Eigen::Isometry3d& target,
                                     const Eigen::VectorXd& current) const;
  // One descent from `seed` only, no restarts: for small moves (the steps of CartesianLine), where
  // the answer should stay on the seed's branch. nullopt when it does not converge.
  std::optional<Eigen::VectorXd> SolveLocal(const Eigen::Isometry3d& target,
                                            const Eigen::VectorXd& seed) const;

  const RobotModel& robot() const { return robot_; }
  const IkOptions& options() const { return options_; }

 private:
  const RobotModel& robot_;
  IkOptions options_;
};

// Position and angle error between two poses.
double PositionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double AngleError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

// A joint path that moves the TCP on a straight line from ToolPose(start) to `target` with the
// orientation interpolated (slerp), in steps of at most `step` metres / 0.05 rad, each
// configuration found by IK seeded with the previous one (so the path stays continuous: no joint
// jumps more than 0.2 rad per step), every configuration passing `valid`. The path starts with
// `start` itself (which must pass `valid` too) and ends at `target`. nullopt when any step
// fails. Throws std::invalid_argument on a wrong-sized start or a non-positive step.
std::optional<std::vector<Eigen::VectorXd>> CartesianLine(
    const RobotModel& robot, const IkSolver& ik, const Eigen::VectorXd& start,
    const Eigen::Isometry3d& target, const std::function<bool(const Eigen::VectorXd&)>& valid,
    double step = 0.01);

}  // namespace placewise::arm
