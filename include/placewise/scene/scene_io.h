// Scene files (JSON, version 1) — read, validate, write.
//
//   Scene scene = ReadSceneFile("scenes/breakfast.json");   // throws InputError on bad input
//   std::string text = WriteScene(scene);                    // parses back to the same scene
//
// Format (docs/scene-format.md):
//   { "version": 1, "table": {"size": [0.9, 0.6]},
//     "objects": [ {"id": "029_plate", "position": [0.05, 0.0, 0.0]},
//                  {"id": "apple_2", "class": "013_apple", "position": [0.2, -0.1, 0], "yaw": 0.4},
//                  {"id": "box_a", "class": "custom", "shape": {"box": [0.1, 0.1, 0.05]},
//                   "position": [0.3, -0.2, 0]} ],
//     "held": null }
// `class` defaults to `id`. Custom shapes: {"box": [sx, sy, sz]}, {"cylinder": {"radius",
// "height"}} or {"mesh": "file.ply", "scale": 0.001}. An optional "color" names a catalog colour.
// `held` is null or an object without a position. Every problem — malformed JSON, an unknown or
// misspelt field, an unknown class, NaN, a negative size, an object off the table or floating, a
// duplicate id, interpenetrating objects — is an InputError naming the field; nothing is silently
// fixed.
// Imported scenes (perception) carry "source": {"imported_from": "detections D.json"}: their
// small overlaps are warnings rather than errors (ValidateScene), and a catalog object lying on
// its side there takes "shape": {"box": [sx, sy, sz]}, the box it presents.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/scene/catalog.h>
#include <placewise/scene/scene.h>

namespace placewise::scene {

struct SceneReadOptions {
  const Catalog* catalog = &Catalog::Builtin();
  // Relative mesh paths are taken from here (ReadSceneFile sets the file's folder).
  std::string base_dir;
  // Geometric checks (on the table, resting on something, no interpenetration). Off only for
  // code that repairs imperfect scenes itself (perception imports).
  bool check_geometry = true;
  // Real model meshes for the catalog classes instead of their primitives.
  std::optional<ModelMeshes> meshes;
};

Scene ParseScene(std::string_view json_text, const SceneReadOptions& options = {});
Scene ReadSceneFile(const std::string& path, SceneReadOptions options = {});

// The geometric checks of ParseScene, for scenes built in code. A scene with `imported_from`
// keeps overlapping footprints, and footprints a little past the table edge with their centre on
// it: those come back as warnings naming the objects instead of errors.
std::vector<std::string> ValidateScene(const Scene& scene);

// Version-1 JSON, two-space indented; doubles printed so that they read back bit for bit.
std::string WriteScene(const Scene& scene);
void WriteSceneFile(const Scene& scene, const std::string& path);

// Reads a whole file; throws InputError naming the path when it cannot.
std::string ReadTextFile(const std::string& path, const std::string& what = "file");

}  // namespace placewise::scene
