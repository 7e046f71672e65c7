#include <placewise/agent/ollama_model.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "agent/http.h"

namespace placewise::agent {
namespace {

using nlohmann::json;

constexpr const char* kDefaultBaseUrl = "http://localhost:11434";

bool Contains(const std::string& text, const char* part) {
  return text.find(part) != std::string::npos;
}

// A token count; -1 when the server left it out or wrote something else.
int CountOf(const json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer()) return -1;
  const auto value = it->get<long long>();
  return value < 0 || value > INT32_MAX ? -1 : static_cast<int>(value);
}

}  // namespace

OllamaModel::OllamaModel(std::string model, const ModelOptions& options)
    : model_(std::move(model)), options_(options) {
  if (model_.empty()) throw std::invalid_argument("ollama: the model name is empty");
  internal::HttpOptionsFrom(options_);  // validates
  if (options_.num_ctx <= 0) {
    throw std::invalid_argument("ModelOptions::num_ctx: " + std::to_string(options_.num_ctx) +
                                "; must be > 0");
  }
  std::string base_url = internal::NormalizeBaseUrl(
      options_.base_url.empty() ? std::string(kDefaultBaseUrl) : options_.base_url);
  endpoint_ = base_url.ends_with("/api/chat") ? base_url : base_url + "/api/chat";
}

int OllamaModel::EstimatePromptTokens(const std::vector<ChatMessage>& messages) {
  long long units = 0;
  for (const ChatMessage& message : messages) {
    bool in_blank = false;
    for (unsigned char c : message.content) {
      const bool blank = std::isspace(c) != 0;
      if (!blank || !in_blank) ++units;
      in_blank = blank;
    }
  }
  return static_cast<int>((units + 3) / 4);
}

namespace internal {

ChatResult DecodeOllamaChat(const HttpResponse& response, const std::string& server) {
  auto bad = [&](const std::string& why) {
    return ModelError(ModelError::Kind::kBadResponse, server, response.status,
                      "ollama server " + server + " sent HTTP " + std::to_string(response.status) +
                          " that is not a chat reply (" + why +
                          "): " + internal::ErrorMessageOf(response.body));
  };
  const json doc = json::parse(response.body, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) throw bad("not JSON");
  if (!doc.is_object()) throw bad("not a JSON object");
  const auto message = doc.find("message");
  if (message == doc.end() || !message->is_object()) {
    throw bad(doc.contains("error") ? "an error instead of a message" : "no message");
  }
  const auto content = message->find("content");
  if (content == message->end() || !content->is_string()) throw bad("no message.content");

  ChatResult result;
  result.text = content->get<std::string>();
  if (const auto reason = doc.find("done_reason"); reason != doc.end() && reason->is_string()) {
    result.finish_reason = reason->get<std::string>();
  } else {
    const auto done = doc.find("done");
    result.finish_reason = done != doc.end() && done->is_boolean() && *done ? "stop" : "";
  }
  result.prompt_tokens = std::max(CountOf(doc, "prompt_eval_count"), 0);
  result.completion_tokens = std::max(CountOf(doc, "eval_count"), 0);
  result.raw = response.body;
  return result;
}

}  // namespace internal

ChatResult OllamaModel::DoComplete(const ChatRequest& request) {
  json body = {{"model", model_}, {"messages", json::array()}, {"stream", false}};
  for (const ChatMessage& message : request.messages) {
    body["messages"].push_back({{"role", message.role}, {"content", message.content}});
  }
  if (!request.json_schema.empty()) body["format"] = json::parse(request.json_schema);
  json model_options = {{"temperature", request.temperature}};
  if (request.seed) model_options["seed"] = *request.seed;
  model_options["num_ctx"] = options_.num_ctx;
  if (!request.stop.empty()) model_options["stop"] = request.stop;
  model_options["num_predict"] = request.max_tokens;
  body["options"] = std::move(model_options);

  internal::HttpClient client(internal::HttpOptionsFrom(options_));
  const internal::HttpResponse response =
      client.PostJson(endpoint_, {}, body.dump(-1, ' ', false, json::error_handler_t::replace));
  const std::string server = internal::RedactUrl(endpoint_);

  if (!response.ok()) {
    const std::string message = internal::ErrorMessageOf(response.body);
    if (response.status == 404 && Contains(message, "model") && Contains(message, "not found")) {
      throw ModelError(ModelError::Kind::kModelMissing, server, response.status,
                       "ollama server " + server + " does not have the model '" + model_ +
                           "' (HTTP 404: " + message + "); run `ollama pull " + model_ + "`");
    }
    throw internal::StatusError(endpoint_, response, {});
  }

  ChatResult result = internal::DecodeOllamaChat(response, server);
  const int prompt_count = result.prompt_tokens;

  if (prompt_count > 0) {
    const int estimate = EstimatePromptTokens(request.messages);
    const bool truncated = prompt_count >= options_.num_ctx ||
                           (estimate >= options_.num_ctx / 2 && prompt_count < estimate / 2);
    if (truncated && !prompt_truncated_.exchange(true)) {
      std::cerr << "placewise: warning: " << name() << ": the prompt was probably truncated: "
                << "Ollama evaluated " << prompt_count << " prompt tokens with num_ctx "
                << options_.num_ctx << ", about " << estimate
                << " were sent; raise num_ctx (ModelOptions::num_ctx)\n";
    }
  }
  return result;
}

}  // namespace placewise::agent
