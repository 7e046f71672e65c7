// Google Benchmark timings of the pieces a placement is made of: polygon distances (double and
// Jet), the compiled problem's evaluations, building a problem, parsing a phrase and a scene,
// and one whole solve. `build/bench/primitives_bench` prints the table.
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <placewise/constraints/placement_problem.h>
#include <placewise/language/location.h>
#include <placewise/scene/scene_io.h>
#include <placewise/scene/shape.h>
#include <placewise/solver/placement_solver.h>
#include "tests/support/random_scenes.h"

namespace {

using namespace placewise;

const scene::Polygon2& Disc() {
  return scene::ModelOf(scene::Shape::Cylinder(0.05, 0.1))->footprint;
}

void BM_SignedDistanceDiscDisc(benchmark::State& state) {
  const scene::Polygon2 plate = scene::Transformed(
      scene::ModelOf(scene::Shape::Cylinder(0.13, 0.02))->footprint, 0.3, 0.1, 0.2);
  const scene::Polygon2& disc = Disc();
  double x = 0.0;
  for (auto _ : state) {
    const auto moving = scene::Posed(disc, x, 0.0, 0.3);
    benchmark::DoNotOptimize(scene::SignedDistanceT(moving, plate));
    x = x > 0.5 ? 0.0 : x + 1e-4;
  }
}
BENCHMARK(BM_SignedDistanceDiscDisc);

void BM_SignedDistanceDiscDiscJet(benchmark::State& state) {
  using Jet = ceres::Jet<double, 4>;
  const scene::Polygon2 plate = scene::Transformed(
      scene::ModelOf(scene::Shape::Cylinder(0.13, 0.02))->footprint, 0.3, 0.1, 0.2);
  const scene::Polygon2& disc = Disc();
  double x = 0.0;
  for (auto _ : state) {
    const auto moving = scene::Posed(disc, Jet(x, 0), Jet(0.0, 1), Jet(0.3, 2));
    benchmark::DoNotOptimize(scene::SignedDistanceT(moving, plate));
    x = x > 0.5 ? 0.0 : x + 1e-4;
  }
}
BENCHMARK(BM_SignedDistanceDiscDiscJet);

struct Case {
  scene::Scene scene;
  constraints::ConstraintSet request;
};

Case Breakfast() {
  Case c{scene::ReadSceneFile(PLACEWISE_SOURCE_DIR "/scenes/cluttered.json"), {}};
  c.request = language::ParsePlacementPhrase("to the left of the plate", c.scene, "025_mug");
  return c;
}

void BM_ProblemPenalized(benchmark::State& state) {
  const Case c = Breakfast();
  const constraints::PlacementProblem problem(c.scene, c.request);
  double y = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(problem.Penalized({0.0, y, 0.0}));
    y = y > 0.25 ? 0.1 : y + 1e-4;
  }
}
BENCHMARK(BM_ProblemPenalized);

void BM_ProblemHolds(benchmark::State& state) {
  const Case c = Breakfast();
  const constraints::PlacementProblem problem(c.scene, c.request);
  double y = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(problem.Holds({0.0, y, 0.0}));
    y = y > 0.25 ? 0.1 : y + 1e-4;
  }
}
BENCHMARK(BM_ProblemHolds);

void BM_ProblemBuild(benchmark::State& state) {
  testing::RandomScenes generator(7);
  testing::RandomSceneOptions options;
  options.min_objects = options.max_objects = static_cast<int>(state.range(0));
  options.area_per_object = 0.027;
  options.min_table = {0.9, 0.6};
  const scene::Scene scene = generator.Scene(options);
  constraints::ConstraintSet set;
  set.object = scene.objects.back().id;  // moved
  constraints::Constraint near;
  near.relation = constraints::Relation::kNear;
  near.reference = {scene.objects.front().id};
  set.constraints = {near};
  for (auto _ : state) {
    const constraints::PlacementProblem problem(scene, set);
    benchmark::DoNotOptimize(problem.obstacles().size());
  }
}
BENCHMARK(BM_ProblemBuild)->Arg(20)->Arg(500);

void BM_SolveLeftOfPlateInClutter(benchmark::State& state) {
  const Case c = Breakfast();
  const solver::PlacementSolver solver;
  for (auto _ : state) benchmark::DoNotOptimize(solver.Solve(c.scene, c.request).pose.x);
}
BENCHMARK(BM_SolveLeftOfPlateInClutter)->Unit(benchmark::kMicrosecond);

void BM_ParsePhrase(benchmark::State& state) {
  const Case c = Breakfast();
  for (auto _ : state) {
    benchmark::DoNotOptimize(language::ParsePlacementPhrase(
        "between the plate and the bowl, from my side", c.scene, "025_mug"));
  }
}
BENCHMARK(BM_ParsePhrase)->Unit(benchmark::kMicrosecond);

void BM_ParseScene(benchmark::State& state) {
  const std::string text = scene::ReadTextFile(PLACEWISE_SOURCE_DIR "/scenes/cluttered.json");
  for (auto _ : state) benchmark::DoNotOptimize(scene::ParseScene(text).objects.size());
}
BENCHMARK(BM_ParseScene)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
