// Detections of 50 objects → a settled table-frame scene: the JSON parsed, the table frame fitted
// to the corners, every model box posed, merged and settled. Target (issue 5): ≤ 5 ms.
//
//   ./build/bench/detections_bench [runs]
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <placewise/perception/detections.h>
#include <placewise/perception/simulated_detector.h>
#include <placewise/scene/catalog.h>
#include <placewise/scene/scene.h>
#include "tests/support/stats.h"

using placewise::testing::Percentile;
namespace perception = placewise::perception;

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 200;
  // 50 objects of the ycb_ichores classes, upright and turned, one per cell of a 0.28 m grid (the
  // plate is 0.26 m across), on a 2.8 x 1.4 m table.
  namespace scene = placewise::scene;
  std::vector<std::string> classes;
  for (const scene::CatalogEntry& e : scene::Catalog::Builtin().entries()) {
    if (e.model_frames.count("ycb_ichores")) classes.push_back(e.class_id);
  }
  scene::Scene truth;
  truth.table.size = Eigen::Vector2d(2.8, 1.4);
  for (int i = 0; i < 50; ++i) {
    const std::string& class_id = classes[i % classes.size()];
    scene::Object object =
        scene::MakeObject(class_id + "_" + std::to_string(i / classes.size() + 1), class_id);
    object.position = Eigen::Vector3d(-1.26 + 0.28 * (i % 10), -0.56 + 0.28 * (i / 10), 0.0);
    object.yaw = 0.37 * i;
    truth.objects.push_back(std::move(object));
  }
  perception::SimulatedDetectorOptions noise;
  noise.position_noise = 0.002;
  noise.yaw_noise = 0.01;
  const perception::SimulatedDetections simulated = perception::SimulateDetections(truth, noise);
  const std::string text = perception::WriteDetections(simulated.frames.at(0));
  const std::size_t detections = simulated.frames.at(0).detections.size();

  // Thread CPU time beside the wall time: on a machine shared with builds the wall p95 includes
  // time the thread waited for a core.
  auto cpu_now = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
  };
  std::vector<double> cpu_ms;
  std::vector<double> total_ms;
  std::vector<double> convert_ms;
  std::size_t objects = 0;
  for (int run = 0; run < runs; ++run) {
    const double cpu_start = cpu_now();
    const auto start = std::chrono::steady_clock::now();
    const perception::DetectionFrame frame = perception::ParseDetections(text);
    const auto parsed = std::chrono::steady_clock::now();
    const perception::ImportedScene imported = perception::SceneFromDetections({&frame, 1});
    const auto done = std::chrono::steady_clock::now();
    cpu_ms.push_back(cpu_now() - cpu_start);
    objects = imported.scene.objects.size();
    total_ms.push_back(std::chrono::duration<double, std::milli>(done - start).count());
    convert_ms.push_back(std::chrono::duration<double, std::milli>(done - parsed).count());
  }
  std::printf("detections_bench: %zu detections (%zu KB of JSON) -> %zu objects, %d runs\n",
              detections, text.size() / 1024, objects, runs);
  std::printf("%-32s %8s %8s %8s %s\n", "", "p50 ms", "p95 ms", "target", "met");
  std::printf("%-32s %8.3f %8.3f %8s %s\n", "parse + table frame + settle",
              Percentile(total_ms, 0.5), Percentile(total_ms, 0.95), "5 ms",
              Percentile(total_ms, 0.95) <= 5.0 ? "yes" : "NO");
  std::printf("%-32s %8.3f %8.3f %8s %s\n", "  the same, thread CPU time", Percentile(cpu_ms, 0.5),
              Percentile(cpu_ms, 0.95), "5 ms", Percentile(cpu_ms, 0.95) <= 5.0 ? "yes" : "NO");
  std::printf("%-32s %8.3f %8.3f %8s\n", "  of which scene (no parse)", Percentile(convert_ms, 0.5),
              Percentile(convert_ms, 0.95), "");
  return 0;
}
