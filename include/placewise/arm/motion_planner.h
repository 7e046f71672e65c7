// Joint-space motion planning with OMPL, and time parameterisation. OMPL stays in
// motion_planner.cc; the state validity is any callback (the executor checks limits and FCL).
// OMPL's console output is switched off (log level LOG_NONE) when a plan first runs OMPL.
//
//   JointPath path = PlanJointPath(start, goal, robot.lower(), robot.upper(), valid, {});
//   if (path.solved) Trajectory t = TimeParameterize(path.waypoints, vmax, amax);
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace placewise::arm {

struct PlannerOptions {
  std::string planner = "rrtconnect";  // rrtconnect | prmstar | bitstar
  double time_limit_s = 1.0;
  // Longest joint-space segment checked without intermediate states, as a fraction of the
  // state space's extent |upper - lower| (OMPL's longest valid segment fraction). Between two
  // checks a point at distance R from the joints moves up to about R · resolution · extent:
  // plan with a collision padding of at least half that.
  double resolution = 0.005;
  // OMPL's RNG seed, set before every solve: the same seed and problem give the same path
  // within and across processes for rrtconnect and bitstar, unless another thread uses OMPL at
  // the same time. prmstar is not repeatable (its roadmap grows in timed rounds beside a
  // solution-checking thread).
  unsigned seed = 1;
  // Vertex reduction and shortcutting after solving (no B-spline smoothing, which would add
  // many waypoints: TimeParameterize stops at each). PRM* and BIT* stop at their first
  // solution; this is what shortens it.
  bool simplify = true;
  // Try the straight joint-space line first: when it is valid, no sampling planner runs.
  bool try_direct = true;
};

struct JointPath {
  bool solved = false;
  std::vector<Eigen::VectorXd> waypoints;  // start first, goal last
  double planning_ms = 0.0;
  // Why not: "start configuration is in collision or outside the joint limits", "goal ...",
  // "no collision-free path within 1.0 s" (the time limit, exact solutions only).
  std::string message;
};

// Throws std::invalid_argument on mismatched sizes, non-finite values, lower > upper, a
// non-positive time limit, a resolution outside (0, 1] or an unknown planner name (listing the
// valid ones). planning_ms covers the checks, the solve and the simplification.
JointPath PlanJointPath(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                        const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                        const std::function<bool(const Eigen::VectorXd&)>& valid,
                        const PlannerOptions& options = {});

// Whether every state on the straight joint-space segments between consecutive waypoints is
// valid, checked every `max_step` radians (largest joint change); each segment's midpoints
// first, so a blocked one fails fast. An empty path is valid; a non-finite waypoint is not.
// Throws std::invalid_argument on a non-positive max_step or waypoints of different sizes.
bool PathValid(const std::vector<Eigen::VectorXd>& waypoints,
               const std::function<bool(const Eigen::VectorXd&)>& valid, double max_step = 0.01);

struct Trajectory {
  std::vector<double> times;                // seconds from the start, increasing
  std::vector<Eigen::VectorXd> positions;   // one per time
  std::vector<Eigen::VectorXd> velocities;  // one per time
  double duration() const { return times.empty() ? 0.0 : times.back(); }
};

// A time parameterisation through the waypoints within per-joint velocity and acceleration
// limits: each segment a synchronised trapezoidal (or triangular) profile that starts and ends
// at rest, sampled every `dt` seconds plus every waypoint. The samples stay on the straight
// segments (the path that was checked); repeated waypoints are passed once. Throws
// std::invalid_argument on size mismatches or non-positive limits or dt.
Trajectory TimeParameterize(const std::vector<Eigen::VectorXd>& waypoints,
                            const Eigen::VectorXd& max_velocity,
                            const Eigen::VectorXd& max_acceleration, double dt = 0.02);

}  // namespace placewise::arm
