// What every command shares, the point-cloud plug-in too: error reporting under the exit-code
// contract, numbers for output, reading scenes (a static library linked into both).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <placewise/scene/scene.h>
#include "cli/commands.h"

namespace placewise::cli {

// A number for JSON output; infinities (no obstacle at all) become null.
nlohmann::ordered_json Number(double value);
std::string Fixed(double value, int digits = 3);

// A document for stdout, indented; bytes that are not UTF-8 (none should reach here: inputs are
// checked) come out as U+FFFD instead of aborting the write.
std::string JsonText(const nlohmann::ordered_json& document);

// Prints an error on stderr and, for --json, as {"error": {...}} on stdout, with `details`
// merged at the top level. Returns `exit_code`.
int Fail(bool json, int exit_code, const std::string& code, const std::string& message,
         const std::string& field = "", nlohmann::ordered_json details = nullptr);

// SIGINT and SIGTERM ask running episodes to stop (agent::RequestStop): a plan ends at its next
// step and still writes its transcript's end and its JSON. A second signal ends the process.
void InstallStopHandlers();
// The signal that asked to stop (0: none).
int StopSignal();

// Runs a command, turning bad input of every kind into exit code 2 with a message naming it.
int Guard(bool json, const std::function<int()>& command);

// Reads a scene file, with real model meshes when asked (--models or $PLACEWISE_MODELS).
// `path` as given when it exists; else, when relative, the file of that name shipped with an
// installed placewise (<prefix>/share/placewise/<path>: "scenes/fruits.json",
// "eval/suites/paper.json"), when there is one.
std::string ShippedPath(const std::string& path);
scene::Scene ReadScene(const std::string& path, const ModelArgs& models);

// Writes a scene file for the option `flag` ("out-scene"): a path it cannot write is bad input
// naming that option.
void WriteSceneFor(const scene::Scene& scene, const std::string& path, const std::string& flag);

// What `scene import` reports, whatever the source: its warnings on stderr, then one line (or
// with --json one document: source, output, table, objects with id, class, position and yaw,
// warnings) on stdout.
void ReportImport(bool json, const std::string& source, const std::string& output,
                  const scene::Scene& scene, const std::vector<std::string>& warnings);

}  // namespace placewise::cli
