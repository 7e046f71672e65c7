// Placement accuracy per spatial term — the paper's Table III, judged by the predicates: every
// simple scenario of a suite is planned `repeat` times (on what a simulated detector saw, when
// `perceive` is set), and the placed object is measured against the true scene. Beside it, in
// the same run, a naive placer (the reference's centroid plus a fixed offset along the term's
// axis — what a model writing raw coordinates approximates) judged by the same predicates, and
// the solver's time beside the grid-search baseline.
//
//   SpatialOptions options;  options.repeat = 10;  options.perceive = ...;
//   SpatialReport report = RunSpatial(suite, planner, options);
//   WriteSpatialReport("out", report);   // spatial.md / .csv / .json, spatial_<term>.png
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include <placewise/eval/runner.h>
#include <placewise/eval/scenario.h>

namespace placewise::eval {

struct SpatialOptions {
  int repeat = 10;
  std::uint64_t seed = 1;
  Perceive perceive;           // unset: σ = 0
  double noise = 0.0;          // σ of the position noise, for the report
  double naive_offset = 0.15;  // metres along the term's axis
  bool time_solvers = true;

  void Validate() const;  // throws scene::InputError naming the field
};

// One placement, measured in the true scene. Offsets are table frame, from the target's centre
// (the reference's footprint centroid, at half its height) to the placed object's.
struct SpatialSample {
  std::string scenario;
  std::string term;
  int repeat = 0;
  bool placed = false;  // the planner put the object down (else the rest is unset)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  bool satisfied = false;  // every goal predicate holds in the true scene
  bool collided = false;   // its footprint overlaps another object (or it is off the table)
  Eigen::Vector3d naive_offset = Eigen::Vector3d::Zero();
  bool naive_satisfied = false;
  bool naive_collided = false;
};

struct TermStats {
  std::string term;
  int scenarios = 0;
  int samples = 0;
  int placed = 0;
  Eigen::Vector3d mean_offset = Eigen::Vector3d::Zero();  // ΔX, ΔY, ΔZ over the placed samples
  // The mean over scenarios of the variance of the placed position over repeats
  // (E|p − mean p|², m²).
  double variance = 0.0;
  double satisfaction = 0.0;  // of all samples
  double collision = 0.0;
  double naive_satisfaction = 0.0;
  double naive_collision = 0.0;
  double naive_variance = 0.0;
  double solver_ms = 0.0;  // median per solve, on the true scene
  double grid_ms = 0.0;    // the 1 cm × 8-yaw grid search on the same requests
};

struct SpatialReport {
  std::string suite;
  int repeat = 0;
  double noise = 0.0;
  std::vector<TermStats> terms;  // by term name
  std::vector<SpatialSample> samples;
};

SpatialReport RunSpatial(const Suite& suite, const Planner& planner, const SpatialOptions& options);

std::string SpatialMarkdown(const SpatialReport& report);
std::string SpatialCsv(const SpatialReport& report);
std::string SpatialJson(const SpatialReport& report);
// spatial.md, spatial.csv, spatial.json and one scatter PNG per term (ours and the naive placer).
void WriteSpatialReport(const std::string& dir, const SpatialReport& report);

}  // namespace placewise::eval
