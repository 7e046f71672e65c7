#include <placewise/arm/motion_planner.h>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace placewise::arm {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// "1.0", "0.25": the time budget as a person would write it.
std::string Seconds(double s) {
  std::ostringstream out;
  out << s;
  std::string text = out.str();
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

void RequireSize(const Eigen::VectorXd& v, Eigen::Index n, const char* what, const char* where) {
  if (v.size() != n) {
    throw std::invalid_argument(std::string(where) + ": " + what + " has " +
                                std::to_string(v.size()) + " entries, expected " +
                                std::to_string(n));
  }
  if (!v.allFinite()) {
    throw std::invalid_argument(std::string(where) + ": " + what + " is not finite");
  }
}

bool WithinLimits(const Eigen::VectorXd& q, const Eigen::VectorXd& lower,
                  const Eigen::VectorXd& upper) {
  return (q.array() >= lower.array()).all() && (q.array() <= upper.array()).all();
}

void RequireKnownPlanner(const std::string& name) {
  if (name != "rrtconnect" && name != "prmstar" && name != "bitstar") {
    throw std::invalid_argument("unknown planner '" + name +
                                "': the planners are rrtconnect, prmstar and bitstar");
  }
}

ob::PlannerPtr MakePlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "prmstar") return std::make_shared<og::PRMstar>(si);
  if (name == "bitstar") return std::make_shared<og::BITstar>(si);
  return std::make_shared<og::RRTConnect>(si);
}

// OMPL seeds every RNG it creates (samplers, planners, the path simplifier) from one
// process-wide generator, which RNG::setSeed re-seeds even after the first RNG exists (it then
// logs an error, which the log level hides). Called before any OMPL object of a plan is made, it
// makes a plan repeat for the same seed and problem — as long as no other thread creates OMPL
// RNGs meanwhile.
void SeedOmpl(unsigned seed) {
  static std::once_flag quiet;
  // OMPL prints progress on stdout, which would interleave with the CLI's --json output.
  std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
  ompl::RNG::setSeed(seed == 0 ? 1 : seed);  // OMPL rejects 0
}

// Checks the states of the segment a→b at `steps` equal intervals (b included, a not),
// midpoints first: a blocked segment is usually found after a few checks.
bool SegmentValid(const Eigen::VectorXd& a, const Eigen::VectorXd& b, long steps,
                  const std::function<bool(const Eigen::VectorXd&)>& valid) {
  if (!valid(b)) return false;
  std::deque<std::pair<long, long>> open = {{0, steps}};
  Eigen::VectorXd q(a.size());
  while (!open.empty()) {
    const auto [lo, hi] = open.front();
    open.pop_front();
    if (hi - lo < 2) continue;
    const long mid = lo + (hi - lo) / 2;
    q = a + (b - a) * (static_cast<double>(mid) / static_cast<double>(steps));
    if (!valid(q)) return false;
    open.emplace_back(lo, mid);
    open.emplace_back(mid, hi);
  }
  return true;
}

void Simplify(og::PathSimplifier& simplifier, og::PathGeometric& path) {
  // Vertex reduction and shortcuts only: B-spline smoothing (part of OMPL's simplifyMax) adds
  // dozens of waypoints, and the time parameterisation stops at every waypoint.
  simplifier.reduceVertices(path);
  simplifier.collapseCloseVertices(path);
  for (int round = 0; round < 3 && simplifier.shortcutPath(path); ++round) {
  }
  simplifier.reduceVertices(path);
}

}  // namespace

