#include <placewise/solver/placement_solver.h>

#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlopt.hpp>
#include <numbers>
#include <queue>

#include <placewise/scene/names.h>

namespace placewise::solver {
namespace {

using constraints::PlacementProblem;
using constraints::Pose2;
using constraints::Verification;
using scene::Point2;

constexpr double kPi = std::numbers::pi;

class Stopwatch {
 public:
  // Milliseconds since the last lap (or construction).
  double Lap() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

struct Candidate {
  Pose2 pose;
  double score = 0.0;  // penalised objective
};

// Wraps a yaw into [preferred − period/2, preferred + period/2).
double WrapYaw(double yaw, const PlacementProblem& problem) {
  const double period = problem.yaw_period();
  const double low = problem.preferred_yaw() - 0.5 * period;
  double wrapped = std::fmod(yaw - low, period);
  if (wrapped < 0.0) wrapped += period;
  return low + wrapped;
}

bool ArePosesDistinct(const Pose2& a, const Pose2& b, const PlacementProblem& problem) {
  const double turn =
      std::abs(WrapYaw(a.yaw - b.yaw + problem.preferred_yaw(), problem) - problem.preferred_yaw());
  return std::hypot(a.x - b.x, a.y - b.y) > 0.03 || turn > 0.3;
}

// Ceres functor: the problem's residuals for a fixed set of nearby obstacles, plus a leash.
// Parameters (x, y) with the yaw fixed, or (x, y, yaw).
template <int kParameters>
struct PlacementCost {
  const PlacementProblem* problem;
  const std::vector<int>* active;
  Pose2 start;
  double leash;
  double band;
  int residuals;

  int NumResiduals() const { return residuals; }

  template <typename T>
  bool operator()(const T* p, T* out) const {
    const T yaw = kParameters == 3 ? p[kParameters - 1] : T(start.yaw);
    problem->Residuals(p[0], p[1], yaw, *active, out, band);
    using std::sqrt;
    const T dx = p[0] - start.x;
    const T dy = p[1] - start.y;
    const T d2 = dx * dx + dy * dy;
    out[residuals - 1] =
        d2 > T(leash * leash) ? T(problem->options().weights.violation) * (sqrt(d2) - leash) : T(0);
    return true;
  }
};

class Searcher {
 public:
  Searcher(const PlacementProblem& problem, const PlacementSolver::Options& options,
           SolveStats* stats)
      : problem_(problem), options_(options), stats_(stats) {}

  // The yaw search interval (a single value when the yaw is fixed).
  double YawLow() const {
    return problem_.yaw_fixed() ? problem_.preferred_yaw()
                                : problem_.preferred_yaw() - 0.5 * problem_.yaw_period();
  }
  double YawHigh() const {
    return problem_.yaw_fixed() ? problem_.preferred_yaw()
                                : problem_.preferred_yaw() + 0.5 * problem_.yaw_period();
  }

  Candidate Score(const Pose2& pose) {
    ++stats_->seeds;
    return {pose, problem_.Penalized(pose)};
  }

  std::vector<Candidate> Seeds() {
    std::vector<Candidate> out;
    for (const Pose2& anchor : problem_.Anchors()) out.push_back(Score(anchor));
    return out;
  }

  // The yaws the searches try: the preferred one first, then even steps over the yaw period.
  std::vector<double> SearchYaws(int per_turn) const {
    if (problem_.yaw_fixed()) return {problem_.preferred_yaw()};
    const int count =
        std::max(1, static_cast<int>(std::lround(per_turn * problem_.yaw_period() / (2 * kPi))));
    std::vector<double> yaws;
    for (int i = 0; i < count; ++i)
      yaws.push_back(
          WrapYaw(problem_.preferred_yaw() + problem_.yaw_period() * i / count, problem_));
    return yaws;
  }

