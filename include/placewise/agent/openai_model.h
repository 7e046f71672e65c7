// A LanguageModel on any OpenAI-compatible /v1/chat/completions server: OpenAI, vLLM,
// llama.cpp's server, LM Studio, Ollama's /v1.
//
//   ModelOptions options;
//   options.base_url = "http://localhost:8000/v1";  // else $OPENAI_BASE_URL, else OpenAI
//   OpenAIModel model("Qwen/Qwen2.5-7B-Instruct", options);  // key from $OPENAI_API_KEY
//   ChatResult reply = model.Complete(request);
//
// A JSON schema goes out as OpenAI's structured output, `response_format: {"type":
// "json_schema", "json_schema": {"name", "schema", "strict": true}}`. The API key is sent as
// `Authorization: Bearer` only, and scrubbed from every error message.
#pragma once

#include <string>

#include <placewise/agent/language_model.h>

namespace placewise::agent {

class OpenAIModel final : public LanguageModel {
 public:
  // Throws std::invalid_argument on an empty model name or invalid options.
  OpenAIModel(std::string model, const ModelOptions& options);

  std::string name() const override { return "openai:" + model_; }
  // The chat completions URL requests go to (a base URL without a path gets /v1 first).
  const std::string& endpoint() const { return endpoint_; }

 protected:
  ChatResult DoComplete(const ChatRequest& request) override;

 private:
  std::string model_;
  std::string endpoint_;
  std::string api_key_;
  ModelOptions options_;
};

}  // namespace placewise::agent
