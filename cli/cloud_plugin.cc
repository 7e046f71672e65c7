// The point-cloud plug-in of the command line (libplacewise_cli_cloud.so): `scene render-rgbd`
// and `scene import --cloud`, with PCL, VTK and OpenCV's calib3d behind them. The binary loads it
// only for these commands (cli/perception_commands.cc), so that every other command starts
// without the 60-odd shared libraries they bring.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include <placewise/perception/camera.h>
#include <placewise/perception/cloud.h>
#include <placewise/perception/rgbd.h>
#include <placewise/scene/error.h>
#include <placewise/scene/names.h>
#include <placewise/scene/scene_io.h>
#include "cli/perception_commands.h"
#include "cli/support.h"

namespace placewise::cli {

using nlohmann::ordered_json;

namespace {

std::unique_ptr<perception::SceneSource> MakeCloudSource(const ImportCloudArgs& args) {
  perception::CloudOptions options;
  options.voxel_leaf = args.voxel;
  options.plane_distance = args.plane_distance;
  options.min_score = args.min_score;
  if (!args.camera.empty()) {
    options.cloud_to_table = perception::ReadBopCamera(args.camera).camera_to_table;
  }
  options.Validate();
  return std::make_unique<perception::CloudSource>(args.cloud, options);
}

}  // namespace

int RenderRgbd(const RenderRgbdArgs& args) {
  return Guard(args.json, [&]() -> int {
    const scene::Scene scene = ReadScene(args.scene, args.models);
    perception::Camera camera = perception::DefaultCamera(scene.table, args.width, args.height);
    if (!args.camera.empty()) camera = perception::ReadBopCamera(args.camera);
    const perception::RgbdImage image = perception::RenderRgbd(scene, camera);
    perception::WriteRgbd(image, camera, args.output);
    const perception::PointCloud cloud =
        perception::CloudOf(image, camera, perception::CloudFrame::kCamera);
    const std::string cloud_path = (std::filesystem::path(args.output) / "cloud.pcd").string();
    perception::WritePointCloud(cloud, cloud_path);
    const Eigen::Vector3d position = camera.camera_to_table.translation();
    if (args.json) {
      ordered_json out;
      out["output"] = args.output;
      out["width"] = camera.width;
      out["height"] = camera.height;
      out["camera_position"] = {position.x(), position.y(), position.z()};
      out["points"] = cloud.size();
      out["files"] = {"rgb.png", "depth.png", "scene_camera.json", "cloud.pcd"};
      std::cout << JsonText(out) << "\n";
    } else {
      std::cout << "Wrote " << args.output << "/rgb.png, depth.png, scene_camera.json and "
                << "cloud.pcd (" << cloud.size() << " points): " << camera.width << " x "
                << camera.height << " from (" << Fixed(position.x()) << ", " << Fixed(position.y())
                << ", " << Fixed(position.z()) << ")\n";
    }
    return kDone;
  });
}

int ImportCloud(const ImportCloudArgs& args) {
  return Guard(args.json, [&]() -> int {
    const std::unique_ptr<perception::SceneSource> source = MakeCloudSource(args);
    const perception::ImportedScene imported = source->Load();
    scene::WriteSceneFile(imported.scene, args.output);
    ReportImport(args.json, source->Describe(), args.output, imported.scene, imported.warnings);
    return kDone;
  });
}

}  // namespace placewise::cli

// The entry points the binary looks up; each runs under Guard, like every command.
extern "C" int placewise_cli_render_rgbd(const placewise::cli::RenderRgbdArgs* args) {
  return placewise::cli::RenderRgbd(*args);
}

extern "C" int placewise_cli_import_cloud(const placewise::cli::ImportCloudArgs* args) {
  return placewise::cli::ImportCloud(*args);
}