  // Free-space samples, best first: a branch and bound over a quadtree of centroid cells of the
  // feasible box. A cell's key is a lower bound of the objective over it; the cell of least key
  // is split until it is a leaf (free_space_step wide), and a leaf is checked at every search
  // yaw. The search stops when no cell's key can beat the best feasible pose (so the answer is
  // the best at the leaves' resolution), or when the budget of visits is spent.
  std::vector<Candidate> FreeSpace() {
    std::vector<Candidate> out;
    if (options_.free_space_visits <= 0) return out;
    const scene::Box2& box = problem_.centroid_box();
    const Point2 extent = box.extent().cwiseMax(Point2::Constant(1e-6));
    // Leaves no smaller than free_space_step, and no more of them than free_space_cells.
    const double leaf = std::max(options_.free_space_step,
                                 std::sqrt(extent.x() * extent.y() / options_.free_space_cells));
    struct Cell {
      double key;
      int id;  // creation order: ties resolve the same way on every run
      Point2 center;
      double half;
      bool operator<(const Cell& other) const {
        return key > other.key || (key == other.key && id > other.id);
      }
    };
    std::priority_queue<Cell> cells;
    int created = 0;
    auto push = [&](const Point2& center, double half) {
      // Cells that miss the box entirely hold nothing.
      if (center.x() < box.min.x() - half || center.x() > box.max.x() + half ||
          center.y() < box.min.y() - half || center.y() > box.max.y() + half) {
        return;
      }
      cells.push(
          {problem_.CentroidLowerBound(center, half * std::sqrt(2.0)), created++, center, half});
    };
    // Roots: squares about eight leaves wide tiling the box.
    const double root = 8.0 * leaf;
    const int nx = std::max(1, static_cast<int>(std::ceil(extent.x() / root)));
    const int ny = std::max(1, static_cast<int>(std::ceil(extent.y() / root)));
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        push(box.min + Point2((i + 0.5) * root, (j + 0.5) * root), 0.5 * root);
      }
    }
    const std::vector<double> yaws = SearchYaws(8);
    double best = std::numeric_limits<double>::infinity();
    int visits = 0;
    std::vector<int> near;
    while (!cells.empty() && visits < options_.free_space_visits) {
      const Cell cell = cells.top();
      cells.pop();
      if (cell.key >= best) break;
      const Point2& c = cell.center;
      if (cell.half > 0.5 * leaf + 1e-12) {
        const double h = 0.5 * cell.half;
        for (const Point2& offset : {Point2(-h, -h), Point2(h, -h), Point2(-h, h), Point2(h, h)})
          push(c + offset, h);
        continue;
      }
      ++visits;
      if (c.x() < box.min.x() || c.x() > box.max.x() || c.y() < box.min.y() || c.y() > box.max.y())
        continue;
      const double bound = problem_.CentroidLowerBound(c);
      near.clear();
      problem_.ObstaclesAround(c, &near);
      if (!problem_.CentroidMayHold(c, &near)) continue;
      for (double yaw : yaws) {
        if (bound + problem_.YawCost(yaw) >= best) continue;
        ++visits;
        const Point2 origin = problem_.OriginFor(c, yaw);
        const Pose2 pose{origin.x(), origin.y(), yaw};
        if (!problem_.Holds(pose, &near)) continue;
        best = std::min(best, problem_.Objective(pose));
        out.push_back({pose, problem_.Penalized(pose)});
      }
    }
    stats_->seeds += visits;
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

  // Ceres' tiny Levenberg-Marquardt solver on the problem's residuals (autodiff), with the
  // obstacles near the start and a leash that keeps the answer within refine_radius of it.
  Pose2 Refine(const Pose2& start) {
    ++stats_->refinements;
    const double reach = options_.refine_radius + problem_.object().model->radius +
                         problem_.options().clearance + problem_.options().weights.wedge_range +
                         problem_.object().model->centroid.norm();
    const std::vector<int> active = problem_.ObstaclesNear(Point2(start.x, start.y), reach);
    // First with the rules' full band, which keeps the steps informed about walls ahead; then a
    // short polish with a narrow band, which lets the answer come up to a wall when that is best.
    const double band = problem_.options().weights.cost_margin;
    if (problem_.yaw_fixed()) {
      Eigen::Vector2d x = Minimize<2>(Eigen::Vector2d(start.x, start.y), start, active, band,
                                      options_.ceres_iterations);
      x = Minimize<2>(x, start, active, 0.05 * band, options_.polish_iterations);
      return {x[0], x[1], problem_.preferred_yaw()};
    }
    Eigen::Vector3d x = Minimize<3>(Eigen::Vector3d(start.x, start.y, start.yaw), start, active,
                                    band, options_.ceres_iterations);
    x = Minimize<3>(x, start, active, 0.05 * band, options_.polish_iterations);
    return {x[0], x[1], WrapYaw(x[2], problem_)};
  }

  template <int kParameters>
  Eigen::Matrix<double, kParameters, 1> Minimize(Eigen::Matrix<double, kParameters, 1> x,
                                                 const Pose2& start, const std::vector<int>& active,
                                                 double band, int iterations) {
    if (iterations <= 0) return x;
    const PlacementCost<kParameters> cost{
        &problem_, &active,
        start,     options_.refine_radius,
        band,      problem_.ResidualCount(static_cast<int>(active.size())) + 1};
    using Function =
        ceres::TinySolverAutoDiffFunction<PlacementCost<kParameters>, Eigen::Dynamic, kParameters>;
    const Function function(cost);
    ceres::TinySolver<Function> solver;
    solver.options.max_num_iterations = iterations;
    // TinySolver's cost-change test is absolute; objectives here are around 1e-4.
    solver.options.function_tolerance = 1e-14;
    solver.options.gradient_tolerance = 1e-12;
    solver.options.parameter_tolerance = 1e-9;
    const auto& summary = solver.Solve(function, &x);
    stats_->ceres_iterations += summary.iterations;
    return x;
  }

