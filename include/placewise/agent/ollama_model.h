// A LanguageModel on Ollama's native /api/chat (not streamed).
//
//   ModelOptions options;            // base_url empty: http://localhost:11434
//   options.num_ctx = 16384;         // Ollama silently truncates prompts longer than this
//   OllamaModel model("llama3:70b", options);
//   ChatResult reply = model.Complete(request);
//   if (model.prompt_truncated()) { ... }
//
// A JSON schema goes out as `format`; temperature, seed, num_ctx, stop and num_predict
// (= max_tokens) as `options`. A 404 "model ... not found" fails at once as kModelMissing, with
// a message that says `ollama pull <model>`.
//
// Truncation: Ollama cuts a prompt that does not fit num_ctx without an error. After each reply,
// with N = prompt_eval_count (absent or 0, as older servers send for a cached prompt: no check)
// and E = an estimate of the prompt's tokens (non-blank bytes plus blank runs of the messages,
// over 4; real tokenizers give 1.5-4 such bytes per token, so E is rarely more than 1.3 times
// too high), the prompt counts as truncated when N >= num_ctx, or when E >= num_ctx / 2 (the
// prompt can be near the limit at all) and N < E / 2 (clearly fewer tokens arrived than were
// sent). The first time, a warning goes to stderr and prompt_truncated() turns true.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include <placewise/agent/language_model.h>

namespace placewise::agent {

class OllamaModel final : public LanguageModel {
 public:
  // Throws std::invalid_argument on an empty model name or invalid options.
  OllamaModel(std::string model, const ModelOptions& options);

  std::string name() const override { return "ollama:" + model_; }
  const std::string& endpoint() const { return endpoint_; }
  // True once a reply showed that Ollama truncated the prompt (see above).
  bool prompt_truncated() const { return prompt_truncated_.load(); }

  // E of the rule above.
  static int EstimatePromptTokens(const std::vector<ChatMessage>& messages);

 protected:
  ChatResult DoComplete(const ChatRequest& request) override;

 private:
  std::string model_;
  std::string endpoint_;
  ModelOptions options_;
  std::atomic<bool> prompt_truncated_{false};
};

}  // namespace placewise::agent