JointPath PlanJointPath(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                        const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                        const std::function<bool(const Eigen::VectorXd&)>& valid,
                        const PlannerOptions& options) {
  const Clock::time_point t0 = Clock::now();
  constexpr const char* kWhere = "PlanJointPath";
  const Eigen::Index n = start.size();
  if (n == 0) throw std::invalid_argument("PlanJointPath: the configuration is empty");
  RequireSize(start, n, "start", kWhere);
  RequireSize(goal, n, "goal", kWhere);
  RequireSize(lower, n, "lower", kWhere);
  RequireSize(upper, n, "upper", kWhere);
  if ((lower.array() > upper.array()).any()) {
    throw std::invalid_argument("PlanJointPath: a lower joint limit exceeds its upper limit");
  }
  if (!valid) throw std::invalid_argument("PlanJointPath: no validity callback");
  if (!(options.time_limit_s > 0.0) || !std::isfinite(options.time_limit_s)) {
    throw std::invalid_argument("PlanJointPath: time_limit_s must be positive");
  }
  if (!(options.resolution > 0.0 && options.resolution <= 1.0)) {
    throw std::invalid_argument("PlanJointPath: resolution must be in (0, 1]");
  }
  RequireKnownPlanner(options.planner);

  JointPath result;
  auto finish = [&]() -> JointPath {
    result.planning_ms = MillisecondsSince(t0);
    return std::move(result);
  };
  if (!WithinLimits(start, lower, upper) || !valid(start)) {
    result.message = "start configuration is in collision or outside the joint limits";
    return finish();
  }
  if (!WithinLimits(goal, lower, upper) || !valid(goal)) {
    result.message = "goal configuration is in collision or outside the joint limits";
    return finish();
  }
  // OMPL's segment length: the resolution times the space's extent (its diagonal).
  const double extent = (upper - lower).norm();
  const double step = options.resolution * extent;
  if (options.try_direct && (step <= 0.0 || PathValid({start, goal}, valid, step))) {
    result.solved = true;
    result.waypoints = {start, goal};
    return finish();
  }

  SeedOmpl(options.seed);
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    bounds.setLow(static_cast<unsigned>(i), lower[i]);
    bounds.setHigh(static_cast<unsigned>(i), upper[i]);
  }
  space->setBounds(bounds);
  og::SimpleSetup setup(space);
  const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
  setup.setStateValidityChecker([&valid, n](const ob::State* state) {
    const double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(values, n);
    return valid(q);
  });
  si->setStateValidityCheckingResolution(options.resolution);
  ob::ScopedState<ob::RealVectorStateSpace> from(space), to(space);
  for (Eigen::Index i = 0; i < n; ++i) {
    from[static_cast<unsigned>(i)] = start[i];
    to[static_cast<unsigned>(i)] = goal[i];
  }
  setup.setStartAndGoalStates(from, to);
  // PRM* and BIT* would otherwise refine until the time limit: any path satisfies this
  // objective, so they stop at their first solution, which simplification then shortens.
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  setup.setOptimizationObjective(objective);
  setup.setPlanner(MakePlanner(options.planner, si));

  const double remaining = options.time_limit_s - MillisecondsSince(t0) / 1000.0;
  const ob::PlannerStatus status =
      remaining > 0.0 ? setup.solve(remaining) : ob::PlannerStatus(ob::PlannerStatus::TIMEOUT);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.message = "no collision-free path within " + Seconds(options.time_limit_s) + " s";
    return finish();
  }
  og::PathGeometric& path = setup.getSolutionPath();
  if (options.simplify) Simplify(*setup.getPathSimplifier(), path);
  result.waypoints.reserve(path.getStateCount());
  for (std::size_t k = 0; k < path.getStateCount(); ++k) {
    const double* values = path.getState(k)->as<ob::RealVectorStateSpace::StateType>()->values;
    result.waypoints.emplace_back(Eigen::Map<const Eigen::VectorXd>(values, n));
  }
  // The ends are the caller's configurations bit for bit, whatever OMPL copied.
  result.waypoints.front() = start;
  result.waypoints.back() = goal;
  result.solved = true;
  return finish();
}

