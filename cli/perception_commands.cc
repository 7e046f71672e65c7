#include "cli/perception_commands.h"

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include <placewise/perception/camera.h>
#include <placewise/perception/cloud.h>
#include <placewise/perception/rgbd.h>
#include <placewise/scene/error.h>
#include <placewise/scene/names.h>
#include <placewise/scene/scene_io.h>
#include "cli/common.h"

namespace placewise::cli {

using nlohmann::ordered_json;

CLI::App* AddRenderRgbdCommand(CLI::App& scene_command, RenderRgbdArgs& args) {
  CLI::App* command = scene_command.add_subcommand(
      "render-rgbd",
      "Render what a camera sees of a scene: DIR/rgb.png, depth.png (16-bit mm), "
      "scene_camera.json (BOP) and cloud.pcd (camera frame)");
  command->add_option("scene", args.scene, "Scene file")->required();
  command->add_option("-o,--output", args.output, "Directory to write")->required();
  command->add_option("--width", args.width, "Image width in pixels (default 640)")
      ->check(CLI::Range(16, 8192));
  command->add_option("--height", args.height, "Image height in pixels (default 480)")
      ->check(CLI::Range(16, 8192));
  command->add_option("--camera", args.camera,
                      "A BOP scene_camera.json to render with (world = table frame) instead of "
                      "the default camera on the robot's side, 45° down");
  command->add_flag("--json", args.json, "One JSON document on stdout");
  command->add_option("--models", args.models.dir,
                      "Folder of BOP model meshes (default: $PLACEWISE_MODELS)");
  command->add_option("--model-set", args.models.set, "ycb_ichores (default) or ycbv");
  return command;
}

CLI::Option* AddImportCloudOptions(CLI::App& import_command, ImportCloudArgs& args) {
  CLI::Option* cloud =
      import_command.add_option("--cloud", args.cloud, "Point cloud (PCD or PLY, optional RGB)");
  import_command.add_option(
      "--camera", args.camera,
      "BOP scene_camera.json whose pose places the cloud (in that camera's frame) on the "
      "table, instead of finding the table frame from the plane");
  import_command.add_option("--voxel", args.voxel, "Voxel filter leaf in metres (default 0.005)");
  import_command.add_option("--plane-distance", args.plane_distance,
                            "RANSAC distance to the table plane in metres (default 0.006)");
  import_command.add_option(
      "--min-score", args.min_score,
      "Below this class score (0-1) a cluster becomes unknown_N (default 0.2)");
  return cloud;
}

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

int RunRenderRgbd(const RenderRgbdArgs& args) {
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
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << "Wrote " << args.output << "/rgb.png, depth.png, scene_camera.json and "
                << "cloud.pcd (" << cloud.size() << " points): " << camera.width << " x "
                << camera.height << " from (" << Fixed(position.x()) << ", " << Fixed(position.y())
                << ", " << Fixed(position.z()) << ")\n";
    }
    return kDone;
  });
}

int RunSceneImportCloud(const ImportCloudArgs& args) {
  return Guard(args.json, [&]() -> int {
    const std::unique_ptr<perception::SceneSource> source = MakeCloudSource(args);
    const perception::ImportedScene imported = source->Load();
    for (const std::string& warning : imported.warnings) {
      std::cerr << "warning: " << warning << "\n";
    }
    scene::WriteSceneFile(imported.scene, args.output);
    const scene::Scene& scene = imported.scene;
    if (args.json) {
      ordered_json out;
      out["source"] = source->Describe();
      out["output"] = args.output;
      out["table"] = {scene.table.size.x(), scene.table.size.y()};
      ordered_json objects = ordered_json::array();
      for (const scene::Object& object : scene.objects) {
        objects.push_back(
            {{"id", object.id},
             {"class", object.class_id},
             {"position", {object.position.x(), object.position.y(), object.position.z()}},
             {"yaw", object.yaw}});
      }
      out["objects"] = objects;
      out["warnings"] = imported.warnings;
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << "Imported " << scene.objects.size() << " object"
                << (scene.objects.size() == 1 ? "" : "s") << " on a "
                << Fixed(scene.table.size.x(), 2) << " x " << Fixed(scene.table.size.y(), 2)
                << " m table from " << source->Describe() << " into " << args.output;
      if (!scene.objects.empty()) std::cout << ": " << scene::JoinList(scene.ids());
      std::cout << "\n";
    }
    return kDone;
  });
}

}  // namespace placewise::cli
