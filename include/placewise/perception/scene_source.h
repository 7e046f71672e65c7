// Every way a scene reaches placewise besides a hand-written file goes through one interface: a
// scene file, camera-frame detections, a point cloud, the simulated detector, a detector service.
//
//   std::unique_ptr<SceneSource> source = ...;          // DetectionSource, CloudSource, ...
//   ImportedScene imported = source->Load();             // throws scene::InputError
//   for (const std::string& w : imported.warnings) std::cerr << "warning: " << w << "\n";
//   Scene scene = std::move(imported.scene);              // table frame, docs/scene-format.md
//
// Real detections are imperfect: a source keeps an object that overlaps a neighbour or floats a
// little above the table, snaps it onto what is beneath and says so in `warnings`.
#pragma once

#include <string>
#include <vector>

#include <placewise/scene/scene.h>

namespace placewise::perception {

struct [[nodiscard]] ImportedScene {
  scene::Scene scene;
  // What was imperfect and how it was handled, each naming the objects concerned.
  std::vector<std::string> warnings;
};

class SceneSource {
 public:
  virtual ~SceneSource() = default;

  // The scene in the table frame. Bad input (a malformed file, an unknown class, a cloud with no
  // table in it) throws scene::InputError naming the problem.
  ImportedScene Load() const { return DoLoad(); }
  // Where the scene comes from, for messages: "detections D.json (2 frames)".
  virtual std::string Describe() const = 0;

 protected:
  virtual ImportedScene DoLoad() const = 0;
};

}  // namespace placewise::perception
