#include <placewise/agent/openai_model.h>

#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "agent/http.h"

namespace placewise::agent {
namespace {

using nlohmann::json;

constexpr const char* kDefaultBaseUrl = "https://api.openai.com/v1";

std::string EnvOrEmpty(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? std::string(value) : std::string();
}

std::string EndpointFor(std::string base_url) {
  base_url = internal::NormalizeBaseUrl(std::move(base_url));
  if (base_url.ends_with("/chat/completions")) return base_url;
  // "http://localhost:8000" means the server's OpenAI API, which lives under /v1.
  const std::size_t authority = base_url.find("://") + 3;
  if (base_url.find('/', authority) == std::string::npos) base_url += "/v1";
  return base_url + "/chat/completions";
}

bool Contains(const std::string& text, const char* part) {
  return text.find(part) != std::string::npos;
}

// A token count; 0 when the server left it out or wrote something else.
int CountOf(const json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer()) return 0;
  const auto value = it->get<long long>();
  return value < 0 || value > INT32_MAX ? 0 : static_cast<int>(value);
}

}  // namespace

OpenAIModel::OpenAIModel(std::string model, const ModelOptions& options)
    : model_(std::move(model)), options_(options) {
  if (model_.empty()) throw std::invalid_argument("openai: the model name is empty");
  internal::HttpOptionsFrom(options_);  // validates
  std::string base_url = options_.base_url;
  if (base_url.empty()) base_url = EnvOrEmpty("OPENAI_BASE_URL");
  if (base_url.empty()) base_url = kDefaultBaseUrl;
  endpoint_ = EndpointFor(std::move(base_url));
  api_key_ = EnvOrEmpty("OPENAI_API_KEY");
}

namespace internal {

ChatResult DecodeOpenAIChat(const HttpResponse& response, const std::string& server,
                            const std::vector<std::string>& secrets) {
  auto bad = [&](const std::string& why) {
    return ModelError(
        ModelError::Kind::kBadResponse, server, response.status,
        internal::Redact("model server " + server + " sent HTTP " +
                             std::to_string(response.status) + " that is not a chat completion (" +
                             why + "): " + internal::ErrorMessageOf(response.body),
                         secrets));
  };
  const json doc = json::parse(response.body, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) throw bad("not JSON");
  if (!doc.is_object()) throw bad("not a JSON object");
  const auto choices = doc.find("choices");
  if (choices == doc.end() || !choices->is_array() || choices->empty()) {
    throw bad(doc.contains("error") ? "an error instead of choices" : "no choices");
  }
  const json& choice = (*choices)[0];
  if (!choice.is_object() || !choice.contains("message") || !choice["message"].is_object()) {
    throw bad("no choices[0].message");
  }
  const json& message = choice["message"];
  ChatResult result;
  const auto content = message.find("content");
  if (content != message.end() && content->is_string()) {
    result.text = content->get<std::string>();
  } else if (content != message.end() && !content->is_null()) {
    throw bad("choices[0].message.content is not a string");
  } else if (const auto refusal = message.find("refusal");
             refusal != message.end() && refusal->is_string()) {
    result.text = refusal->get<std::string>();
  }
  if (const auto finish = choice.find("finish_reason");
      finish != choice.end() && finish->is_string()) {
    result.finish_reason = finish->get<std::string>();
  }
  if (const auto usage = doc.find("usage"); usage != doc.end() && usage->is_object()) {
    result.prompt_tokens = CountOf(*usage, "prompt_tokens");
    result.completion_tokens = CountOf(*usage, "completion_tokens");
  }
  result.raw = response.body;
  return result;
}

}  // namespace internal

ChatResult OpenAIModel::DoComplete(const ChatRequest& request) {
  json body = {{"model", model_}, {"messages", json::array()}};
  for (const ChatMessage& message : request.messages) {
    body["messages"].push_back({{"role", message.role}, {"content", message.content}});
  }
  body["temperature"] = request.temperature;
  if (request.seed) body["seed"] = *request.seed;
  if (!request.stop.empty()) body["stop"] = request.stop;
  body["max_tokens"] = request.max_tokens;
  if (!request.json_schema.empty()) {
    body["response_format"] = {{"type", "json_schema"},
                               {"json_schema",
                                {{"name", request.schema_name},
                                 {"schema", json::parse(request.json_schema)},
                                 {"strict", true}}}};
  }

  internal::HttpOptions http = internal::HttpOptionsFrom(options_);
  std::vector<std::string> headers;
  if (!api_key_.empty()) {
    headers.push_back("Authorization: Bearer " + api_key_);
    http.secrets.push_back(api_key_);
  }
  internal::HttpClient client(http);
  const internal::HttpResponse response = client.PostJson(
      endpoint_, headers, body.dump(-1, ' ', false, json::error_handler_t::replace));
  const std::string server = internal::RedactUrl(endpoint_);

  if (!response.ok()) {
    const std::string message = internal::ErrorMessageOf(response.body);
    if (response.status == 404 && Contains(message, "model") &&
        (Contains(message, "not found") || Contains(message, "does not exist"))) {
      throw ModelError(
          ModelError::Kind::kModelMissing, server, response.status,
          internal::Redact("model server " + server + " does not have the model '" + model_ +
                               "' (HTTP 404: " + message + "); check the model name" +
                               (Contains(message, "pull") ? " or run `ollama pull " + model_ + "`"
                                                          : std::string()),
                           http.secrets));
    }
    throw internal::StatusError(endpoint_, response, http.secrets);
  }

  return internal::DecodeOpenAIChat(response, server, http.secrets);
}

}  // namespace placewise::agent
