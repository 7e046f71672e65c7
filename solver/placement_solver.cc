#include "solver/placement_solver.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlopt.hpp>
#include <numbers>

#include "scene/names.h"

namespace placewise::solver {
namespace {

using constraints::PlacementProblem;
using constraints::Pose2;
using constraints::Verification;
using scene::Point2;

constexpr double kPi = std::numbers::pi;

struct Candidate {
  Pose2 pose;
  double score = 0.0;  // penalised objective
};

double Halton(int index, int base) {
  double f = 1.0;
  double r = 0.0;
  for (int i = index; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

// Wraps a yaw into [preferred − period/2, preferred + period/2).
double WrapYaw(double yaw, const PlacementProblem& problem) {
  const double period = problem.yaw_period();
  const double low = problem.preferred_yaw() - 0.5 * period;
  double wrapped = std::fmod(yaw - low, period);
  if (wrapped < 0.0) wrapped += period;
  return low + wrapped;
}

bool ArePosesDistinct(const Pose2& a, const Pose2& b, const PlacementProblem& problem) {
  const double turn = std::abs(WrapYaw(a.yaw - b.yaw + problem.preferred_yaw(), problem) - problem.preferred_yaw());
  return std::hypot(a.x - b.x, a.y - b.y) > 0.01 || turn > 0.15;
}

// Ceres functor over the problem's residuals, for a fixed set of nearby obstacles.
struct PlacementCost {
  const PlacementProblem* problem;
  const std::vector<int>* active;

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    problem->Residuals(parameters[0][0], parameters[0][1], parameters[1][0], *active, residuals);
    return true;
  }
};

class Searcher {
 public:
  Searcher(const PlacementProblem& problem, const PlacementSolver::Options& options, SolveStats* stats)
      : problem_(problem), options_(options), stats_(stats) {}

  // The yaw search interval (a single value when the yaw is fixed).
  double YawLow() const { return problem_.yaw_fixed() ? problem_.preferred_yaw() : problem_.preferred_yaw() - 0.5 * problem_.yaw_period(); }
  double YawHigh() const { return problem_.yaw_fixed() ? problem_.preferred_yaw() : problem_.preferred_yaw() + 0.5 * problem_.yaw_period(); }

  Candidate Score(const Pose2& pose) {
    ++stats_->seeds;
    return {pose, problem_.Penalized(pose)};
  }

  std::vector<Candidate> Seeds() {
    std::vector<Candidate> out;
    for (const Pose2& anchor : problem_.Anchors()) out.push_back(Score(anchor));
    const scene::Box2& box = problem_.centroid_box();
    for (int i = 1; i <= options_.samples; ++i) {
      const Point2 centroid(box.min.x() + Halton(i, 2) * (box.max.x() - box.min.x()),
                            box.min.y() + Halton(i, 3) * (box.max.y() - box.min.y()));
      const double yaw = YawLow() + Halton(i, 5) * (YawHigh() - YawLow());
      const Point2 origin = problem_.OriginFor(centroid, yaw);
      out.push_back(Score({origin.x(), origin.y(), yaw}));
    }
    return out;
  }

  std::optional<Candidate> Global() {
    if (options_.global_evaluations <= 0) return std::nullopt;
    const bool with_yaw = !problem_.yaw_fixed();
    const unsigned dimension = with_yaw ? 3 : 2;
    const scene::Box2 box = problem_.OriginBox();
    nlopt::opt opt(nlopt::GN_DIRECT_L, dimension);
    std::vector<double> low = {box.min.x(), box.min.y()};
    std::vector<double> high = {box.max.x(), box.max.y()};
    if (with_yaw) {
      low.push_back(YawLow());
      high.push_back(YawHigh());
    }
    // DIRECT needs a box with volume.
    for (unsigned i = 0; i < dimension; ++i) {
      if (high[i] - low[i] < 1e-9) high[i] = low[i] + 1e-9;
    }
    opt.set_lower_bounds(low);
    opt.set_upper_bounds(high);
    opt.set_maxeval(options_.global_evaluations);
    struct Data {
      Searcher* self;
      bool with_yaw;
    } data{this, with_yaw};
    opt.set_min_objective(
        [](unsigned, const double* x, double*, void* raw) {
          auto* d = static_cast<Data*>(raw);
          ++d->self->stats_->global_evaluations;
          const Pose2 pose{x[0], x[1], d->with_yaw ? x[2] : d->self->problem_.preferred_yaw()};
          return d->self->problem_.Penalized(pose);
        },
        &data);
    std::vector<double> x(dimension);
    for (unsigned i = 0; i < dimension; ++i) x[i] = 0.5 * (low[i] + high[i]);
    double best = 0.0;
    try {
      opt.optimize(x, best);
    } catch (const std::exception&) {
      // Budget and round-off stops still leave the best point found in x.
    }
    const Pose2 pose{x[0], x[1], with_yaw ? x[2] : problem_.preferred_yaw()};
    return Candidate{pose, problem_.Penalized(pose)};
  }

  Pose2 Refine(const Pose2& start) {
    ++stats_->refinements;
    double xy[2] = {start.x, start.y};
    double yaw[1] = {start.yaw};
    const double reach = options_.refine_radius + problem_.object().model->radius + problem_.options().clearance +
                         problem_.options().weights.wedge_range;
    const std::vector<int> active = problem_.ObstaclesNear(Point2(start.x, start.y), reach + problem_.object().model->centroid.norm());
    auto* cost = new ceres::DynamicAutoDiffCostFunction<PlacementCost, 4>(new PlacementCost{&problem_, &active});
    cost->AddParameterBlock(2);
    cost->AddParameterBlock(1);
    cost->SetNumResiduals(problem_.ResidualCount(static_cast<int>(active.size())));
    ceres::Problem::Options problem_options;
    ceres::Problem ceres_problem(problem_options);
    ceres_problem.AddResidualBlock(cost, nullptr, xy, yaw);
    const scene::Box2 box = problem_.OriginBox();
    for (int i = 0; i < 2; ++i) {
      const double value = i == 0 ? start.x : start.y;
      const double low = std::max(i == 0 ? box.min.x() : box.min.y(), value - options_.refine_radius);
      const double high = std::min(i == 0 ? box.max.x() : box.max.y(), value + options_.refine_radius);
      ceres_problem.SetParameterLowerBound(xy, i, std::min(low, value));
      ceres_problem.SetParameterUpperBound(xy, i, std::max(high, value));
    }
    if (problem_.yaw_fixed()) ceres_problem.SetParameterBlockConstant(yaw);
    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::DENSE_QR;
    solver_options.max_num_iterations = options_.ceres_iterations;
    solver_options.logging_type = ceres::SILENT;
    solver_options.minimizer_progress_to_stdout = false;
    solver_options.num_threads = 1;
    solver_options.function_tolerance = 1e-9;
    solver_options.gradient_tolerance = 1e-12;
    solver_options.parameter_tolerance = 1e-9;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &ceres_problem, &summary);
    stats_->ceres_iterations += static_cast<int>(summary.iterations.size());
    return {xy[0], xy[1], problem_.yaw_fixed() ? problem_.preferred_yaw() : WrapYaw(yaw[0], problem_)};
  }

  // The best `count` candidates that are pairwise distinct.
  std::vector<Candidate> Distinct(std::vector<Candidate> candidates, int count) const {
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
    std::vector<Candidate> out;
    for (const Candidate& c : candidates) {
      if (static_cast<int>(out.size()) >= count) break;
      bool distinct = true;
      for (const Candidate& o : out) distinct = distinct && ArePosesDistinct(c.pose, o.pose, problem_);
      if (distinct) out.push_back(c);
    }
    return out;
  }

  // Dense search of the feasible box: least violation first.
  std::vector<Candidate> Dense() {
    stats_->fallback = true;
    const scene::Box2& box = problem_.centroid_box();
    std::vector<double> yaws;
    if (problem_.yaw_fixed()) {
      yaws.push_back(problem_.preferred_yaw());
    } else {
      const int count = std::max(1, static_cast<int>(std::lround(options_.fallback_yaws * problem_.yaw_period() / (2 * kPi))));
      for (int i = 0; i < count; ++i) yaws.push_back(YawLow() + problem_.yaw_period() * i / count);
    }
    double step = options_.fallback_step;
    const Point2 extent = box.extent();
    constexpr double kMaxPoses = 300000.0;
    const double poses = (extent.x() / step + 1) * (extent.y() / step + 1) * yaws.size();
    if (poses > kMaxPoses) step *= std::sqrt(poses / kMaxPoses);
    std::vector<Candidate> out;
    for (double yaw : yaws) {
      for (double cx = box.min.x(); cx <= box.max.x() + 1e-12; cx += step) {
        for (double cy = box.min.y(); cy <= box.max.y() + 1e-12; cy += step) {
          const Point2 origin = problem_.OriginFor(Point2(cx, cy), yaw);
          const Pose2 pose{origin.x(), origin.y(), yaw};
          out.push_back({pose, problem_.Violation(pose)});
        }
      }
    }
    return out;
  }

 private:
  const PlacementProblem& problem_;
  const PlacementSolver::Options& options_;
  SolveStats* stats_;
};

std::string NoSpaceReason(const constraints::Constraint& c, const std::string& object) {
  using constraints::Relation;
  switch (c.relation) {
    case Relation::kOnTopOf: return "no free space on top of " + c.reference.front() + " for " + object;
    case Relation::kInside: return "no room left inside " + c.reference.front() + " for " + object;
    case Relation::kInRegion: return "no free space " + constraints::Describe(c) + " for " + object;
    default: return "no free space " + constraints::Describe(c) + " on the table";
  }
}

}  // namespace

const char* PlacementStatusName(PlacementStatus status) {
  return status == PlacementStatus::kPlaced ? "placed" : "infeasible";
}

bool PlacementSolver::Options::IsValid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (samples < 0) return fail("samples must be ≥ 0");
  if (global_evaluations < 0) return fail("global_evaluations must be ≥ 0");
  if (refine_candidates < 1) return fail("refine_candidates must be ≥ 1");
  if (ceres_iterations < 1) return fail("ceres_iterations must be ≥ 1");
  if (!(refine_radius > 0.0)) return fail("refine_radius must be positive");
  if (!(fallback_step > 0.0)) return fail("fallback_step must be positive");
  if (fallback_yaws < 1) return fail("fallback_yaws must be ≥ 1");
  if (!(problem.clearance >= 0.0)) return fail("problem.clearance must be ≥ 0");
  return true;
}

