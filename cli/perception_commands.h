// The perception commands of `placewise scene`: render-rgbd (a synthetic RGB-D view of a scene)
// and import --cloud (a point cloud to a scene file). Their options are the binary's; their work
// is done by the point-cloud plug-in (cli/cloud_plugin.cc), loaded when one of them runs.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "cli/commands.h"

namespace placewise::cli {

struct RenderRgbdArgs {
  std::string scene;
  ModelArgs models;
  std::string output;  // directory
  int width = 640;
  int height = 480;
  std::string camera;  // a scene_camera.json to render with instead of the default camera
  bool json = false;
};

struct ImportCloudArgs {
  std::string cloud;
  std::string output;
  std::string camera;  // scene_camera.json: the cloud is in this camera's frame, pose known
  double voxel = 0.005;
  double plane_distance = 0.006;
  double min_score = 0.2;
  bool json = false;
};

// `scene render-rgbd S.json -o DIR [--width W --height H] [--camera scene_camera.json]`.
CLI::App* AddRenderRgbdCommand(CLI::App& scene_command, RenderRgbdArgs& args);
// The options `scene import --cloud C.pcd -o S.json` takes for a cloud; returns --cloud, for the
// caller to make it required or exclusive with the other sources.
CLI::Option* AddImportCloudOptions(CLI::App& import_command, ImportCloudArgs& args);

// Load the plug-in (once) and run the command in it; a plug-in that is missing or cannot be
// loaded is an error naming where it was looked for (exit 2).
int RunRenderRgbd(const RenderRgbdArgs& args);
int RunSceneImportCloud(const ImportCloudArgs& args);

}  // namespace placewise::cli
