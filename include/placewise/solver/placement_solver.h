// PlacementSolver: constraints → a collision-free, supported, natural pose, or the reason why
// there is none.
//
//   PlacementSolver solver;
//   PlacementResult r = solver.Solve(scene, ParseConstraintSet(text, &scene));
//   if (r.placed()) Use(r.position(), r.pose.yaw);
//   else std::cerr << r.message;   // "no free space to the left of 029_plate on the table"
//
// Stages: relation-aware seeds and free-space samples (a best-first search of the feasible box,
// ordered by a lower bound of the objective) → NLopt global stage (DIRECT-L) → Ceres refinement of
// the best distinct candidates with the hard rules as residuals → exact verification with the
// predicates of constraints/. When nothing verifies, a dense search of the feasible box with
// refinement runs before the request is called infeasible, and the diagnosis names the
// constraint(s) responsible. The same input gives the same output, bit for bit.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include <placewise/constraints/constraint.h>
#include <placewise/constraints/placement_problem.h>
#include <placewise/scene/scene.h>

namespace placewise::solver {

enum class PlacementStatus { kPlaced, kInfeasible };

const char* PlacementStatusName(PlacementStatus status);

struct SolveStats {
  int seeds = 0;               // anchors scored and free-space poses checked
  int global_evaluations = 0;  // NLopt objective evaluations
  int refinements = 0;         // Ceres runs
  int ceres_iterations = 0;
  bool fallback = false;   // the dense search ran
  double seed_ms = 0.0;    // anchors and free-space search
  double global_ms = 0.0;  // NLopt
  double refine_ms = 0.0;  // Ceres and verification of the candidates
};

struct [[nodiscard]] PlacementResult {
  PlacementStatus status = PlacementStatus::kInfeasible;
  std::string object;
  // Why not, for a planner to act on; empty when placed.
  std::string message;
  // Indices of the constraints responsible for an infeasible request.
  std::vector<std::size_t> blocking;
  constraints::Pose2 pose;
  // Checks of the answer (placed), or of the closest attempt (infeasible).
  constraints::Verification verification;
  double solve_ms = 0.0;
  SolveStats stats;
  // Feasible poses Options::accept turned down (0 without accept).
  int rejected = 0;

  bool placed() const { return status == PlacementStatus::kPlaced; }
  Eigen::Vector3d position() const { return {pose.x, pose.y, verification.z}; }
};

class PlacementSolver {
 public:
  struct Options {
    int free_space_visits = 1500;    // cells and poses the best-first free-space search may check
    double free_space_step = 0.015;  // its grid step (m), coarsened to at most free_space_cells
    int free_space_cells = 2500;
    int global_evaluations = 30;  // NLopt DIRECT-L budget
    int refine_candidates = 3;    // distinct candidates refined with Ceres
    int ceres_iterations = 12;
    int polish_iterations = 6;    // then with a narrow wall band, up to the walls
    double refine_radius = 0.12;  // how far Ceres may move a candidate (m)
    bool dense_fallback = true;
    double fallback_step = 0.01;  // grid step of the dense search (m)
    int fallback_yaws = 16;       // yaws of the dense search over a full turn
    int fallback_refinements = 12;
    bool diagnose = true;  // name the responsible constraints when infeasible
    constraints::ProblemOptions problem;
    // When set, a feasible pose is only answered if the caller accepts it (the arm can reach
    // it, it is not where a failed attempt went): feasible candidates are offered best first,
    // and when every one is rejected the result is kInfeasible with `rejected` set.
    // It gets the position (z included) and the yaw.
    std::function<bool(const Eigen::Vector3d& position, double yaw)> accept;

    bool IsValid(std::string* error) const;
  };

  PlacementSolver() : PlacementSolver(Options{}) {}
  explicit PlacementSolver(Options options);

  // Throws scene::InputError for requests that do not make sense (unknown object or reference,
  // a between with one reference, ...). Infeasible requests are a status, not an exception.
  PlacementResult Solve(const scene::Scene& scene, const constraints::ConstraintSet& request) const;
  PlacementResult Solve(const constraints::PlacementProblem& problem) const;

  const Options& options() const { return options_; }

 private:
  PlacementResult Search(const constraints::PlacementProblem& problem) const;
  void Diagnose(const constraints::PlacementProblem& problem, PlacementResult* result) const;

  Options options_;
};

// The scene with the object at the result's pose (added when it was held or new), ready to be
// written or rendered.
scene::Scene ApplyPlacement(const scene::Scene& scene, const constraints::PlacementProblem& problem,
                            const PlacementResult& result);

// Baseline: every pose of a grid over the table (step in metres, `yaws` yaws over a full turn
// starting at the preferred yaw), checked with the same predicates; the feasible pose of lowest
// objective. Used by the benchmark and to confirm refusals in the tests.
struct GridSearchOptions {
  double step = 0.01;
  int yaws = 8;
};
PlacementResult GridSearch(const constraints::PlacementProblem& problem,
                           const GridSearchOptions& options = {});

}  // namespace placewise::solver
