// Internal: JSON over HTTP POST for the model backends, with the retry policy the README describes (Language models).
// libcurl stays in http.cc. Not installed.
//
//   internal::HttpOptions http;  // from ModelOptions via HttpOptionsFrom(options)
//   http.secrets = {api_key};    // scrubbed from every message this client writes
//   internal::HttpClient client(http);
//   internal::HttpResponse r = client.PostJson(url, {"Authorization: Bearer " + key}, body);
//   if (!r.ok()) throw internal::StatusError(client.server(url), r, http.secrets);
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/agent/language_model.h>

namespace placewise::agent::internal {

struct HttpOptions {
  double connect_timeout_s = 5.0;
  double timeout_s = 20.0;       // per attempt
  double call_timeout_s = 20.0;  // per call, every attempt and wait included (at least timeout_s)
  int max_retries = 2;
  double base_delay_s = 0.5;  // first backoff; doubles per retry, capped at max_delay_s
  double max_delay_s = 8.0;
  double max_retry_after_s = 120.0;
  // Seed of the backoff jitter; unset: a random seed (clients should not retry in lockstep).
  std::optional<std::uint64_t> jitter_seed;
  // Strings (API keys) replaced by "[redacted]" in every message and error this client makes.
  std::vector<std::string> secrets;
};

// The HTTP settings of `options`; throws std::invalid_argument naming a field that is out of range.
HttpOptions HttpOptionsFrom(const ModelOptions& options);

// `base_url` without trailing slashes; throws std::invalid_argument unless it is http(s)://host...
std::string NormalizeBaseUrl(std::string base_url);

struct HttpResponse {
  int status = 0;
  std::map<std::string, std::string> headers;  // names lower-cased; the last value wins
  std::string body;
  int attempts = 1;  // requests made, retries included

  bool ok() const { return status >= 200 && status < 300; }
};

class HttpClient {
 public:
  explicit HttpClient(HttpOptions options);

  // POSTs `body` (JSON) with `headers` ("Name: value"). Retries connection errors, timeouts,
  // 408, 409, 429 and 5xx up to max_retries times, waiting Retry-After when the server sends it
  // and an exponential, jittered backoff otherwise. Returns the last response, 2xx or not.
  // Throws ModelError: kConnection / kTimeout when no response came, kHttp when Retry-After
  // exceeds max_retry_after_s, kBadResponse when the body was cut off.
  HttpResponse PostJson(const std::string& url, const std::vector<std::string>& headers,
                        const std::string& body);

  // The backoff before retry number `retry` (0-based): base * 2^retry, capped, times [0.5, 1).
  double BackoffSeconds(int retry);

  const HttpOptions& options() const { return options_; }

 private:
  HttpOptions options_;
  std::uint64_t jitter_state_;
};

// The reply decoders of the backends: a 2xx body as a chat completion (OpenAI's choices[0].message,
// Ollama's message). Throw ModelError kBadResponse, naming what is missing, for anything else.
ChatResult DecodeOpenAIChat(const HttpResponse& response, const std::string& server,
                            const std::vector<std::string>& secrets);
ChatResult DecodeOllamaChat(const HttpResponse& response, const std::string& server);

// `url` without user info, query or fragment: the server as messages may name it.
std::string RedactUrl(std::string_view url);
// `text` with every non-empty secret replaced by "[redacted]".
std::string Redact(std::string text, const std::vector<std::string>& secrets);

// The error message inside an error body: OpenAI's {"error": {"message"}}, Ollama's
// {"error": "..."}, {"message"} or {"detail"}; otherwise the body's start, on one line.
std::string ErrorMessageOf(std::string_view body);

// Seconds a Retry-After value asks for (delta-seconds or an HTTP date); nullopt if unparsable.
std::optional<double> ParseRetryAfter(std::string_view value);

// The ModelError for a non-2xx response: kHttp naming the server, the status and the message.
ModelError StatusError(const std::string& url, const HttpResponse& response,
                       const std::vector<std::string>& secrets);

}  // namespace placewise::agent::internal