PlacementSolver::PlacementSolver(Options options) : options_(std::move(options)) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("PlacementSolver::Options: " + error);
}

PlacementResult PlacementSolver::Solve(const scene::Scene& scene, const constraints::ConstraintSet& request) const {
  const auto start = std::chrono::steady_clock::now();
  const PlacementProblem problem(scene, request, options_.problem);
  PlacementResult result = Solve(problem);
  result.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

PlacementResult PlacementSolver::Solve(const PlacementProblem& problem) const {
  const auto start = std::chrono::steady_clock::now();
  PlacementResult result = Search(problem);
  if (!result.placed() && options_.diagnose) Diagnose(problem, &result);
  result.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

PlacementResult PlacementSolver::Search(const PlacementProblem& problem) const {
  PlacementResult result;
  result.object = problem.object().id;
  if (problem.infeasibility()) {
    result.status = PlacementStatus::kInfeasible;
    result.message = problem.infeasibility()->reason;
    result.blocking = problem.infeasibility()->constraints;
    result.verification = problem.Verify({problem.object().position.x(), problem.object().position.y(), problem.preferred_yaw()});
    return result;
  }
  Searcher searcher(problem, options_, &result.stats);
  std::vector<Candidate> candidates = searcher.Seeds();
  if (auto global = searcher.Global()) candidates.push_back(*global);

  std::optional<Verification> best;
  Pose2 best_pose;
  Verification closest;
  double closest_violation = std::numeric_limits<double>::infinity();
  auto consider = [&](const Pose2& pose) {
    Verification v = problem.Verify(pose);
    if (v.feasible) {
      if (!best || v.objective < best->objective) {
        best = v;
        best_pose = pose;
      }
    } else {
      const double violation = problem.Violation(pose);
      if (violation < closest_violation) {
        closest_violation = violation;
        closest = v;
        result.pose = pose;
      }
    }
  };
  const std::vector<Candidate> top = searcher.Distinct(candidates, options_.refine_candidates);
  for (const Candidate& c : top) {
    consider(c.pose);
    consider(searcher.Refine(c.pose));
  }
  if (!best && options_.dense_fallback) {
    const std::vector<Candidate> dense = searcher.Distinct(searcher.Dense(), options_.fallback_refinements);
    for (const Candidate& c : dense) {
      consider(c.pose);
      if (c.score > 0.0) consider(searcher.Refine(c.pose));
    }
  }
  if (best) {
    result.status = PlacementStatus::kPlaced;
    result.pose = best_pose;
    result.verification = *best;
  } else {
    result.status = PlacementStatus::kInfeasible;
    result.verification = closest;
  }
  return result;
}

void PlacementSolver::Diagnose(const PlacementProblem& problem, PlacementResult* result) const {
  if (!result->message.empty()) return;  // a static reason is already precise
  const constraints::ConstraintSet& request = problem.request();
  const std::string& object = problem.object().id;
  std::vector<std::size_t> required;
  int support = -1;
  for (std::size_t i = 0; i < request.constraints.size(); ++i) {
    if (!request.constraints[i].required) continue;
    required.push_back(i);
    if (constraints::SetsHeight(request.constraints[i].relation) && support < 0) support = static_cast<int>(i);
  }
  Options quick = options_;
  quick.diagnose = false;
  const PlacementSolver sub_solver(quick);
  auto feasible_with = [&](const std::vector<std::size_t>& which) {
    constraints::ConstraintSet sub;
    sub.object = request.object;
    sub.yaw = request.yaw;
    for (std::size_t i : which) sub.constraints.push_back(request.constraints[i]);
    if (support >= 0 && std::find(which.begin(), which.end(), static_cast<std::size_t>(support)) == which.end()) {
      sub.constraints.push_back(request.constraints[support]);
    }
    const PlacementProblem sub_problem(problem.scene(), sub, problem.options());
    return sub_solver.Search(sub_problem).placed();
  };
  if (required.empty() || (required.size() == 1 && support >= 0) || !feasible_with({})) {
    if (support >= 0) {
      result->message = NoSpaceReason(request.constraints[support], object);
      result->blocking = {static_cast<std::size_t>(support)};
    } else {
      result->message = "no free space on the table for " + object;
    }
    return;
  }
  for (std::size_t i : required) {
    if (static_cast<int>(i) == support) continue;
    if (!feasible_with({i})) {
      result->message = NoSpaceReason(request.constraints[i], object);
      result->blocking = {i};
      return;
    }
  }
  for (std::size_t a = 0; a < required.size(); ++a) {
    for (std::size_t b = a + 1; b < required.size(); ++b) {
      if (static_cast<int>(required[a]) == support || static_cast<int>(required[b]) == support) continue;
      if (!feasible_with({required[a], required[b]})) {
        result->message = object + " cannot be both " + constraints::Describe(request.constraints[required[a]]) +
                          " and " + constraints::Describe(request.constraints[required[b]]) + " (each alone is possible)";
        result->blocking = {required[a], required[b]};
        return;
      }
    }
  }
  std::vector<std::string> descriptions;
  for (std::size_t i : required) descriptions.push_back(constraints::Describe(request.constraints[i]));
  result->message = "no place holds all of: " + scene::JoinList(descriptions) + " (any two are possible)";
  result->blocking = required;
}

scene::Scene ApplyPlacement(const scene::Scene& scene, const PlacementProblem& problem, const PlacementResult& result) {
  scene::Scene out = scene;
  if (!result.placed()) return out;
  scene::Object* object = out.Find(problem.object().id);
  if (!object) {
    out.objects.push_back(problem.object());
    object = &out.objects.back();
    if (out.held && out.held->id == object->id) out.held.reset();
  }
  object->position = result.position();
  object->yaw = result.pose.yaw;
  return out;
}

PlacementResult GridSearch(const PlacementProblem& problem, const GridSearchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  PlacementResult result;
  result.object = problem.object().id;
  if (problem.infeasibility()) {
    result.message = problem.infeasibility()->reason;
    return result;
  }
  const Eigen::Vector2d half = 0.5 * problem.scene().table.size;
  std::vector<double> yaws;
  const int count = problem.yaw_fixed() ? 1 : options.yaws;
  for (int i = 0; i < count; ++i) yaws.push_back(problem.preferred_yaw() + 2.0 * kPi * i / count);
  double best = std::numeric_limits<double>::infinity();
  const int nx = static_cast<int>(std::floor(2.0 * half.x() / options.step + 1e-9));
  const int ny = static_cast<int>(std::floor(2.0 * half.y() / options.step + 1e-9));
  for (double yaw : yaws) {
    for (int i = 0; i <= nx; ++i) {
      for (int j = 0; j <= ny; ++j) {
        const Pose2 pose{-half.x() + i * options.step, -half.y() + j * options.step, yaw};
        if (problem.Violation(pose) > 0.0) continue;
        const double objective = problem.Objective(pose);
        if (objective < best) {
          best = objective;
          result.pose = pose;
        }
      }
    }
  }
  if (std::isfinite(best)) {
    result.verification = problem.Verify(result.pose);
    result.status = result.verification.feasible ? PlacementStatus::kPlaced : PlacementStatus::kInfeasible;
  } else {
    result.message = "the grid search found no feasible pose";
  }
  result.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace placewise::solver
