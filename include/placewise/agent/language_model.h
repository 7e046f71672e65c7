// Language models behind one interface: a chat request in, a completion out. Backends: any
// OpenAI-compatible /v1/chat/completions server, Ollama's native /api/chat, and a recorder that
// records exchanges to JSONL and replays them.
//
//   std::unique_ptr<LanguageModel> model = MakeLanguageModel("ollama:llama3:70b", {});
//   ChatRequest request;
//   request.messages = {{"system", "You are ..."}, {"user", "Question: ..."}};
//   request.stop = {"\nObservation"};
//   ChatResult reply = model->Complete(request);     // throws ModelError on failure
//
// Nothing a model writes is trusted: callers parse and validate `text`.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace placewise::agent {

struct ChatMessage {
  std::string role;  // "system", "user" or "assistant"
  std::string content;

  bool operator==(const ChatMessage&) const = default;
};

struct ChatRequest {
  std::vector<ChatMessage> messages;
  double temperature = 0.0;
  std::optional<int> seed = 0;
  std::vector<std::string> stop;
  int max_tokens = 512;
  // A JSON schema (as JSON text) the answer must follow, and its name; empty for free text.
  std::string json_schema;
  std::string schema_name = "answer";
};

struct ChatResult {
  std::string text;
  std::string finish_reason;  // "stop", "length", ...
  int prompt_tokens = 0;
  int completion_tokens = 0;
  double latency_ms = 0.0;
  std::string raw;  // the server's response body, as received
};

// A model server that failed: the message names the server, the status and the body's message.
class ModelError : public std::runtime_error {
 public:
  enum class Kind {
    kConnection,    // refused, DNS, TLS
    kTimeout,       // connect or total timeout
    kHttp,          // a non-2xx status that is not retried or ran out of retries
    kBadResponse,   // a 2xx whose body is not a chat completion
    kModelMissing,  // the server does not have the model (Ollama: `ollama pull <model>`)
    kReplayMissing,  // replay-only and the exchange was never recorded
    kInterrupted,    // a stop was requested (RequestStop, deadline.h) while waiting
  };
  ModelError(Kind kind, std::string server, int status, const std::string& message)
      : std::runtime_error(message), kind_(kind), server_(std::move(server)), status_(status) {}

  Kind kind() const { return kind_; }
  const std::string& server() const { return server_; }
  int status() const { return status_; }  // HTTP status, 0 when there was none

 private:
  Kind kind_;
  std::string server_;
  int status_;
};

class LanguageModel {
 public:
  virtual ~LanguageModel() = default;

  // Validates the request (at least one message, max_tokens > 0), then asks the backend.
  ChatResult Complete(const ChatRequest& request);
  // "openai:gpt-4o", "ollama:llama3", "replay(openai:gpt-4o)" — for transcripts and messages.
  virtual std::string name() const = 0;

 protected:
  virtual ChatResult DoComplete(const ChatRequest& request) = 0;
};

struct ModelOptions {
  std::string base_url;      // --llm-url; empty: $OPENAI_BASE_URL, or the backend's default
  double timeout_s = 20.0;  // per request (attempt); connecting is limited to 5 s
  // Seconds a model call may take in all, every attempt and backoff wait included (at least
  // timeout_s), and never past the episode's deadline (deadline.h).
  double call_timeout_s = 20.0;
  int max_retries = 2;       // on connection errors, timeouts, 408, 409, 429 and 5xx
  double max_retry_after_s = 120.0;
  // First backoff wait; it doubles per retry (capped at 8 s) and is jittered to 50-100 %.
  double retry_base_delay_s = 0.5;
  int num_ctx = 8192;  // Ollama's context window
  // Record / replay: every exchange to a JSONL file keyed by a hash of the canonical request.
  enum class Recording { kOff, kRecord, kReplay, kRecordMissing };
  Recording recording = Recording::kOff;
  std::string recording_path;
};

// "offline" has no model (returns nullptr); "openai:MODEL" and "ollama:MODEL" make the backends,
// wrapped in the recorder when options.recording is set. Throws std::invalid_argument naming
// the spec when it is not one of these.
std::unique_ptr<LanguageModel> MakeLanguageModel(const std::string& spec,
                                                 const ModelOptions& options);

}  // namespace placewise::agent
