// `placewise scene import` and `--perception sim`: where scenes come from besides a hand-written
// file (perception/).
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include <placewise/perception/detections.h>
#include <placewise/perception/simulated_detector.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>
#include "cli/commands.h"
#include "cli/common.h"

namespace placewise::cli {
namespace {

void PrintWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& warning : warnings)
    std::cerr << "placewise: warning: " << warning << "\n";
}

// The source the detection flags name (--cloud goes through RunSceneImportCloud).
std::unique_ptr<perception::SceneSource> ImportSource(const SceneImportArgs& args) {
  perception::DetectionOptions options;
  options.min_confidence = args.min_confidence;
  std::string error;
  if (!options.IsValid(&error)) throw scene::InputError("min-confidence", error);
  if (!args.detections.empty())
    return std::make_unique<perception::DetectionSource>(args.detections, options);
  throw scene::InputError("detections",
                          "nothing to import: give --detections D.json or --cloud C.pcd");
}

}  // namespace

perception::SimulatedDetectorOptions DetectorOptionsOf(const PerceptionArgs& perception) {
  if (perception.mode != "sim") {
    throw scene::InputError("perception",
                            "unknown perception '" + perception.mode + "' (none or sim)");
  }
  perception::SimulatedDetectorOptions options;
  options.position_noise = perception.noise;
  options.yaw_noise = perception.yaw_noise;
  options.miss_rate = perception.miss_rate;
  options.false_positive_rate = perception.false_positive_rate;
  options.seed = perception.seed;
  return options;
}

scene::Scene Perceive(scene::Scene truth, const PerceptionArgs& perception) {
  if (perception.mode == "none") return truth;
  const perception::SimulatedSource source(std::move(truth), DetectorOptionsOf(perception));
  perception::ImportedScene imported = source.Load();
  PrintWarnings(imported.warnings);
  return std::move(imported.scene);
}

int RunSceneImport(const SceneImportArgs& args) {
  return Guard(args.json, [&]() -> int {
    if (args.detections.empty())
      return Fail(args.json, kUsage, "usage",
                  "give what to import: --detections D.json or --cloud C.pcd");
    const std::unique_ptr<perception::SceneSource> source = ImportSource(args);
    const perception::ImportedScene imported = source->Load();
    scene::WriteSceneFile(imported.scene, args.output);
    ReportImport(args.json, source->Describe(), args.output, imported.scene, imported.warnings);
    return kDone;
  });
}

}  // namespace placewise::cli
