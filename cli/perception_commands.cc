#include "cli/perception_commands.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "cli/support.h"

#ifndef PLACEWISE_PLUGIN_RELDIR
#define PLACEWISE_PLUGIN_RELDIR "../lib/placewise"
#endif

namespace placewise::cli {
namespace {

// The plug-in, loaded once per process: $PLACEWISE_PLUGIN_DIR, else beside the binary (the build
// tree), else <prefix>/lib/placewise (an install, wherever the prefix has moved).
void* CloudPlugin() {
  static void* handle = [] {
    namespace fs = std::filesystem;
    constexpr const char* kFile = "libplacewise_cli_cloud.so";
    std::vector<fs::path> candidates;
    if (const char* dir = std::getenv("PLACEWISE_PLUGIN_DIR"); dir && *dir) {
      candidates.push_back(fs::path(dir) / kFile);
    } else {
      std::error_code error;
      const fs::path self = fs::read_symlink("/proc/self/exe", error);
      if (!error) {
        candidates.push_back(self.parent_path() / kFile);
        candidates.push_back(self.parent_path() / PLACEWISE_PLUGIN_RELDIR / kFile);
      }
    }
    std::string tried;
    for (const fs::path& path : candidates) {
      std::error_code error;
      if (!fs::exists(path, error)) {
        tried += (tried.empty() ? "" : ", ") + path.lexically_normal().string();
        continue;
      }
      if (void* loaded = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) return loaded;
      throw std::runtime_error("cannot load the point-cloud plug-in " + path.string() + ": " +
                               dlerror());
    }
    throw std::runtime_error(
        "the point-cloud commands need the plug-in libplacewise_cli_cloud.so, not found (looked "
        "for " + tried + "); reinstall placewise or set PLACEWISE_PLUGIN_DIR to its folder");
  }();
  return handle;
}

template <typename Args>
int RunInPlugin(const char* symbol, const Args& args) {
  return Guard(args.json, [&]() -> int {
    using Entry = int (*)(const Args*);
    void* address = dlsym(CloudPlugin(), symbol);
    if (!address) {
      throw std::runtime_error(std::string("the point-cloud plug-in lacks ") + symbol +
                               " (it belongs to another version of placewise)");
    }
    return reinterpret_cast<Entry>(address)(&args);
  });
}

}  // namespace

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

int RunRenderRgbd(const RenderRgbdArgs& args) {
  return RunInPlugin("placewise_cli_render_rgbd", args);
}

int RunSceneImportCloud(const ImportCloudArgs& args) {
  return RunInPlugin("placewise_cli_import_cloud", args);
}

}  // namespace placewise::cli