  // The best `count` candidates that are pairwise distinct; the best one at the preferred yaw
  // is always among them, so a turned local optimum cannot hide the natural orientation.
  std::vector<Candidate> Distinct(std::vector<Candidate> candidates, int count) const {
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
    std::vector<Candidate> out;
    auto take = [&](const Candidate& c) {
      for (const Candidate& o : out) {
        if (!ArePosesDistinct(c.pose, o.pose, problem_)) return;
      }
      out.push_back(c);
    };
    for (const Candidate& c : candidates) {
      if (c.pose.yaw == problem_.preferred_yaw()) {
        take(c);
        break;
      }
    }
    for (const Candidate& c : candidates) {
      if (static_cast<int>(out.size()) >= count) break;
      take(c);
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
    return out;
  }

  // Dense search of the feasible box: least violation first.
  std::vector<Candidate> Dense() {
    stats_->fallback = true;
    const scene::Box2& box = problem_.centroid_box();
    const std::vector<double> yaws = SearchYaws(options_.fallback_yaws);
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

// "no free space to the left of 029_plate on the table"; `support` is the on_top_of / inside
// constraint the object would stand on, if any.
std::string NoSpaceReason(const constraints::Constraint& c, const std::string& object,
                          const constraints::Constraint* support = nullptr) {
  using constraints::Relation;
  if (!c.negated) {
    switch (c.relation) {
      case Relation::kOnTopOf:
        return "no free space on top of " + c.reference.front() + " for " + object;
      case Relation::kInside:
        return "no room left inside " + c.reference.front() + " for " + object;
      case Relation::kInRegion:
      case Relation::kAt:
        return "no free space " + constraints::Describe(c) + " for " + object;
      default:
        break;
    }
  }
  if (support && support->relation == Relation::kOnTopOf) {
    return "no free space " + constraints::Describe(c) + " on top of " + support->reference.front();
  }
  if (support)
    return "no free space " + constraints::Describe(c) + " inside " + support->reference.front();
  return "no free space " + constraints::Describe(c) + " on the table";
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
  if (free_space_visits < 0) return fail("free_space_visits must be ≥ 0");
  if (!(free_space_step > 0.0)) return fail("free_space_step must be positive");
  if (free_space_cells < 1) return fail("free_space_cells must be ≥ 1");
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

PlacementResult PlacementSolver::Solve(const scene::Scene& scene,
                                       const constraints::ConstraintSet& request) const {
  const auto start = std::chrono::steady_clock::now();
  const PlacementProblem problem(scene, request, options_.problem);
  PlacementResult result = Solve(problem);
  // A container whose bottom is full: try each higher layer of its contents, lowest first.
  const bool inside = !problem.support().empty() && !problem.infeasibility() &&
                      std::any_of(request.constraints.begin(), request.constraints.end(),
                                  [](const constraints::Constraint& c) {
                                    return c.required && c.relation == constraints::Relation::kInside;
                                  });
  if (!result.placed() && inside) {
    for (double layer : constraints::InsideLayers(scene, problem.support(), request.object)) {
      constraints::ProblemOptions options = options_.problem;
      options.inside_layer = layer;
      const PlacementProblem upper(scene, request, options);
      if (upper.infeasibility()) continue;
      PlacementResult attempt = Solve(upper);
      if (attempt.placed()) {
        result = std::move(attempt);
        break;
      }
    }
  }
  result.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

PlacementResult PlacementSolver::Solve(const PlacementProblem& problem) const {
  const auto start = std::chrono::steady_clock::now();
  PlacementResult result = Search(problem);
  if (!result.placed() && options_.diagnose) Diagnose(problem, &result);
  result.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

PlacementResult PlacementSolver::Search(const PlacementProblem& problem) const {
  PlacementResult result;
  result.object = problem.object().id;
  if (problem.infeasibility()) {
    result.status = PlacementStatus::kInfeasible;
    result.message = problem.infeasibility()->reason;
    result.blocking = problem.infeasibility()->constraints;
    result.verification = problem.Verify(
        {problem.object().position.x(), problem.object().position.y(), problem.preferred_yaw()});
    return result;
  }
  Searcher searcher(problem, options_, &result.stats);
  Stopwatch stopwatch;
  std::vector<Candidate> candidates = searcher.Seeds();
  for (const Candidate& c : searcher.FreeSpace()) candidates.push_back(c);
  result.stats.seed_ms = stopwatch.Lap();
  if (auto global = searcher.Global()) candidates.push_back(*global);
  result.stats.global_ms = stopwatch.Lap();

  std::optional<Verification> best;
  Pose2 best_pose;
  Verification closest;
  double closest_violation = std::numeric_limits<double>::infinity();
  // With Options::accept: every feasible pose, offered to the caller best first at the end.
  std::vector<std::pair<Pose2, Verification>> feasible;
  auto consider = [&](const Pose2& pose) {
    Verification v = problem.Verify(pose);
    if (v.feasible) {
      if (options_.accept) feasible.emplace_back(pose, v);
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
  // The winner once more from where it stopped: the refinements' budgets are short.
  if (best) consider(searcher.Refine(best_pose));
  result.stats.refine_ms = stopwatch.Lap();
  // The caller's choice among the feasible poses, best first.
  auto choose = [&]() {
    if (!options_.accept || !best) return;
    std::stable_sort(feasible.begin(), feasible.end(), [](const auto& a, const auto& b) {
      return a.second.objective < b.second.objective;
    });
    best.reset();
    for (const auto& [pose, v] : feasible) {
      if (options_.accept(Eigen::Vector3d(pose.x, pose.y, v.z), pose.yaw)) {
        best = v;
        best_pose = pose;
        return;
      }
      ++result.rejected;
    }
    if (!feasible.empty() && !std::isfinite(closest_violation)) {
      // Report the best rejected pose as the closest attempt.
      closest = feasible.front().second;
      result.pose = feasible.front().first;
      closest_violation = 0.0;
    }
    feasible.clear();
  };
  choose();
  if (!best && options_.dense_fallback) {
    const std::vector<Candidate> dense =
        searcher.Distinct(searcher.Dense(), options_.fallback_refinements);
    for (const Candidate& c : dense) {
      consider(c.pose);
      if (c.score > 0.0) consider(searcher.Refine(c.pose));
    }
    choose();
  }
  if (best) {
    result.status = PlacementStatus::kPlaced;
    result.pose = best_pose;
    result.verification = *best;
  } else {
    result.status = PlacementStatus::kInfeasible;
    result.verification = closest;
    if (result.rejected > 0) {
      result.message = "every feasible pose (" + std::to_string(result.rejected) +
                       " tried) was turned down by the caller";
    }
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
    if (constraints::SetsHeight(request.constraints[i]) && support < 0)
      support = static_cast<int>(i);
  }
  Options quick = options_;
  quick.diagnose = false;
  const PlacementSolver sub_solver(quick);
  auto feasible_with = [&](const std::vector<std::size_t>& which) {
    constraints::ConstraintSet sub;
    sub.object = request.object;
    sub.yaw = request.yaw;
    for (std::size_t i : which) sub.constraints.push_back(request.constraints[i]);
    if (support >= 0 &&
        std::find(which.begin(), which.end(), static_cast<std::size_t>(support)) == which.end()) {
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
  // With one constraint besides the support, the search that failed already was that
  // constraint alone.
  const std::size_t others = required.size() - (support >= 0 ? 1 : 0);
  for (std::size_t i : required) {
    if (static_cast<int>(i) == support) continue;
    if (others == 1 || !feasible_with({i})) {
      result->message = NoSpaceReason(request.constraints[i], object,
                                      support >= 0 ? &request.constraints[support] : nullptr);
      result->blocking = {i};
      return;
    }
  }
  for (std::size_t a = 0; a < required.size(); ++a) {
    for (std::size_t b = a + 1; b < required.size(); ++b) {
      if (static_cast<int>(required[a]) == support || static_cast<int>(required[b]) == support)
        continue;
      if (!feasible_with({required[a], required[b]})) {
        result->message = object + " cannot be both " +
                          constraints::Describe(request.constraints[required[a]]) + " and " +
                          constraints::Describe(request.constraints[required[b]]) +
                          " (each alone is possible)";
        result->blocking = {required[a], required[b]};
        return;
      }
    }
  }
  std::vector<std::string> descriptions;
  for (std::size_t i : required)
    descriptions.push_back(constraints::Describe(request.constraints[i]));
  result->message =
      "no place holds all of: " + scene::JoinList(descriptions) + " (any two are possible)";
  result->blocking = required;
}

scene::Scene ApplyPlacement(const scene::Scene& scene, const PlacementProblem& problem,
                            const PlacementResult& result) {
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
        if (!problem.Holds(pose)) continue;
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
    result.status =
        result.verification.feasible ? PlacementStatus::kPlaced : PlacementStatus::kInfeasible;
  } else {
    result.message = "the grid search found no feasible pose";
  }
  result.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace placewise::solver
