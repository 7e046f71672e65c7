#include "agent/http.h"

#include <curl/curl.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <placewise/agent/deadline.h>
#include <placewise/scene/limits.h>

namespace placewise::agent::internal {
namespace {

constexpr std::size_t kMaxBodyBytes = scene::limits::kReplyBodyBytes;
constexpr std::size_t kMaxMessageChars = 300;

void InitCurlOnce() {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string OneLine(std::string_view s, std::size_t limit) {
  std::string out;
  for (char c : Trim(s)) {
    if (out.size() >= limit) {
      out += "...";
      break;
    }
    out += (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
  }
  return out;
}

std::string FormatSeconds(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

std::string AttemptsSuffix(int attempts) {
  return attempts > 1 ? " (gave up after " + std::to_string(attempts) + " attempts)" : "";
}

bool IsRetryableStatus(int status) {
  return status == 408 || status == 409 || status == 429 || (status >= 500 && status <= 599);
}

struct Transfer {
  std::string body;
  std::map<std::string, std::string> headers;
  bool too_large = false;
};

std::size_t OnBody(char* data, std::size_t size, std::size_t count, void* user) {
  auto* transfer = static_cast<Transfer*>(user);
  const std::size_t n = size * count;
  if (transfer->body.size() + n > kMaxBodyBytes) {
    transfer->too_large = true;
    return 0;  // aborts the transfer with CURLE_WRITE_ERROR
  }
  transfer->body.append(data, n);
  return n;
}

std::size_t OnHeader(char* data, std::size_t size, std::size_t count, void* user) {
  auto* transfer = static_cast<Transfer*>(user);
  const std::size_t n = size * count;
  const std::string_view line(data, n);
  // A new status line (after a 100 Continue, say) starts a new set of headers.
  if (line.starts_with("HTTP/")) {
    transfer->headers.clear();
  } else if (const auto colon = line.find(':'); colon != std::string_view::npos) {
    transfer->headers[Lower(Trim(line.substr(0, colon)))] =
        std::string(Trim(line.substr(colon + 1)));
  }
  return n;
}

// Loopback never goes through a proxy: an http_proxy meant for the internet must not swallow a
// local Ollama or vLLM server.
std::string NoProxyList() {
  std::string list = "localhost,127.0.0.1,::1";
  for (const char* name : {"no_proxy", "NO_PROXY"}) {
    if (const char* value = std::getenv(name); value != nullptr && *value != '\0') {
      list = std::string(value) + "," + list;
      break;
    }
  }
  return list;
}

// Ends a transfer (CURLE_ABORTED_BY_CALLBACK) when a stop was requested.
int OnProgress(void*, curl_off_t, curl_off_t, curl_off_t, curl_off_t) {
  return StopRequested() ? 1 : 0;
}

struct CurlDeleter {
  void operator()(CURL* curl) const { curl_easy_cleanup(curl); }
};
struct SlistDeleter {
  void operator()(curl_slist* list) const { curl_slist_free_all(list); }
};

struct Attempt {
  CURLcode code = CURLE_OK;
  std::string curl_message;
  HttpResponse response;
  bool too_large = false;
};

// One request, ended after `timeout_s` (the time left of the call).
Attempt PerformOnce(const std::string& url, const std::vector<std::string>& headers,
                    const std::string& body, const HttpOptions& options, double timeout_s) {
  InitCurlOnce();
  std::unique_ptr<CURL, CurlDeleter> curl(curl_easy_init());
  Attempt attempt;
  if (!curl) {
    attempt.code = CURLE_FAILED_INIT;
    attempt.curl_message = "curl_easy_init failed";
    return attempt;
  }
  curl_slist* raw_list = nullptr;
  raw_list = curl_slist_append(raw_list, "Content-Type: application/json");
  raw_list = curl_slist_append(raw_list, "Accept: application/json");
  raw_list = curl_slist_append(raw_list, "Expect:");  // no 100-continue round trip
  for (const std::string& header : headers) raw_list = curl_slist_append(raw_list, header.c_str());
  std::unique_ptr<curl_slist, SlistDeleter> header_list(raw_list);

  const std::string no_proxy = NoProxyList();
  Transfer transfer;
  char error_buffer[CURL_ERROR_SIZE] = {};
  CURL* h = curl.get();
  curl_easy_setopt(h, CURLOPT_URL, url.c_str());
  curl_easy_setopt(h, CURLOPT_PROTOCOLS_STR, "http,https");
  curl_easy_setopt(h, CURLOPT_POST, 1L);
  curl_easy_setopt(h, CURLOPT_POSTFIELDS, body.data());
  curl_easy_setopt(h, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body.size()));
  curl_easy_setopt(h, CURLOPT_HTTPHEADER, header_list.get());
  curl_easy_setopt(h, CURLOPT_USERAGENT, "placewise");
  curl_easy_setopt(h, CURLOPT_NOPROXY, no_proxy.c_str());
  curl_easy_setopt(h, CURLOPT_NOSIGNAL, 1L);
  const long timeout_ms = std::max(1L, static_cast<long>(std::ceil(timeout_s * 1000.0)));
  curl_easy_setopt(h, CURLOPT_CONNECTTIMEOUT_MS,
                   std::min(timeout_ms,
                            static_cast<long>(std::ceil(options.connect_timeout_s * 1000.0))));
  curl_easy_setopt(h, CURLOPT_TIMEOUT_MS, timeout_ms);
  curl_easy_setopt(h, CURLOPT_NOPROGRESS, 0L);
  curl_easy_setopt(h, CURLOPT_XFERINFOFUNCTION, &OnProgress);
  curl_easy_setopt(h, CURLOPT_WRITEFUNCTION, &OnBody);
  curl_easy_setopt(h, CURLOPT_WRITEDATA, &transfer);
  curl_easy_setopt(h, CURLOPT_HEADERFUNCTION, &OnHeader);
  curl_easy_setopt(h, CURLOPT_HEADERDATA, &transfer);
  curl_easy_setopt(h, CURLOPT_ERRORBUFFER, error_buffer);

  attempt.code = curl_easy_perform(h);
  if (attempt.code != CURLE_OK) {
    attempt.curl_message =
        error_buffer[0] != '\0' ? error_buffer : curl_easy_strerror(attempt.code);
  }
  long status = 0;
  curl_easy_getinfo(h, CURLINFO_RESPONSE_CODE, &status);
  attempt.response.status = static_cast<int>(status);
  attempt.response.headers = std::move(transfer.headers);
  attempt.response.body = std::move(transfer.body);
  attempt.too_large = transfer.too_large;
  return attempt;
}

enum class Verdict { kRetry, kFail };

ModelError::Kind KindOf(CURLcode code, Verdict* verdict) {
  *verdict = Verdict::kFail;
  switch (code) {
    case CURLE_OPERATION_TIMEDOUT:
      *verdict = Verdict::kRetry;
      return ModelError::Kind::kTimeout;
    case CURLE_COULDNT_CONNECT:
    case CURLE_COULDNT_RESOLVE_HOST:
    case CURLE_COULDNT_RESOLVE_PROXY:
    case CURLE_SEND_ERROR:
    case CURLE_RECV_ERROR:
    case CURLE_GOT_NOTHING:
    case CURLE_SSL_CONNECT_ERROR:
      *verdict = Verdict::kRetry;
      return ModelError::Kind::kConnection;
    case CURLE_ABORTED_BY_CALLBACK:
      return ModelError::Kind::kInterrupted;
    case CURLE_PARTIAL_FILE:
    case CURLE_WRITE_ERROR:
    case CURLE_BAD_CONTENT_ENCODING:
      return ModelError::Kind::kBadResponse;
    default:  // malformed URL, unsupported protocol, certificate problems: retrying cannot help
      return ModelError::Kind::kConnection;
  }
}

ModelError TransportError(ModelError::Kind kind, const std::string& server, const Attempt& attempt,
                          int attempts, const HttpOptions& options) {
  std::string message;
  switch (kind) {
    case ModelError::Kind::kTimeout:
      message = "model server " + server + " timed out (connect limit " +
                FormatSeconds(options.connect_timeout_s) + " s, total limit " +
                FormatSeconds(options.timeout_s) + " s per request, " +
                FormatSeconds(std::max(options.call_timeout_s, options.timeout_s)) +
                " s per call, or the episode's deadline): " + attempt.curl_message;
      break;
    case ModelError::Kind::kInterrupted:
      message = "the request to model server " + server + " was interrupted (stop requested)";
      break;
    case ModelError::Kind::kBadResponse:
      message =
          "model server " + server + " sent an incomplete response" +
          (attempt.response.status != 0 ? " (HTTP " + std::to_string(attempt.response.status) + ")"
                                        : std::string()) +
          ": " +
          (attempt.too_large ? "the body exceeds " + std::to_string(kMaxBodyBytes >> 20) + " MiB"
                             : attempt.curl_message);
      break;
    default:
      message = "cannot reach model server " + server + ": " + attempt.curl_message;
      break;
  }
  message += AttemptsSuffix(attempts);
  return ModelError(kind, server, attempt.response.status, Redact(message, options.secrets));
}

}  // namespace

HttpOptions HttpOptionsFrom(const ModelOptions& options) {
  auto require = [](bool ok, const char* field, const std::string& what) {
    if (!ok) throw std::invalid_argument(std::string("ModelOptions::") + field + ": " + what);
  };
  require(std::isfinite(options.timeout_s) && options.timeout_s > 0, "timeout_s",
          FormatSeconds(options.timeout_s) + " s; must be > 0");
  require(options.max_retries >= 0, "max_retries",
          std::to_string(options.max_retries) + "; must be >= 0");
  require(std::isfinite(options.retry_base_delay_s) && options.retry_base_delay_s >= 0,
          "retry_base_delay_s", FormatSeconds(options.retry_base_delay_s) + " s; must be >= 0");
  require(options.max_retry_after_s >= 0, "max_retry_after_s",
          FormatSeconds(options.max_retry_after_s) + " s; must be >= 0");
  HttpOptions http;
  require(std::isfinite(options.call_timeout_s) && options.call_timeout_s > 0, "call_timeout_s",
          FormatSeconds(options.call_timeout_s) + " s; must be > 0");
  http.timeout_s = options.timeout_s;
  http.call_timeout_s = options.call_timeout_s;
  http.max_retries = options.max_retries;
  http.base_delay_s = options.retry_base_delay_s;
  http.max_retry_after_s = options.max_retry_after_s;
  return http;
}

HttpClient::HttpClient(HttpOptions options) : options_(std::move(options)) {
  jitter_state_ = options_.jitter_seed ? *options_.jitter_seed : std::random_device{}();
}

double HttpClient::BackoffSeconds(int retry) {
  // splitmix64: a tiny generator whose sequence the seed fixes.
  jitter_state_ += 0x9e3779b97f4a7c15ULL;
  std::uint64_t z = jitter_state_;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  const double unit = static_cast<double>(z >> 11) * 0x1.0p-53;  // [0, 1)
  const double delay =
      std::min(options_.max_delay_s, options_.base_delay_s * std::pow(2.0, std::max(retry, 0)));
  return delay * (0.5 + 0.5 * unit);
}

HttpResponse HttpClient::PostJson(const std::string& url, const std::vector<std::string>& headers,
                                  const std::string& body) {
  const std::string server = RedactUrl(url);
  const int max_attempts = std::max(options_.max_retries, 0) + 1;
  // The call ends by its own limit or the episode's deadline, whichever comes first.
  const double call_s = std::max(options_.call_timeout_s, options_.timeout_s);
  Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(call_s));
  if (const auto episode = CurrentDeadline()) deadline = std::min(deadline, *episode);
  auto seconds_left = [&] {
    return std::chrono::duration<double>(deadline - Clock::now()).count();
  };
  auto out_of_time = [&](int attempts) {
    return ModelError(ModelError::Kind::kTimeout, server, 0,
                      "model server " + server + " did not answer within the time left (limit " +
                          FormatSeconds(call_s) +
                          " s per call, retries included, or the episode's deadline)" +
                          AttemptsSuffix(attempts));
  };
  for (int attempt_index = 0;; ++attempt_index) {
    const int attempts = attempt_index + 1;
    const bool can_retry = attempts < max_attempts;
    if (StopRequested()) {
      throw ModelError(ModelError::Kind::kInterrupted, server, 0,
                       "the request to model server " + server +
                           " was interrupted (stop requested)");
    }
    if (seconds_left() <= 0.0) throw out_of_time(attempt_index);
    Attempt attempt =
        PerformOnce(url, headers, body, options_, std::min(options_.timeout_s, seconds_left()));
    double wait_s = 0.0;
    if (attempt.code != CURLE_OK) {
      Verdict verdict;
      const ModelError::Kind kind = KindOf(attempt.code, &verdict);
      if (verdict == Verdict::kFail || !can_retry) {
        throw TransportError(kind, server, attempt, attempts, options_);
      }
      wait_s = BackoffSeconds(attempt_index);
    } else if (IsRetryableStatus(attempt.response.status) && can_retry) {
      wait_s = BackoffSeconds(attempt_index);
      if (auto it = attempt.response.headers.find("retry-after");
          it != attempt.response.headers.end()) {
        if (const std::optional<double> asked = ParseRetryAfter(it->second)) {
          if (*asked > options_.max_retry_after_s || *asked > seconds_left()) {
            throw ModelError(
                ModelError::Kind::kHttp, server, attempt.response.status,
                Redact("model server " + server + " answered HTTP " +
                           std::to_string(attempt.response.status) + " and asked to retry after " +
                           FormatSeconds(*asked) + " s, more than " +
                           (*asked > options_.max_retry_after_s
                                ? "the limit of " + FormatSeconds(options_.max_retry_after_s) +
                                      " s (ModelOptions::max_retry_after_s)"
                                : std::string("the time left for the call")) +
                           ": " + ErrorMessageOf(attempt.response.body),
                       options_.secrets));
          }
          wait_s = *asked;
        }
      }
    } else {
      attempt.response.attempts = attempts;
      return std::move(attempt.response);
    }
    // No time for the wait and another try: the last answer stands.
    if (wait_s >= seconds_left()) {
      if (attempt.code != CURLE_OK) {
        Verdict verdict;
        throw TransportError(KindOf(attempt.code, &verdict), server, attempt, attempts, options_);
      }
      attempt.response.attempts = attempts;
      return std::move(attempt.response);
    }
    // Waits in short slices, so that a stop request ends the wait too.
    const Clock::time_point resume =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(std::max(wait_s, 0.0)));
    while (Clock::now() < resume && !StopRequested()) {
      std::this_thread::sleep_for(std::min<Clock::duration>(resume - Clock::now(),
                                                            std::chrono::milliseconds(50)));
    }
  }
}

std::string NormalizeBaseUrl(std::string base_url) {
  while (!base_url.empty() && base_url.back() == '/') base_url.pop_back();
  const std::string lower = Lower(base_url);
  const std::size_t scheme_end = lower.find("://");
  if ((!lower.starts_with("http://") && !lower.starts_with("https://")) ||
      base_url.size() == scheme_end + 3) {
    throw std::invalid_argument("model server URL '" + RedactUrl(base_url) +
                                "': expected http://HOST[:PORT][/PATH] or https://...");
  }
  return base_url;
}

std::string RedactUrl(std::string_view url) {
  std::string_view rest = url;
  std::string scheme;
  if (const auto p = rest.find("://"); p != std::string_view::npos) {
    scheme = std::string(rest.substr(0, p + 3));
    rest.remove_prefix(p + 3);
  }
  rest = rest.substr(0, rest.find_first_of("?#"));
  const auto authority_end = rest.find('/');
  const std::string_view authority = rest.substr(0, authority_end);
  if (const auto at = authority.rfind('@'); at != std::string_view::npos) {
    rest.remove_prefix(at + 1);
  }
  return scheme + std::string(rest);
}

std::string Redact(std::string text, const std::vector<std::string>& secrets) {
  for (const std::string& secret : secrets) {
    if (secret.empty()) continue;
    for (std::size_t p = text.find(secret); p != std::string::npos; p = text.find(secret, p + 10)) {
      text.replace(p, secret.size(), "[redacted]");
    }
  }
  return text;
}

std::string ErrorMessageOf(std::string_view body) {
  const nlohmann::json doc = nlohmann::json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (doc.is_object()) {
    for (const char* field : {"error", "message", "detail"}) {
      const auto it = doc.find(field);
      if (it == doc.end()) continue;
      if (it->is_string()) return OneLine(it->get<std::string>(), kMaxMessageChars);
      if (it->is_object()) {
        const auto message = it->find("message");
        if (message != it->end() && message->is_string()) {
          return OneLine(message->get<std::string>(), kMaxMessageChars);
        }
      }
      return OneLine(it->dump(), kMaxMessageChars);
    }
  }
  if (Trim(body).empty()) return "(empty body)";
  return OneLine(body, kMaxMessageChars);
}

std::optional<double> ParseRetryAfter(std::string_view value) {
  const std::string text(Trim(value));
  if (text.empty()) return std::nullopt;
  if (std::isdigit(static_cast<unsigned char>(text.front()))) {
    char* end = nullptr;
    const double seconds = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || !std::isfinite(seconds)) return std::nullopt;
    return seconds;
  }
  const std::time_t when = curl_getdate(text.c_str(), nullptr);
  if (when == -1) return std::nullopt;
  return std::max(0.0, std::difftime(when, std::time(nullptr)));
}

ModelError StatusError(const std::string& url, const HttpResponse& response,
                       const std::vector<std::string>& secrets) {
  const std::string server = RedactUrl(url);
  return ModelError(
      ModelError::Kind::kHttp, server, response.status,
      Redact("model server " + server + " answered HTTP " + std::to_string(response.status) + ": " +
                 ErrorMessageOf(response.body) + AttemptsSuffix(response.attempts),
             secrets));
}

}  // namespace placewise::agent::internal
