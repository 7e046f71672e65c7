#include <placewise/agent/language_model.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include <placewise/agent/ollama_model.h>
#include <placewise/agent/openai_model.h>
#include <placewise/agent/recorded_model.h>
#include <placewise/scene/limits.h>

namespace placewise::agent {
namespace {

void Validate(const ChatRequest& request) {
  if (request.messages.empty()) {
    throw std::invalid_argument("ChatRequest::messages: empty; a chat needs at least one message");
  }
  for (std::size_t i = 0; i < request.messages.size(); ++i) {
    const std::string& role = request.messages[i].role;
    if (role != "system" && role != "user" && role != "assistant") {
      throw std::invalid_argument("ChatRequest::messages[" + std::to_string(i) + "].role: '" +
                                  role + "'; expected system, user or assistant");
    }
  }
  if (request.max_tokens <= 0) {
    throw std::invalid_argument("ChatRequest::max_tokens: " + std::to_string(request.max_tokens) +
                                "; must be > 0");
  }
  if (!std::isfinite(request.temperature) || request.temperature < 0.0) {
    throw std::invalid_argument("ChatRequest::temperature: must be a number >= 0");
  }
  for (std::size_t i = 0; i < request.stop.size(); ++i) {
    if (request.stop[i].empty()) {
      throw std::invalid_argument("ChatRequest::stop[" + std::to_string(i) + "]: empty");
    }
  }
  if (!request.json_schema.empty()) {
    const nlohmann::json schema = nlohmann::json::parse(request.json_schema, nullptr, false);
    if (!schema.is_object()) {
      throw std::invalid_argument("ChatRequest::json_schema: not a JSON object");
    }
    if (request.schema_name.empty()) {
      throw std::invalid_argument("ChatRequest::schema_name: empty; a schema needs a name");
    }
  }
}

}  // namespace

ChatResult LanguageModel::Complete(const ChatRequest& request) {
  Validate(request);
  const auto start = std::chrono::steady_clock::now();
  ChatResult result = DoComplete(request);
  // A reply is text of a bounded size; anything else is the server's fault, not the user's.
  if (result.text.size() > scene::limits::kReplyBytes) {
    throw ModelError(ModelError::Kind::kBadResponse, name(), 0,
                     "model " + name() + " replied " + std::to_string(result.text.size()) +
                         " bytes, more than the limit of " +
                         std::to_string(scene::limits::kReplyBytes));
  }
  if (const std::size_t at = scene::InvalidUtf8At(result.text); at != std::string::npos) {
    throw ModelError(ModelError::Kind::kBadResponse, name(), 0,
                     "model " + name() + " replied text that is not UTF-8 (byte " +
                         std::to_string(at) + ")");
  }
  if (result.latency_ms <= 0.0) {
    result.latency_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  return result;
}

std::unique_ptr<LanguageModel> MakeLanguageModel(const std::string& spec,
                                                 const ModelOptions& options) {
  if (spec == "offline") return nullptr;
  const std::size_t colon = spec.find(':');
  const std::string backend = spec.substr(0, colon);
  const std::string model = colon == std::string::npos ? std::string() : spec.substr(colon + 1);
  if ((backend != "openai" && backend != "ollama") || model.empty()) {
    throw std::invalid_argument("model spec '" + spec +
                                "': expected offline, openai:MODEL or ollama:MODEL");
  }
  std::unique_ptr<LanguageModel> live;
  std::string name;
  if (options.recording != ModelOptions::Recording::kReplay) {
    if (backend == "openai") {
      live = std::make_unique<OpenAIModel>(model, options);
    } else {
      live = std::make_unique<OllamaModel>(model, options);
    }
    name = live->name();
  } else {
    name = backend + ":" + model;  // a replay needs no server
  }
  if (options.recording == ModelOptions::Recording::kOff) return live;
  return std::make_unique<RecordedModel>(std::move(live), name, options.recording,
                                         options.recording_path);
}

}  // namespace placewise::agent
