#include <placewise/agent/placing_reasoner.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include <placewise/language/location.h>
#include <placewise/scene/error.h>
#include <placewise/scene/names.h>
#include "scene/json_util.h"

namespace placewise::agent {
namespace {

using nlohmann::json;

std::string Replace(std::string text, const std::string& key, const std::string& value) {
  for (std::size_t at = text.find(key); at != std::string::npos;
       at = text.find(key, at + value.size())) {
    text.replace(at, key.size(), value);
  }
  return text;
}

// The outermost JSON object in a reply that may wrap it in prose or ``` fences.
std::string JsonObjectIn(const std::string& text) {
  const std::size_t open = text.find('{');
  if (open == std::string::npos) throw scene::InputError("", "the answer holds no JSON object");
  const std::size_t close = text.rfind('}');
  // An object that never closes (the reply hit max_tokens) goes to the parser as it is, so that
  // the error, fed back for repair, says where the JSON stops rather than that there is none.
  if (close == std::string::npos || close < open) return text.substr(open);
  return text.substr(open, close - open + 1);
}

}  // namespace

ReasonerResult PhraseReasoner::Reason(const scene::Scene& scene, const std::string& object,
                                      const std::string& where) {
  ReasonerResult result;
  try {
    result.constraints = language::ParsePlacementPhrase(where, scene, object);
  } catch (const scene::InputError& e) {
    result.error = e.message();
  }
  return result;
}

std::string DescribeSceneForModel(const scene::Scene& scene) {
  std::string out;
  char line[512];
  for (const scene::Object& o : scene.objects) {
    const scene::Resting resting = scene.RestingOn(o);
    const std::string on = resting.kind == scene::Resting::Kind::kOnTop ? ", on " + resting.id
                           : resting.kind == scene::Resting::Kind::kInside
                               ? ", inside " + resting.id
                               : "";
    std::string flags;
    if (o.is_support()) flags += ", support";
    if (o.is_container()) flags += ", container";
    std::snprintf(line, sizeof line,
                  "- %s: %s (class %s), categories [%s], colour %s, size %.2f x %.2f x %.2f m, at "
                  "(%.2f, %.2f, %.2f)%s%s\n",
                  o.id.c_str(), o.name.c_str(), o.class_id.c_str(),
                  scene::JoinList(o.categories).c_str(),
                  o.color.empty() ? "unknown" : o.color.c_str(), o.shape.size.x(), o.shape.size.y(),
                  o.shape.size.z(), o.position.x(), o.position.y(), o.position.z(), on.c_str(),
                  flags.c_str());
    out += line;
  }
  if (scene.objects.empty()) out += "- (the table is empty)\n";
  return out;
}

constraints::ConstraintSet ParseModelConstraints(const std::string& text, const scene::Scene& scene,
                                                 const std::string& object) {
  json document = scene::ParseJsonDocument(JsonObjectIn(text), "constraint");
  if (!document.is_object()) throw scene::InputError("", "expected a JSON object");
  // The schema's strict form spells absent fields as null or empty lists: drop them.
  if (document.contains("constraints") && document["constraints"].is_array()) {
    for (json& c : document["constraints"]) {
      if (!c.is_object()) continue;
      for (const char* key : {"region", "frame", "reference"}) {
        if (!c.contains(key)) continue;
        const json& value = c[key];
        if (value.is_null() || (value.is_string() && value.get<std::string>() == "none") ||
            (value.is_array() && value.empty())) {
          c.erase(key);
        }
      }
    }
  }
  constraints::ConstraintSet set = constraints::ParseConstraintSet(document.dump(), &scene);
  if (set.object != object) {
    throw scene::InputError("object",
                            "the object to place is " + object + ", not '" + set.object + "'");
  }
  return set;
}

ModelReasoner::ModelReasoner(LanguageModel& model, std::string prompt, std::string schema)
    : model_(model), prompt_(std::move(prompt)), schema_(std::move(schema)) {}

ReasonerResult ModelReasoner::Reason(const scene::Scene& scene, const std::string& object,
                                     const std::string& where) {
  ReasonerResult result;
  std::string prompt = Replace(prompt_, "{scene}", DescribeSceneForModel(scene));
  prompt = Replace(prompt, "{object}", object);
  prompt = Replace(prompt, "{where}", where);
  ChatRequest request;
  request.messages = {{"user", prompt}};
  request.json_schema = schema_;
  request.schema_name = "placement_constraints";
  request.max_tokens = 400;
  for (int attempt = 0; attempt < 2; ++attempt) {
    const ChatResult reply = model_.Complete(request);
    result.calls.push_back({attempt == 0 ? "placer" : "placer repair", reply.text, reply.latency_ms,
                            reply.prompt_tokens, reply.completion_tokens});
    try {
      result.constraints = ParseModelConstraints(reply.text, scene, object);
      result.error.clear();  // a repaired answer: the first answer's error no longer applies
      return result;
    } catch (const scene::InputError& e) {
      result.error = std::string("the placing model's answer is invalid: ") + e.what();
      request.messages.push_back({"assistant", reply.text});
      request.messages.push_back(
          {"user",
           std::string("That answer is not valid: ") + e.what() +
               ". Answer again with the corrected JSON only, using only ids of the scene."});
    }
  }
  return result;
}

}  // namespace placewise::agent
