// A scene file (JSON, version 1; scene/scene_io.h) as a scene source: hand-written files are
// checked strictly, files written by `placewise scene import` keep their overlaps as warnings.
//
//   SceneFileSource source("scenes/breakfast.json");
//   ImportedScene imported = source.Load();
#pragma once

#include <string>

#include <placewise/perception/scene_source.h>
#include <placewise/scene/scene_io.h>

namespace placewise::perception {

class SceneFileSource : public SceneSource {
 public:
  explicit SceneFileSource(std::string path, scene::SceneReadOptions options = {});

  std::string Describe() const override;

 protected:
  ImportedScene DoLoad() const override;

 private:
  std::string path_;
  scene::SceneReadOptions options_;
};

}  // namespace placewise::perception
