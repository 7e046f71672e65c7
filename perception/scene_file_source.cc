#include <placewise/perception/scene_file_source.h>

#include <placewise/scene/error.h>

namespace placewise::perception {

SceneFileSource::SceneFileSource(std::string path, scene::SceneReadOptions options)
    : path_(std::move(path)), options_(std::move(options)) {}

std::string SceneFileSource::Describe() const { return "scene file " + path_; }

ImportedScene SceneFileSource::DoLoad() const {
  scene::SceneReadOptions options = options_;
  const bool check = options.check_geometry;
  options.check_geometry = false;
  ImportedScene imported{scene::ReadSceneFile(path_, options), {}};
  if (!check) return imported;
  try {
    imported.warnings = scene::ValidateScene(imported.scene);
  } catch (const scene::InputError& e) {
    throw scene::InputError(e.field(), e.message() + " (in " + path_ + ")");
  }
  return imported;
}

}  // namespace placewise::perception
