#include "cli/support.h"

#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <placewise/agent/deadline.h>
#include <placewise/language/location.h>
#include <placewise/language/reference.h>
#include <placewise/scene/error.h>
#include <placewise/scene/limits.h>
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

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

void OnStopSignal(int signal) {
  g_stop_signal = signal;
  agent::RequestStop();
}

}  // namespace

void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = &OnStopSignal;
  sigemptyset(&action.sa_mask);
  // No SA_RESTART: a blocking read (a session's next line) returns. SA_RESETHAND: a second
  // signal takes its default action and ends the process.
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int StopSignal() { return g_stop_signal; }

std::string JsonText(const ordered_json& document) {
  return document.dump(2, ' ', false, ordered_json::error_handler_t::replace);
}

int Fail(bool json, int exit_code, const std::string& code, const std::string& message,
         const std::string& field, ordered_json details) {
  // Messages echo what came in; whatever slipped past the checks is escaped here.
  const std::string safe = scene::Printable(message, 2000);
  std::cerr << "placewise: " << safe << "\n";
  if (json) {
    ordered_json error;
    error["code"] = code;
    error["message"] = safe;
    if (!field.empty()) error["field"] = field;
    ordered_json out;
    out["error"] = error;
    if (!details.is_null()) {
      for (auto& [key, value] : details.items()) out[key] = value;
    }
    std::cout << JsonText(out) << "\n";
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
    // (e.message(), not e.what(): a C string ends at the first NUL)
    return Fail(json, kBadInput, "bad_input",
                e.field().empty() ? e.message() : e.field() + ": " + e.message(), e.field());
  } catch (const nlohmann::json::exception& e) {
    // Inputs are checked before they are read; this is a reader that missed a case.
    return Fail(json, kBadInput, "bad_input",
                std::string("the input could not be read (JSON error ") + std::to_string(e.id) +
                    ")");
  } catch (const std::length_error&) {
    return Fail(json, kBadInput, "too_large", "the input asks for more memory than there is");
  } catch (const std::bad_alloc&) {
    return Fail(json, kBadInput, "too_large", "the input asks for more memory than there is");
  } catch (const std::invalid_argument& e) {
    // placewise's own options checks (a model URL, a robot option) say what is wrong.
    return Fail(json, kBadInput, "bad_input", e.what());
  } catch (const std::exception& e) {
    return Fail(json, kBadInput, "internal_error",
                std::string("internal error (please report it with the input): ") + e.what());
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
    std::cout << JsonText(out) << "\n";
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
