#include <placewise/agent/prompts.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>

#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>
#include "scene/json_util.h"

namespace placewise::agent {

// Embedded at build time (agent/CMakeLists.txt).
extern const std::string_view kPlannerPrompt;
extern const std::string_view kPlacerPrompt;
extern const std::string_view kConstraintsSchema;

namespace {

std::string Override(const std::string& dir, const char* name, std::string_view builtin) {
  if (dir.empty()) return std::string(builtin);
  const std::filesystem::path path = std::filesystem::path(dir) / name;
  if (!std::filesystem::exists(path)) return std::string(builtin);
  return scene::ReadTextFile(path.string(), "prompt-dir");
}

void Require(const std::string& text, const char* name, std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    if (text.find(key) == std::string::npos) {
      throw scene::InputError("prompt-dir", std::string(name) + " has no " + key + " placeholder");
    }
  }
}

}  // namespace

Prompts LoadPrompts(const std::string& dir) {
  if (!dir.empty() && !std::filesystem::is_directory(dir)) {
    throw scene::InputError("prompt-dir", "'" + dir + "' is not a folder");
  }
  Prompts prompts;
  prompts.planner = Override(dir, "planner.txt", kPlannerPrompt);
  prompts.placer = Override(dir, "placer.txt", kPlacerPrompt);
  prompts.schema = Override(dir, "constraints.schema.json", kConstraintsSchema);
  Require(prompts.planner, "planner.txt",
          {"{tools}", "{tool_names}", "{input}", "{agent_scratchpad}"});
  Require(prompts.placer, "placer.txt", {"{scene}", "{object}", "{where}"});
  (void)scene::ParseJsonDocument(prompts.schema, "constraints.schema.json");
  return prompts;
}

}  // namespace placewise::agent
