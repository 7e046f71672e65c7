// Point cloud → scene latency: breakfast.json rendered by the default camera at 1280 × 960, the
// camera-frame cloud cut to exactly 300 000 points (every k-th point, so the whole view stays),
// then AnalyseCloud (voxel grid, RANSAC plane, table frame, clusters, classes, pose fits) run
// again and again. Prints p50 / p95 beside the 300 ms target, and checks that every run found
// the six objects.
//
//   build/bench/cloud_bench [--runs N] [--points P]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <placewise/perception/cloud.h>
#include <placewise/perception/rgbd.h>
#include <placewise/scene/scene_io.h>
#include "tests/support/stats.h"

int main(int argc, char** argv) {
  using namespace placewise::perception;
  int runs = 30;
  long wanted = 300000;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--runs") == 0) runs = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--points") == 0) wanted = std::atol(argv[i + 1]);
  }
  const placewise::scene::Scene scene =
      placewise::scene::ReadSceneFile(PLACEWISE_SOURCE_DIR "/scenes/breakfast.json");
  const Camera camera = DefaultCamera(scene.table, 1280, 960);
  const PointCloud full = CloudOf(RenderRgbd(scene, camera), camera, CloudFrame::kCamera);
  if (static_cast<long>(full.size()) < wanted) {
    std::fprintf(stderr, "the rendered cloud has only %zu points\n", full.size());
    return 1;
  }
  PointCloud cloud;
  cloud.points.resize(3, wanted);
  cloud.colors.resize(3, wanted);
  const double stride = static_cast<double>(full.size()) / static_cast<double>(wanted);
  for (long i = 0; i < wanted; ++i) {
    const Eigen::Index from = static_cast<Eigen::Index>(static_cast<double>(i) * stride);
    cloud.points.col(i) = full.points.col(from);
    cloud.colors.col(i) = full.colors.col(from);
  }
  std::vector<double> ms;
  std::size_t objects = 0;
  bool all_found = true;
  for (int run = 0; run < runs; ++run) {
    const auto start = std::chrono::steady_clock::now();
    const CloudScene result = AnalyseCloud(cloud);
    const auto stop = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
    objects = result.imported.scene.objects.size();
    all_found = all_found && objects == scene.objects.size();
  }
  using placewise::testing::Percentile;
  std::printf(
      "cloud_bench: %ld-point cloud (breakfast.json, 1280 x 960 render) -> scene, %d runs\n",
      wanted, runs);
  std::printf("%-22s %10s %10s %10s %6s\n", "", "p50", "p95", "target", "met");
  std::printf("%-22s %7.1f ms %7.1f ms %7s %6s\n", "cloud -> scene", Percentile(ms, 0.5),
              Percentile(ms, 0.95), "300 ms", Percentile(ms, 0.95) <= 300.0 ? "yes" : "no");
  std::printf("objects found: %zu of %zu%s\n", objects, scene.objects.size(),
              all_found ? "" : " (NOT in every run)");
  return all_found ? 0 : 1;
}