bool PathValid(const std::vector<Eigen::VectorXd>& waypoints,
               const std::function<bool(const Eigen::VectorXd&)>& valid, double max_step) {
  if (!(max_step > 0.0) || !std::isfinite(max_step)) {
    throw std::invalid_argument("PathValid: max_step must be positive");
  }
  if (waypoints.empty()) return true;
  for (const Eigen::VectorXd& w : waypoints) {
    if (w.size() != waypoints.front().size()) {
      throw std::invalid_argument("PathValid: waypoints of different sizes");
    }
    if (!w.allFinite()) return false;
  }
  if (!valid(waypoints.front())) return false;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const Eigen::VectorXd& a = waypoints[i - 1];
    const Eigen::VectorXd& b = waypoints[i];
    const double largest = a.size() == 0 ? 0.0 : (b - a).cwiseAbs().maxCoeff();
    const long steps = std::max(1L, static_cast<long>(std::ceil(largest / max_step)));
    if (!SegmentValid(a, b, steps, valid)) return false;
  }
  return true;
}

Trajectory TimeParameterize(const std::vector<Eigen::VectorXd>& waypoints,
                            const Eigen::VectorXd& max_velocity,
                            const Eigen::VectorXd& max_acceleration, double dt) {
  constexpr const char* kWhere = "TimeParameterize";
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("TimeParameterize: dt must be positive");
  }
  Trajectory trajectory;
  if (waypoints.empty()) return trajectory;
  const Eigen::Index n = waypoints.front().size();
  for (const Eigen::VectorXd& w : waypoints) RequireSize(w, n, "a waypoint", kWhere);
  RequireSize(max_velocity, n, "max_velocity", kWhere);
  RequireSize(max_acceleration, n, "max_acceleration", kWhere);
  if ((max_velocity.array() <= 0.0).any() || (max_acceleration.array() <= 0.0).any()) {
    throw std::invalid_argument(
        "TimeParameterize: velocity and acceleration limits must be positive");
  }

  auto push = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    trajectory.times.push_back(t);
    trajectory.positions.push_back(q);
    trajectory.velocities.push_back(v);
  };
  // Grid times closer than this to a waypoint's time are dropped (the waypoint stands for them).
  const double tiny = 1e-9 * dt;
  double t0 = 0.0;
  push(0.0, waypoints.front(), Eigen::VectorXd::Zero(n));
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const Eigen::VectorXd& a = waypoints[i - 1];
    const Eigen::VectorXd& b = waypoints[i];
    const Eigen::VectorXd delta = b - a;
    const Eigen::VectorXd distance = delta.cwiseAbs();
    if (distance.maxCoeff() == 0.0) continue;
    // The segment as q = a + s·delta, s from 0 to 1 at rest on both ends: s inherits the tightest
    // joint's limits, so every joint stays within its own and all arrive together.
    double v = std::numeric_limits<double>::infinity();
    double acc = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j) {
      if (distance[j] == 0.0) continue;
      v = std::min(v, max_velocity[j] / distance[j]);
      acc = std::min(acc, max_acceleration[j] / distance[j]);
    }
    double ramp = v / acc;  // time to reach the cruise speed
    double duration = 1.0 / v + ramp;
    if (v * ramp >= 1.0) {  // no room to cruise: triangular profile
      ramp = std::sqrt(1.0 / acc);
      v = acc * ramp;
      duration = 2.0 * ramp;
    }
    auto sample = [&](double tau) {
      double s, ds;
      if (tau < ramp) {
        s = 0.5 * acc * tau * tau;
        ds = acc * tau;
      } else if (tau <= duration - ramp) {
        s = 0.5 * acc * ramp * ramp + v * (tau - ramp);
        ds = v;
      } else {
        const double r = std::max(duration - tau, 0.0);
        s = 1.0 - 0.5 * acc * r * r;
        ds = acc * r;
      }
      push(t0 + tau, a + s * delta, ds * delta);
    };
    const double t1 = t0 + duration;
    for (double k = std::ceil((t0 + tiny) / dt); k * dt < t1 - tiny; k += 1.0) {
      if (k * dt > t0 + tiny) sample(k * dt - t0);
    }
    push(t1, b, Eigen::VectorXd::Zero(n));
    t0 = t1;
  }
  return trajectory;
}

}  // namespace placewise::arm
