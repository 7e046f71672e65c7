#include "cli/support.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <placewise/language/location.h>
#include <placewise/language/reference.h>
#include <placewise/scene/error.h>
#include <placewise/scene/names.h>
#include <placewise/scene/scene_io.h>

namespace placewise::cli {

using nlohmann::ordered_json;

ordered_json Number(double value) {
  return std::isfinite(value) ? ordered_json(value) : ordered_json(nullptr);
}

std::string Fixed(double value, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

int Fail(bool json, int exit_code, const std::string& code, const std::string& message,
         const std::string& field, ordered_json details) {
  std::cerr << "placewise: " << message << "\n";
  if (json) {
    ordered_json error;
    error["code"] = code;
    error["message"] = message;
    if (!field.empty()) error["field"] = field;
    ordered_json out;
    out["error"] = error;
    if (!details.is_null()) {
      for (auto& [key, value] : details.items()) out[key] = value;
    }
    std::cout << out.dump(2) << "\n";
  }
  return exit_code;
}

int Guard(bool json, const std::function<int()>& command) {
  try {
    return command();
  } catch (const language::ReferenceError& e) {
    const bool ambiguous = e.kind() == language::ReferenceError::Kind::kAmbiguous;
    ordered_json details;
    details["candidates"] = e.candidates();
    return Fail(json, kBadInput, ambiguous ? "ambiguous_reference" : "unknown_reference",
                e.message(), "", details);
  } catch (const language::OffTableError& e) {
    // Understood, but the place is not the table's: a refusal, not bad input.
    return Fail(json, kInfeasible, "off_table", e.message(), e.field());
  } catch (const language::PhraseError& e) {
    return Fail(json, kBadInput, "not_understood", e.message(), e.field());
  } catch (const scene::InputError& e) {
    return Fail(json, kBadInput, "bad_input", e.what(), e.field());
  } catch (const std::exception& e) {
    return Fail(json, kBadInput, "error", e.what());
  }
}

std::string ShippedPath(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (path.empty() || fs::exists(path, error) || fs::path(path).is_absolute()) return path;
  // The command's own prefix: <prefix>/bin/placewise → <prefix>/share/placewise/<path>.
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (error) return path;
  const fs::path shipped = self.parent_path().parent_path() / "share" / "placewise" / path;
  return fs::exists(shipped, error) ? shipped.string() : path;
}

scene::Scene ReadScene(const std::string& given, const ModelArgs& models) {
  const std::string path = ShippedPath(given);
  scene::SceneReadOptions options;
  std::string dir = models.dir;
  if (dir.empty()) {
    if (const char* env = std::getenv("PLACEWISE_MODELS")) dir = env;
  }
  if (!dir.empty()) {
    scene::ModelMeshes meshes;
    meshes.dir = dir;
    if (!models.set.empty()) {
      meshes.set = models.set;
    } else if (const char* env = std::getenv("PLACEWISE_MODEL_SET")) {
      meshes.set = env;
    }
    if (meshes.set != "ycbv" && meshes.set != "ycb_ichores") {
      throw scene::InputError("model-set",
                              "unknown model set '" + meshes.set + "' (ycbv or ycb_ichores)");
    }
    options.meshes = meshes;
  }
  return scene::ReadSceneFile(path, options);
}

void WriteSceneFor(const scene::Scene& scene, const std::string& path, const std::string& flag) {
  try {
    scene::WriteSceneFile(scene, path);
  } catch (const scene::InputError& e) {
    throw scene::InputError(flag, e.message());
  }
}

void ReportImport(bool json, const std::string& source, const std::string& output,
                  const scene::Scene& scene, const std::vector<std::string>& warnings) {
  for (const std::string& warning : warnings) std::cerr << "placewise: warning: " << warning << "\n";
  if (json) {
    ordered_json out;
    out["source"] = source;
    out["output"] = output;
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
    out["warnings"] = warnings;
    std::cout << out.dump(2) << "\n";
    return;
  }
  const std::size_t n = scene.objects.size();
  std::cout << "Imported " << n << " object" << (n == 1 ? "" : "s") << " on a "
            << Fixed(scene.table.size.x(), 2) << " x " << Fixed(scene.table.size.y(), 2)
            << " m table from " << source << " into " << output;
  if (n > 0) std::cout << ": " << scene::JoinList(scene.ids());
  if (!warnings.empty()) {
    std::cout << " (" << warnings.size() << " warning" << (warnings.size() == 1 ? "" : "s")
              << " on stderr)";
  }
  std::cout << "\n";
}

}  // namespace placewise::cli
