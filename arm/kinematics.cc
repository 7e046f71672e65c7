#include <placewise/arm/kinematics.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace placewise::arm {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Radians count like this many metres in the least-squares cost: about the distance from the
// wrist to the TCP, so that a turn of the hand and the motion of the TCP it causes weigh alike.
constexpr double kAngleWeight = 0.2;
// Longest joint-space step of one iteration (rad or m): the linearisation is not trusted
// further.
constexpr double kMaxStep = 0.5;
constexpr double kInitialDamping = 1e-3;
constexpr double kMinDamping = 1e-9;
// Damping beyond which no step decreases the error any more: a local minimum, give up the seed.
constexpr double kMaxDamping = 1e6;
constexpr double kDuplicateDistance = 1e-3;
constexpr double kMaxJointJump = 0.2;    // rad per CartesianLine step
constexpr double kLineAngleStep = 0.05;  // rad per CartesianLine step

void CheckSize(const RobotModel& robot, const Eigen::VectorXd& q, const char* what) {
  if (q.size() != robot.dof()) {
    throw std::invalid_argument(std::string(what) + ": the configuration has " +
                                std::to_string(q.size()) + " entries, the robot has " +
                                std::to_string(robot.dof()) + " joints");
  }
}

// Translation error, then the rotation vector that turns `current` into `target`, both in the
// table frame (as the Jacobian's rows).
Vector6d PoseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  Vector6d e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd turn(target.linear() * current.linear().transpose());
  e.tail<3>() = turn.angle() * turn.axis();
  return e;
}

double Cost(const Vector6d& e) {
  return e.head<3>().squaredNorm() + kAngleWeight * kAngleWeight * e.tail<3>().squaredNorm();
}

// Levenberg-Marquardt from `q` with the joints clamped to their limits: a joint at a limit that
// the step would push further is held for that step (its column removed), so the others take up
// the motion.
std::optional<Eigen::VectorXd> Descend(const RobotModel& robot, const IkOptions& options,
                                       const Eigen::Isometry3d& target, Eigen::VectorXd q) {
  const Eigen::VectorXd lower = robot.lower();
  const Eigen::VectorXd upper = robot.upper();
  const int n = robot.dof();
  q = q.cwiseMax(lower).cwiseMin(upper);
  Vector6d e = PoseError(target, robot.ToolPose(q));
  double cost = Cost(e);
  double damping = kInitialDamping;
  Vector6d weights;
  weights << 1.0, 1.0, 1.0, kAngleWeight, kAngleWeight, kAngleWeight;

  int evaluations = 0;
  while (evaluations < options.max_iterations) {
    if (e.head<3>().norm() <= options.position_tolerance &&
        e.tail<3>().norm() <= options.angle_tolerance) {
      return q;
    }
    const Eigen::MatrixXd jacobian = weights.asDiagonal() * robot.Jacobian(q);
    const Vector6d residual = weights.asDiagonal() * e;
    const Eigen::MatrixXd jtj = jacobian.transpose() * jacobian;
    const Eigen::VectorXd jte = jacobian.transpose() * residual;

    auto step = [&](const std::vector<bool>& held) {
      Eigen::MatrixXd h = jtj;
      Eigen::VectorXd g = jte;
      for (int i = 0; i < n; ++i) {
        if (!held[i]) continue;
        h.row(i).setZero();
        h.col(i).setZero();
        g[i] = 0.0;
      }
      h.diagonal().array() += damping;
      Eigen::VectorXd dq = h.ldlt().solve(g);
      const double norm = dq.norm();
      if (norm > kMaxStep) dq *= kMaxStep / norm;
      return dq;
    };

    bool accepted = false;
    while (!accepted && evaluations < options.max_iterations) {
      std::vector<bool> held(n, false);
      Eigen::VectorXd dq = step(held);
      bool any_held = false;
      for (int i = 0; i < n; ++i) {
        if ((q[i] <= lower[i] && dq[i] < 0.0) || (q[i] >= upper[i] && dq[i] > 0.0)) {
          held[i] = true;
          any_held = true;
        }
      }
      if (any_held) dq = step(held);
      const Eigen::VectorXd candidate = (q + dq).cwiseMax(lower).cwiseMin(upper);
      const Vector6d candidate_error = PoseError(target, robot.ToolPose(candidate));
      const double candidate_cost = Cost(candidate_error);
      ++evaluations;
      if (candidate_cost < cost) {
        q = candidate;
        e = candidate_error;
        cost = candidate_cost;
        damping = std::max(damping * 0.2, kMinDamping);
        accepted = true;
      } else {
        damping *= 10.0;
        if (damping > kMaxDamping) return std::nullopt;
      }
    }
  }
  if (e.head<3>().norm() <= options.position_tolerance &&
      e.tail<3>().norm() <= options.angle_tolerance) {
    return q;
  }
  return std::nullopt;
}

}  // namespace

