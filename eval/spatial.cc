#include <placewise/eval/spatial.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include <placewise/constraints/placement_problem.h>
#include <placewise/eval/plots.h>
#include <placewise/scene/error.h>
#include <placewise/solver/placement_solver.h>

namespace placewise::eval {
namespace {

namespace fs = std::filesystem;
using constraints::Relation;
using nlohmann::ordered_json;

// The goal constraints of the scenario's placed object (its first goal term's object).
constraints::ConstraintSet PlacedSet(const Scenario& s) {
  std::vector<GoalTerm> terms = s.goal.Flattened();
  std::erase_if(terms, [](const GoalTerm& t) { return t.kind != GoalTerm::Kind::kRelation; });
  constraints::ConstraintSet set =
      constraints::ConstraintSet::For(terms.empty() ? "" : terms.front().set.object);
  for (const GoalTerm& term : terms) {
    if (term.set.object != set.object) continue;
    for (const constraints::Constraint& c : term.set.constraints) set.constraints.push_back(c);
  }
  return set;
}

Eigen::Vector3d BoxCentre(const scene::Object& o) {
  const scene::Point2 c = o.FootprintCentroid();
  return {c.x(), c.y(), o.position.z() + 0.5 * o.height()};
}

// The reference's centre, as the paper measures placements: the centroid of the first
// reference (or of the group's members), at half height.
std::optional<Eigen::Vector3d> TargetCentre(const scene::Scene& scene,
                                            const constraints::Constraint& c) {
  if (c.reference.empty()) return std::nullopt;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const std::string& id : c.reference) {
    const scene::Object* o = scene.Find(id);
    if (!o) return std::nullopt;
    sum += BoxCentre(*o);
  }
  return sum / static_cast<double>(c.reference.size());
}

// Where a model writing raw coordinates would put the object: the reference's centroid plus a
// fixed offset along the term's axis (robot frame), on the table or on / in the reference.
std::optional<Eigen::Vector3d> NaivePosition(const scene::Scene& seen, const scene::Object& object,
                                             const constraints::Constraint& c, double offset) {
  if (c.reference.empty()) return std::nullopt;
  const scene::Object* ref = seen.Find(c.reference.front());
  if (!ref) return std::nullopt;
  const scene::Point2 centroid = ref->FootprintCentroid();
  Eigen::Vector2d axis = Eigen::Vector2d::Zero();
  double z = 0.0;
  switch (c.relation) {
    case Relation::kLeftOf:
    case Relation::kNextTo:
    case Relation::kNear:
      axis = {0.0, 1.0};
      break;
    case Relation::kRightOf:
      axis = {0.0, -1.0};
      break;
    case Relation::kInFrontOf:
      axis = {-1.0, 0.0};
      break;
    case Relation::kBehind:
      axis = {1.0, 0.0};
      break;
    case Relation::kFarFrom:
      axis = {0.0, 1.0};
      if (offset < 0.35) offset = 0.4;  // a fixed offset that is far
      break;
    case Relation::kOnTopOf:
      z = ref->top();
      break;
    case Relation::kInside:
      z = ref->InnerBottom();
      break;
    default:
      return std::nullopt;
  }
  // The object's origin goes where its footprint centroid should be.
  const scene::Point2 own =
      scene::Transformed({object.model->centroid}, 0.0, 0.0, object.yaw).front();
  const Eigen::Vector2d at = centroid + offset * axis - own;
  return Eigen::Vector3d(at.x(), at.y(), z);
}

struct Judged {
  bool satisfied = false;
  bool collided = false;
};

// A pose judged in the true scene by the goal's predicates and the hard rules.
Judged Judge(const constraints::PlacementProblem& problem, const Eigen::Vector3d& position,
             double yaw) {
  const constraints::Verification v = problem.Verify({position.x(), position.y(), yaw});
  Judged j;
  j.collided = v.clearance < 0.0 || !v.on_table;
  j.satisfied = v.on_table && v.supported && v.clearance >= 0.0 &&
                std::all_of(v.constraints.begin(), v.constraints.end(),
                            [](const constraints::ConstraintCheck& c) { return c.holds; });
  return j;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double Spread(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 2) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  double sum = 0.0;
  for (const auto& p : points) sum += (p - mean).squaredNorm();
  return sum / static_cast<double>(points.size());
}

std::string Fixed(double value, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string Sci(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2e", value);
  return buffer;
}

}  // namespace

void SpatialOptions::Validate() const {
  if (repeat < 1) throw scene::InputError("repeat", "must be at least 1");
  if (!(naive_offset > 0.0)) throw scene::InputError("naive_offset", "must be positive");
  if (!(noise >= 0.0)) throw scene::InputError("noise", "must be ≥ 0");
}

SpatialReport RunSpatial(const Suite& suite, const Planner& planner,
                         const SpatialOptions& options) {
  options.Validate();
  SpatialReport report;
  report.suite = suite.name;
  report.repeat = options.repeat;
  report.noise = options.noise;
  struct Acc {
    std::set<std::string> scenarios;
    std::vector<double> variances, naive_variances, solver_ms, grid_ms;
  };
  std::map<std::string, Acc> acc;
  for (const Scenario& s : suite.scenarios) {
    if (s.category != Category::kSimple || s.goal.empty()) continue;
    const constraints::ConstraintSet set = PlacedSet(s);
    if (set.constraints.empty()) continue;
    const constraints::Constraint& main = set.constraints.front();
    const constraints::PlacementProblem truth_problem(s.scene, set);
    Acc& a = acc[s.term];
    a.scenarios.insert(s.id);
    if (options.time_solvers && !truth_problem.infeasibility()) {
      const auto t0 = std::chrono::steady_clock::now();
      (void)solver::PlacementSolver().Solve(truth_problem);
      const auto t1 = std::chrono::steady_clock::now();
      (void)solver::GridSearch(truth_problem);
      const auto t2 = std::chrono::steady_clock::now();
      a.solver_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      a.grid_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
    const std::optional<Eigen::Vector3d> target = TargetCentre(s.scene, main);
    std::vector<Eigen::Vector3d> ours, naive;
    for (int k = 0; k < options.repeat; ++k) {
      const std::uint64_t seed = RunSeed(options.seed, s.id, k);
      const scene::Scene seen = options.perceive ? options.perceive(s.scene, seed) : s.scene;
      agent::AgentOptions agent_options;
      if (s.max_steps > 0) agent_options.max_steps = s.max_steps;
      const std::vector<agent::PlanOutcome> outcomes = planner(s, seen, agent_options);
      if (outcomes.empty()) continue;
      const agent::PlanOutcome& outcome = outcomes.back();
      SpatialSample sample;
      sample.scenario = s.id;
      sample.term = s.term;
      sample.repeat = k;
      const scene::Object* before = seen.Find(set.object);
      const scene::Object* after = outcome.scene.Find(set.object);
      sample.placed = !outcome.refused() && after && before &&
                      (after->position - before->position).norm() > 1e-6;
      if (sample.placed && target) {
        const Judged j = Judge(truth_problem, after->position, after->yaw);
        sample.satisfied = j.satisfied;
        sample.collided = j.collided;
        sample.offset = BoxCentre(*after) - *target;
        ours.push_back(BoxCentre(*after));
      }
      if (before && target) {
        if (const auto at = NaivePosition(seen, *before, main, options.naive_offset)) {
          scene::Object moved = *before;
          moved.position = *at;
          const Judged j = Judge(truth_problem, *at, before->yaw);
          sample.naive_satisfied = j.satisfied;
          sample.naive_collided = j.collided;
          sample.naive_offset = BoxCentre(moved) - *target;
          naive.push_back(BoxCentre(moved));
        }
      }
      report.samples.push_back(sample);
    }
    a.variances.push_back(Spread(ours));
    a.naive_variances.push_back(Spread(naive));
  }
  for (auto& [term, a] : acc) {
    TermStats t;
    t.term = term;
    t.scenarios = static_cast<int>(a.scenarios.size());
    int satisfied = 0, collided = 0, naive_satisfied = 0, naive_collided = 0;
    for (const SpatialSample& s : report.samples) {
      if (s.term != term) continue;
      ++t.samples;
      if (s.placed) {
        ++t.placed;
        t.mean_offset += s.offset;
      }
      satisfied += s.satisfied;
      collided += s.collided;
      naive_satisfied += s.naive_satisfied;
      naive_collided += s.naive_collided;
    }
    if (t.placed) t.mean_offset /= t.placed;
    const double n = std::max(1, t.samples);
    t.satisfaction = satisfied / n;
    t.collision = collided / n;
    t.naive_satisfaction = naive_satisfied / n;
    t.naive_collision = naive_collided / n;
    for (double v : a.variances) t.variance += v / a.variances.size();
    for (double v : a.naive_variances) t.naive_variance += v / a.naive_variances.size();
    t.solver_ms = Median(a.solver_ms);
    t.grid_ms = Median(a.grid_ms);
    report.terms.push_back(t);
  }
  return report;
}

std::string SpatialMarkdown(const SpatialReport& r) {
  std::ostringstream out;
  out << "# Placement accuracy per spatial term: " << r.suite << ", " << r.repeat
      << " repeats, position noise σ = " << Fixed(r.noise, 3) << " m\n\n";
  out << "| Term | Scenarios | Placed | ΔX (m) | ΔY (m) | ΔZ (m) | Variance (m²) | Satisfied | "
         "Collisions | Naive satisfied | Naive collisions | Naive variance (m²) | Solver (ms) | "
         "Grid (ms) |\n";
  out << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const TermStats& t : r.terms) {
    out << "| " << t.term << " | " << t.scenarios << " | " << t.placed << "/" << t.samples << " | "
        << Fixed(t.mean_offset.x(), 3) << " | " << Fixed(t.mean_offset.y(), 3) << " | "
        << Fixed(t.mean_offset.z(), 3) << " | " << Sci(t.variance) << " | "
        << Fixed(100 * t.satisfaction, 0) << " % | " << Fixed(100 * t.collision, 0) << " % | "
        << Fixed(100 * t.naive_satisfaction, 0) << " % | " << Fixed(100 * t.naive_collision, 0)
        << " % | " << Sci(t.naive_variance) << " | " << Fixed(t.solver_ms, 2) << " | "
        << Fixed(t.grid_ms, 1) << " |\n";
  }
  out << "\nΔ: from the reference's centre (footprint centroid, half height) to the placed "
         "object's, table frame (x behind, y left of the robot). Variance: mean over scenarios "
         "of E|p − mean p|² over the repeats. Naive: the reference's centroid plus a fixed "
         "offset along the term's axis, judged by the same predicates in the true scene.\n";
  return out.str();
}

std::string SpatialCsv(const SpatialReport& r) {
  std::ostringstream out;
  out << "term,scenarios,samples,placed,dx,dy,dz,variance,satisfaction,collision,"
         "naive_satisfaction,naive_collision,naive_variance,solver_ms,grid_ms\n";
  for (const TermStats& t : r.terms) {
    out << t.term << ',' << t.scenarios << ',' << t.samples << ',' << t.placed << ','
        << t.mean_offset.x() << ',' << t.mean_offset.y() << ',' << t.mean_offset.z() << ','
        << t.variance << ',' << t.satisfaction << ',' << t.collision << ',' << t.naive_satisfaction
        << ',' << t.naive_collision << ',' << t.naive_variance << ',' << t.solver_ms << ','
        << t.grid_ms << '\n';
  }
  return out.str();
}

std::string SpatialJson(const SpatialReport& r) {
  ordered_json j;
  j["suite"] = r.suite;
  j["repeat"] = r.repeat;
  j["noise"] = r.noise;
  j["terms"] = ordered_json::array();
  for (const TermStats& t : r.terms) {
    j["terms"].push_back(
        {{"term", t.term},
         {"scenarios", t.scenarios},
         {"samples", t.samples},
         {"placed", t.placed},
         {"mean_offset", {t.mean_offset.x(), t.mean_offset.y(), t.mean_offset.z()}},
         {"variance", t.variance},
         {"satisfaction", t.satisfaction},
         {"collision", t.collision},
         {"naive_satisfaction", t.naive_satisfaction},
         {"naive_collision", t.naive_collision},
         {"naive_variance", t.naive_variance},
         {"solver_ms", t.solver_ms},
         {"grid_ms", t.grid_ms}});
  }
  j["samples"] = ordered_json::array();
  for (const SpatialSample& s : r.samples) {
    j["samples"].push_back(
        {{"scenario", s.scenario},
         {"term", s.term},
         {"repeat", s.repeat},
         {"placed", s.placed},
         {"offset", {s.offset.x(), s.offset.y(), s.offset.z()}},
         {"satisfied", s.satisfied},
         {"collided", s.collided},
         {"naive_offset", {s.naive_offset.x(), s.naive_offset.y(), s.naive_offset.z()}},
         {"naive_satisfied", s.naive_satisfied},
         {"naive_collided", s.naive_collided}});
  }
  return j.dump(2);
}

void WriteSpatialReport(const std::string& dir, const SpatialReport& r) {
  fs::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream out(fs::path(dir) / name);
    if (!out)
      throw scene::InputError("out", "cannot write '" + (fs::path(dir) / name).string() + "'");
    out << text;
  };
  write("spatial.md", SpatialMarkdown(r));
  write("spatial.csv", SpatialCsv(r));
  write("spatial.json", SpatialJson(r) + "\n");
  for (const TermStats& t : r.terms) {
    ScatterSeries ours{"placewise", {0, 170, 60}, {}};
    ScatterSeries naive{"naive centroid + offset", {220, 40, 40}, {}};
    for (const SpatialSample& s : r.samples) {
      if (s.term != t.term) continue;
      if (s.placed) ours.points.push_back(s.offset.head<2>());
      naive.points.push_back(s.naive_offset.head<2>());
    }
    WriteScatter((fs::path(dir) / ("spatial_" + t.term + ".png")).string(),
                 t.term + ": placements around the target (sigma " + Fixed(r.noise, 3) + " m)",
                 {naive, ours}, 0.35);
  }
}

}  // namespace placewise::eval