IkSolver::IkSolver(const RobotModel& robot, IkOptions options) : robot_(robot), options_(options) {
  if (options_.seeds < 0 || options_.max_iterations < 1 || options_.max_solutions < 1 ||
      !(options_.position_tolerance > 0.0) || !(options_.angle_tolerance > 0.0)) {
    throw std::invalid_argument(
        "IkOptions: seeds must be >= 0, max_iterations and max_solutions >= 1, tolerances > 0");
  }
}

std::optional<Eigen::VectorXd> IkSolver::SolveLocal(const Eigen::Isometry3d& target,
                                                    const Eigen::VectorXd& seed) const {
  CheckSize(robot_, seed, "IkSolver::SolveLocal");
  return Descend(robot_, options_, target, seed);
}

std::vector<Eigen::VectorXd> IkSolver::Solve(const Eigen::Isometry3d& target,
                                             const Eigen::VectorXd& current) const {
  CheckSize(robot_, current, "IkSolver::Solve");
  std::vector<Eigen::VectorXd> solutions;
  auto keep = [&](std::optional<Eigen::VectorXd> q) {
    if (!q) return;
    for (const Eigen::VectorXd& known : solutions) {
      if ((known - *q).norm() <= kDuplicateDistance) return;
    }
    solutions.push_back(std::move(*q));
  };

  keep(Descend(robot_, options_, target, current));
  const Eigen::VectorXd lower = robot_.lower();
  const Eigen::VectorXd span = robot_.upper() - lower;
  // The raw 32-bit outputs of mt19937 are specified by the standard (its distributions are
  // not), so the seeds are the same with every standard library.
  std::mt19937 random(options_.seed);
  for (int s = 0; s < options_.seeds; ++s) {
    if (static_cast<int>(solutions.size()) >= options_.max_solutions) break;
    Eigen::VectorXd seed(robot_.dof());
    for (int i = 0; i < robot_.dof(); ++i) {
      const double u = (static_cast<double>(random()) + 0.5) / 4294967296.0;
      seed[i] = lower[i] + u * span[i];
    }
    keep(Descend(robot_, options_, target, seed));
  }
  std::stable_sort(solutions.begin(), solutions.end(),
                   [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
                     return (a - current).squaredNorm() < (b - current).squaredNorm();
                   });
  if (static_cast<int>(solutions.size()) > options_.max_solutions) {
    solutions.resize(options_.max_solutions);
  }
  return solutions;
}

double PositionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

double AngleError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::Quaterniond(a.linear()).angularDistance(Eigen::Quaterniond(b.linear()));
}

std::optional<std::vector<Eigen::VectorXd>> CartesianLine(
    const RobotModel& robot, const IkSolver& ik, const Eigen::VectorXd& start,
    const Eigen::Isometry3d& target, const std::function<bool(const Eigen::VectorXd&)>& valid,
    double step) {
  CheckSize(robot, start, "CartesianLine");
  if (!(step > 0.0)) throw std::invalid_argument("CartesianLine: step must be positive");
  if (!valid(start)) return std::nullopt;

  const Eigen::Isometry3d from = robot.ToolPose(start);
  const int steps =
      std::max({1, static_cast<int>(std::ceil(PositionError(from, target) / step - 1e-9)),
                static_cast<int>(std::ceil(AngleError(from, target) / kLineAngleStep - 1e-9))});
  const Eigen::Quaterniond from_rotation(from.linear());
  const Eigen::Quaterniond to_rotation(target.linear());

  std::vector<Eigen::VectorXd> path = {start};
  path.reserve(steps + 1);
  auto small_jump = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return (a - b).cwiseAbs().maxCoeff() <= kMaxJointJump;
  };
  for (int i = 1; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = (1.0 - t) * from.translation() + t * target.translation();
    pose.linear() = from_rotation.slerp(t, to_rotation).toRotationMatrix();

    const Eigen::VectorXd& previous = path.back();
    std::optional<Eigen::VectorXd> next = ik.SolveLocal(pose, previous);
    if (!next || !small_jump(*next, previous)) {
      // The local descent wandered off the branch (near a singularity, say): take the nearest
      // of the global solutions that is still a small move.
      next.reset();
      for (Eigen::VectorXd& q : ik.Solve(pose, previous)) {
        if (small_jump(q, previous)) {
          next = std::move(q);
          break;
        }
      }
    }
    if (!next || !valid(*next)) return std::nullopt;
    path.push_back(std::move(*next));
  }
  return path;
}

}  // namespace placewise::arm
