// The model backends (OpenAI-compatible, Ollama, record/replay) and their HTTP client against a
// loopback fake model server: the requests they send, and how every kind of server failure ends
// (a ModelError of the right kind with a message naming the server, never a crash).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <placewise/agent/language_model.h>
#include <placewise/agent/ollama_model.h>
#include <placewise/agent/openai_model.h>
#include <placewise/agent/recorded_model.h>
#include "agent/http.h"
#include "tests/agent/fake_model_server.h"

namespace placewise::agent {
namespace {

using fakes::FakeModelServer;
using fakes::FakeReply;
using fakes::OllamaChatReply;
using fakes::OpenAIChatReply;
using fakes::RefusingPort;
using nlohmann::json;

constexpr const char* kSchema =
    R"({"type": "object", "properties": {"object": {"type": "string"}}, "required": ["object"]})";

// Options for a test: the fake server, no retries, and waits short enough for a fast suite.
ModelOptions FastOptions(const std::string& url) {
  ModelOptions options;
  options.base_url = url;
  options.timeout_s = 5.0;
  options.max_retries = 0;
  options.retry_base_delay_s = 0.01;
  return options;
}

ChatRequest SimpleRequest(const std::string& question = "Where is the banana?") {
  ChatRequest request;
  request.messages = {{"system", "You are a tabletop robot."}, {"user", question}};
  request.stop = {"\nObservation"};
  request.max_tokens = 64;
  return request;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Sets (or, with nullopt, unsets) an environment variable for one test and restores it after,
// so that a key in the developer's environment neither leaks into nor changes a test.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      ::setenv(name, value->c_str(), 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// A fresh path in the test's temporary folder; the file is removed at the end of the test.
class TempFile {
 public:
  explicit TempFile(const std::string& name)
      : path_(std::filesystem::path(::testing::TempDir()) /
              (name + "_" + std::to_string(::getpid()) + ".jsonl")) {
    std::filesystem::remove(path_);
  }
  ~TempFile() { std::filesystem::remove(path_); }
  std::string path() const { return path_.string(); }
  std::string Read() const {
    std::ifstream in(path_, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
  }

 private:
  std::filesystem::path path_;
};

// Runs `call` and returns the ModelError it threw; nullopt (and a test failure) otherwise.
template <typename Call>
std::optional<ModelError> CatchModelError(Call&& call) {
  try {
    call();
  } catch (const ModelError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a ModelError, got: " << e.what();
    return std::nullopt;
  }
  ADD_FAILURE() << "expected a ModelError, nothing was thrown";
  return std::nullopt;
}

TEST(OpenAIModel, SendsTheChatRequestAndReadsTheCompletion) {
  ScopedEnv no_key("OPENAI_API_KEY", std::nullopt);
  FakeModelServer server;
  server.Script({OpenAIChatReply("Final Answer: on the plate.", 321, 12)});
  OpenAIModel model("test-model", FastOptions(server.url()));
  EXPECT_EQ(model.endpoint(), server.url() + "/v1/chat/completions");

  const ChatResult result = model.Complete(SimpleRequest());
  EXPECT_EQ(result.text, "Final Answer: on the plate.");
  EXPECT_EQ(result.finish_reason, "stop");
  EXPECT_EQ(result.prompt_tokens, 321);
  EXPECT_EQ(result.completion_tokens, 12);
  EXPECT_GT(result.latency_ms, 0.0);
  EXPECT_NE(result.raw.find("chatcmpl-test"), std::string::npos);

  const std::vector<fakes::ReceivedRequest> requests = server.requests();
  ASSERT_EQ(requests.size(), 1u);
  EXPECT_EQ(requests[0].path, "/v1/chat/completions");
  const json& body = requests[0].json;
  ASSERT_TRUE(body.is_object()) << requests[0].body;
  EXPECT_EQ(body["model"], "test-model");
  ASSERT_EQ(body["messages"].size(), 2u);
  EXPECT_EQ(body["messages"][0],
            json({{"role", "system"}, {"content", "You are a tabletop robot."}}));
  EXPECT_EQ(body["messages"][1]["content"], "Where is the banana?");
  EXPECT_EQ(body["temperature"], 0.0);
  EXPECT_EQ(body["seed"], 0);
  EXPECT_EQ(body["stop"], json::array({"\nObservation"}));
  EXPECT_EQ(body["max_tokens"], 64);
  EXPECT_FALSE(body.contains("response_format")) << "free text must not ask for a schema";
  EXPECT_EQ(requests[0].authorization, "") << "no key in the environment: no Authorization";
}

TEST(OpenAIModel, SchemaGoesOutAsStrictResponseFormat) {
  FakeModelServer server;
  server.Script({OpenAIChatReply(R"({"object": "011_banana"})")});
  OpenAIModel model("test-model", FastOptions(server.url()));
  ChatRequest request = SimpleRequest();
  request.json_schema = kSchema;
  request.schema_name = "placement_constraints";
  ASSERT_EQ(model.Complete(request).text, R"({"object": "011_banana"})");

  ASSERT_EQ(server.request_count(), 1u);
  const json body = server.requests()[0].json;
  ASSERT_TRUE(body.contains("response_format")) << body.dump();
  const json& format = body["response_format"];
  EXPECT_EQ(format["type"], "json_schema");
  EXPECT_EQ(format["json_schema"]["name"], "placement_constraints");
  EXPECT_EQ(format["json_schema"]["schema"], json::parse(kSchema));
  EXPECT_EQ(format["json_schema"]["strict"], true);
}

TEST(OpenAIModel, SendsTheKeyAsBearerAndScrubsItFromErrors) {
  const std::string key = "sk-test-0123456789abcdef";
  ScopedEnv env("OPENAI_API_KEY", key);
  FakeModelServer server;
  // Real servers echo (part of) a wrong key in their error message.
  server.Script({{.status = 401,
                  .body = json({{"error",
                                 {{"message", "Incorrect API key provided: " + key + "."},
                                  {"type", "invalid_request_error"}}}})
                              .dump()}});
  OpenAIModel model("test-model", FastOptions(server.url()));
  const std::optional<ModelError> error =
      CatchModelError([&] { (void)model.Complete(SimpleRequest()); });
  ASSERT_TRUE(error.has_value());

  ASSERT_EQ(server.request_count(), 1u);
  EXPECT_EQ(server.requests()[0].authorization, "Bearer " + key);
  EXPECT_EQ(server.requests()[0].body.find(key), std::string::npos) << "the key is a header only";
  EXPECT_EQ(error->kind(), ModelError::Kind::kHttp);
  EXPECT_EQ(error->status(), 401);
  const std::string message = error->what();
  EXPECT_EQ(message.find(key), std::string::npos) << message;
  EXPECT_NE(message.find("[redacted]"), std::string::npos) << message;
  EXPECT_NE(message.find("Incorrect API key provided"), std::string::npos) << message;
}

TEST(OpenAIModel, KeyNeverReachesARecording) {
  const std::string key = "sk-test-recording-secret";
  ScopedEnv env("OPENAI_API_KEY", key);
  FakeModelServer server;
  server.Script({OpenAIChatReply("Final Answer: done.")});
  TempFile file("key_recording");
  RecordedModel recorder(std::make_unique<OpenAIModel>("test-model", FastOptions(server.url())),
                         "openai:test-model", ModelOptions::Recording::kRecord, file.path());
  (void)recorder.Complete(SimpleRequest());
  EXPECT_EQ(recorder.recorded_count(), 1);
  EXPECT_EQ(server.requests()[0].authorization, "Bearer " + key);
  const std::string recording = file.Read();
  EXPECT_NE(recording.find("Final Answer: done."), std::string::npos) << recording;
  EXPECT_EQ(recording.find(key), std::string::npos) << recording;
}

TEST(OpenAIModel, UnknownModelIsKModelMissingWithoutRetries) {
  FakeModelServer server;
  server.Script(
      {{.status = 404, .body = R"({"error": {"message": "The model `gpt-9` does not exist",
                                        "code": "model_not_found"}})"},
       OpenAIChatReply("never sent")});
  ModelOptions options = FastOptions(server.url());
  options.max_retries = 2;
  OpenAIModel model("gpt-9", options);
  const std::optional<ModelError> error =
      CatchModelError([&] { (void)model.Complete(SimpleRequest()); });
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind(), ModelError::Kind::kModelMissing);
  EXPECT_EQ(error->status(), 404);
  EXPECT_NE(std::string(error->what()).find("gpt-9"), std::string::npos) << error->what();
  EXPECT_EQ(server.request_count(), 1u);
}

TEST(OpenAIModel, InvalidRequestsNeverReachTheServer) {
  FakeModelServer server;
  server.Script({OpenAIChatReply("never sent")});
  OpenAIModel model("test-model", FastOptions(server.url()));
  ChatRequest empty;
  EXPECT_THROW((void)model.Complete(empty), std::invalid_argument);
  ChatRequest bad_schema = SimpleRequest();
  bad_schema.json_schema = "{not json";
  EXPECT_THROW((void)model.Complete(bad_schema), std::invalid_argument);
  ChatRequest no_tokens = SimpleRequest();
  no_tokens.max_tokens = 0;
  EXPECT_THROW((void)model.Complete(no_tokens), std::invalid_argument);
  EXPECT_EQ(server.request_count(), 0u);
}

TEST(OpenAIModel, NonChatBodiesAreBadResponses) {
  FakeModelServer server;
  server.Script({{.body = R"({"choices": []})"},
                 {.body = R"({"choices": [{"message": {"content": 42}}]})"},
                 {.body = R"(["not", "an", "object"])"}});
  OpenAIModel model("test-model", FastOptions(server.url()));
  for (const char* why : {"no choices", "content is not a string", "not a JSON object"}) {
    const std::optional<ModelError> error =
        CatchModelError([&] { (void)model.Complete(SimpleRequest()); });
    ASSERT_TRUE(error.has_value());
    EXPECT_EQ(error->kind(), ModelError::Kind::kBadResponse) << why;
    EXPECT_NE(std::string(error->what()).find(why), std::string::npos) << error->what();
  }
}

TEST(OpenAIModel, BodyCutShortIsABadResponse) {
  FakeModelServer server;
  const std::string full = OpenAIChatReply("Final Answer: the banana is on the plate.").body;
  // The connection drops before the announced Content-Length arrived.
  server.Script({{.body = full.substr(0, full.size() / 2), .declared_length = full.size()}});
  OpenAIModel model("test-model", FastOptions(server.url()));
  const std::optional<ModelError> error =
      CatchModelError([&] { (void)model.Complete(SimpleRequest()); });
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind(), ModelError::Kind::kBadResponse) << error->what();
  EXPECT_NE(std::string(error->what()).find("incomplete"), std::string::npos) << error->what();
  EXPECT_NE(std::string(error->what()).find(server.url().substr(7)), std::string::npos)
      << "the message names the server: " << error->what();
}

TEST(OpenAIModel, JsonCutMidwayIsABadResponse) {
  FakeModelServer server;
  const std::string full = OpenAIChatReply("Final Answer: the banana is on the plate.").body;
  // Complete as HTTP (the length matches) but the JSON stops in the middle.
  server.Script({{.body = full.substr(0, full.size() - 25)}});
  OpenAIModel model("test-model", FastOptions(server.url()));
  const std::optional<ModelError> error =
      CatchModelError([&] { (void)model.Complete(SimpleRequest()); });
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind(), ModelError::Kind::kBadResponse);
  EXPECT_NE(std::string(error->what()).find("not JSON"), std::string::npos) << error->what();
}

TEST(OllamaModel, SendsTheNativeChatRequest) {
  FakeModelServer server;
  server.Script({OllamaChatReply(R"({"object": "011_banana"})", 210, 17),
                 OllamaChatReply("Final Answer: done.")});
  ModelOptions options = FastOptions(server.url());
  options.num_ctx = 4096;
  OllamaModel model("llama3", options);
  EXPECT_EQ(model.name(), "ollama:llama3");
  EXPECT_EQ(model.endpoint(), server.url() + "/api/chat");

  ChatRequest request = SimpleRequest();
  request.json_schema = kSchema;
  request.temperature = 0.25;
  request.seed = 7;
  const ChatResult result = model.Complete(request);
  EXPECT_EQ(result.text, R"({"object": "011_banana"})");
  EXPECT_EQ(result.finish_reason, "stop");
  EXPECT_EQ(result.prompt_tokens, 210);
  EXPECT_EQ(result.completion_tokens, 17);

  (void)model.Complete(SimpleRequest());  // no schema this time

  const std::vector<fakes::ReceivedRequest> requests = server.requests();
  ASSERT_EQ(requests.size(), 2u);
  EXPECT_EQ(requests[0].path, "/api/chat");
  const json& body = requests[0].json;
  ASSERT_TRUE(body.is_object()) << requests[0].body;
  EXPECT_EQ(body["model"], "llama3");
  EXPECT_EQ(body["stream"], false) << "a streamed reply would arrive as many JSON lines";
  EXPECT_EQ(body["format"], json::parse(kSchema));
  ASSERT_EQ(body["messages"].size(), 2u);
  EXPECT_EQ(body["messages"][1], json({{"role", "user"}, {"content", "Where is the banana?"}}));
  const json& sampling = body["options"];
  EXPECT_EQ(sampling["temperature"], 0.25);
  EXPECT_EQ(sampling["seed"], 7);
  EXPECT_EQ(sampling["num_ctx"], 4096);
  EXPECT_EQ(sampling["stop"], json::array({"\nObservation"}));
  EXPECT_EQ(sampling["num_predict"], 64);
  EXPECT_FALSE(requests[1].json.contains("format")) << "free text must not ask for a schema";
}

TEST(OllamaModel, MissingModelFailsFastWithPullHint) {
  FakeModelServer server;
  server.Script(
      {{.status = 404, .body = R"({"error":"model \"llama3\" not found, try pulling it first"})"},
       OllamaChatReply("never sent")});
  ModelOptions options = FastOptions(server.url());
  options.max_retries = 2;  // a missing model must not be retried
  OllamaModel model("llama3", options);
  const std::optional<ModelError> error =
      CatchModelError([&] { (void)model.Complete(SimpleRequest()); });
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind(), ModelError::Kind::kModelMissing);
  EXPECT_EQ(error->status(), 404);
  EXPECT_NE(std::string(error->what()).find("ollama pull llama3"), std::string::npos)
      << error->what();
  EXPECT_EQ(server.request_count(), 1u);
}

TEST(OllamaModel, JsonCutMidwayIsABadResponse) {
  FakeModelServer server;
  const std::string full = OllamaChatReply("Final Answer: the banana is on the plate.").body;
  server.Script({{.body = full.substr(0, full.size() / 2)}});
  OllamaModel model("llama3", FastOptions(server.url()));
  const std::optional<ModelError> error =
      CatchModelError([&] { (void)model.Complete(SimpleRequest()); });
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind(), ModelError::Kind::kBadResponse);
  EXPECT_NE(std::string(error->what()).find("not JSON"), std::string::npos) << error->what();
}

TEST(OllamaModel, EstimatesPromptTokensFromNonBlankBytesAndBlankRuns) {
  // "abcd efgh": 8 non-blank bytes and 1 blank run = 9 units, over 4 rounded up = 3.
  EXPECT_EQ(OllamaModel::EstimatePromptTokens({{"user", "abcd efgh"}}), 3);
  // A run of blanks counts once.
  EXPECT_EQ(OllamaModel::EstimatePromptTokens({{"user", "abcd    \n\n  efgh"}}), 3);
  EXPECT_EQ(OllamaModel::EstimatePromptTokens({{"user", std::string(400, 'x')}}), 100);
}

TEST(OllamaModel, WarnsOnceWhenThePromptWasTruncated) {
  FakeModelServer server;
  ModelOptions options = FastOptions(server.url());
  options.num_ctx = 1024;
  // About 3,000 non-blank bytes: E = 750 tokens >= num_ctx / 2.
  std::string long_prompt;
  for (int i = 0; i < 600; ++i) long_prompt += "word ";
  ChatRequest request = SimpleRequest(long_prompt);
  ASSERT_GE(OllamaModel::EstimatePromptTokens(request.messages), 512);

  {
    // Ollama reports about as many tokens as were sent: no truncation.
    server.Script({OllamaChatReply("ok", 700)});
    OllamaModel model("llama3", options);
    (void)model.Complete(request);
    EXPECT_FALSE(model.prompt_truncated());
  }
  {
    // Far fewer tokens arrived than were sent: Ollama cut the prompt.
    server.Script({OllamaChatReply("ok", 200), OllamaChatReply("ok", 200)});
    OllamaModel model("llama3", options);
    ::testing::internal::CaptureStderr();
    (void)model.Complete(request);
    (void)model.Complete(request);
    const std::string warnings = ::testing::internal::GetCapturedStderr();
    EXPECT_TRUE(model.prompt_truncated());
    const std::size_t first = warnings.find("truncated");
    ASSERT_NE(first, std::string::npos) << warnings;
    EXPECT_EQ(warnings.find("truncated", first + 1), std::string::npos)
        << "warn once: " << warnings;
    EXPECT_NE(warnings.find("num_ctx"), std::string::npos) << "the warning names the fix";
  }
  {
    // A short prompt that still filled the whole window.
    server.Script({OllamaChatReply("ok", 1024)});
    OllamaModel model("llama3", options);
    ::testing::internal::CaptureStderr();
    (void)model.Complete(SimpleRequest());
    (void)::testing::internal::GetCapturedStderr();
    EXPECT_TRUE(model.prompt_truncated());
  }
  {
    // No prompt_eval_count (a cached prompt on older servers): no check at all.
    json body = json::parse(OllamaChatReply("ok").body);
    body.erase("prompt_eval_count");
    server.Script({{.body = body.dump()}});
    OllamaModel model("llama3", options);
    (void)model.Complete(request);
    EXPECT_FALSE(model.prompt_truncated());
  }
}

TEST(HttpClient, TimeoutIsKTimeoutAndIsRetried) {
  FakeModelServer server;
  server.Script({{.body = OpenAIChatReply("late").body, .delay_s = 3.0},
                 {.body = OpenAIChatReply("late").body, .delay_s = 3.0}});
  ModelOptions options = FastOptions(server.url());
  options.timeout_s = 0.3;
  options.max_retries = 1;
  OpenAIModel model("test-model", options);
  const auto start = std::chrono::steady_clock::now();
  const std::optional<ModelError> error =
      CatchModelError([&] { (void)model.Complete(SimpleRequest()); });
  ASSERT_TRUE(error.has_value());
  const double elapsed = SecondsSince(start);
  EXPECT_EQ(error->kind(), ModelError::Kind::kTimeout) << error->what();
  EXPECT_EQ(error->status(), 0);
  EXPECT_NE(std::string(error->what()).find("timed out"), std::string::npos) << error->what();
  EXPECT_NE(std::string(error->what()).find("gave up after 2 attempts"), std::string::npos)
      << error->what();
  EXPECT_EQ(server.request_count(), 2u);
  EXPECT_GE(elapsed, 0.55);
  EXPECT_LT(elapsed, 2.5) << "the client must give up at its own limit, not the server's";
}

TEST(HttpClient, WaitsRetryAfterOn429ThenSucceeds) {
  FakeModelServer server;
  server.Script({{.status = 429,
                  .body = R"({"error": {"message": "Rate limit reached"}})",
                  .headers = {{"Retry-After", "1"}}},
                 OpenAIChatReply("Final Answer: done.")});
  ModelOptions options = FastOptions(server.url());
  options.max_retries = 2;
  OpenAIModel model("test-model", options);
  const auto start = std::chrono::steady_clock::now();
  const ChatResult result = model.Complete(SimpleRequest());
  const double elapsed = SecondsSince(start);
  EXPECT_EQ(result.text, "Final Answer: done.");
  EXPECT_EQ(server.request_count(), 2u);
  EXPECT_GE(elapsed, 0.9) << "Retry-After: 1 must be honoured over the 10 ms backoff";
  EXPECT_LT(elapsed, 3.0);
}

TEST(HttpClient, CountsAttempts) {
  FakeModelServer server;
  server.Script({{.status = 503, .body = "busy", .headers = {{"Retry-After", "0"}}},
                 {.status = 200, .body = "{}"}});
  internal::HttpOptions http;
  http.max_retries = 2;
  http.base_delay_s = 0.01;
  http.jitter_seed = 1;
  internal::HttpClient client(http);
  const internal::HttpResponse response = client.PostJson(server.url() + "/x", {}, "{}");
  EXPECT_TRUE(response.ok());
  EXPECT_EQ(response.attempts, 2);
  EXPECT_EQ(response.body, "{}");
}

TEST(HttpClient, RetryAfterBeyondTheLimitIsAnError) {
  FakeModelServer server;
  server.Script({{.status = 429,
                  .body = R"({"error": {"message": "Rate limit reached"}})",
                  .headers = {{"Retry-After", "30"}}},
                 OpenAIChatReply("never sent")});
  ModelOptions options = FastOptions(server.url());
  options.max_retries = 2;
  options.max_retry_after_s = 2.0;
  OpenAIModel model("test-model", options);
  const auto start = std::chrono::steady_clock::now();
  const std::optional<ModelError> error =
      CatchModelError([&] { (void)model.Complete(SimpleRequest()); });
  ASSERT_TRUE(error.has_value());
  EXPECT_LT(SecondsSince(start), 1.0) << "must not sleep 30 s";
  EXPECT_EQ(error->kind(), ModelError::Kind::kHttp);
  EXPECT_EQ(error->status(), 429);
  const std::string message = error->what();
  EXPECT_NE(message.find("max_retry_after_s"), std::string::npos) << message;
  EXPECT_NE(message.find("Rate limit reached"), std::string::npos) << message;
  EXPECT_EQ(server.request_count(), 1u);
}

TEST(HttpClient, ServerErrorThenSuccessSucceeds) {
  FakeModelServer server;
  server.Script({{.status = 500, .body = R"({"error": {"message": "overloaded"}})"},
                 OpenAIChatReply("Final Answer: done.")});
  ModelOptions options = FastOptions(server.url());
  options.max_retries = 2;
  OpenAIModel model("test-model", options);
  EXPECT_EQ(model.Complete(SimpleRequest()).text, "Final Answer: done.");
  EXPECT_EQ(server.request_count(), 2u);
}

TEST(HttpClient, ServerErrorEveryTimeNamesServerStatusAndMessage) {
  FakeModelServer server;
  server.SetHandler([](const fakes::ReceivedRequest&) {
    return FakeReply{.status = 500, .body = R"({"error": {"message": "the GPU caught fire"}})"};
  });
  ModelOptions options = FastOptions(server.url());
  options.max_retries = 2;
  OpenAIModel model("test-model", options);
  const std::optional<ModelError> error =
      CatchModelError([&] { (void)model.Complete(SimpleRequest()); });
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind(), ModelError::Kind::kHttp);
  EXPECT_EQ(error->status(), 500);
  EXPECT_EQ(error->server(), server.url() + "/v1/chat/completions");
  const std::string message = error->what();
  EXPECT_NE(message.find(server.url()), std::string::npos) << message;
  EXPECT_NE(message.find("HTTP 500"), std::string::npos) << message;
  EXPECT_NE(message.find("the GPU caught fire"), std::string::npos) << message;
  EXPECT_NE(message.find("gave up after 3 attempts"), std::string::npos) << message;
  EXPECT_EQ(server.request_count(), 3u);
}

TEST(HttpClient, ConnectionRefusedIsKConnection) {
  RefusingPort port;
  ModelOptions options = FastOptions(port.url());
  options.max_retries = 1;
  for (const std::string backend : {"openai", "ollama"}) {
    std::unique_ptr<LanguageModel> model = MakeLanguageModel(backend + ":test-model", options);
    const std::optional<ModelError> error =
        CatchModelError([&] { (void)model->Complete(SimpleRequest()); });
    ASSERT_TRUE(error.has_value());
    EXPECT_EQ(error->kind(), ModelError::Kind::kConnection) << backend << ": " << error->what();
    EXPECT_EQ(error->status(), 0);
    EXPECT_NE(std::string(error->what()).find("127.0.0.1"), std::string::npos) << error->what();
  }
}

TEST(HttpClient, ParsesRetryAfter) {
  EXPECT_EQ(internal::ParseRetryAfter("1"), 1.0);
  EXPECT_EQ(internal::ParseRetryAfter(" 2.5 "), 2.5);
  EXPECT_EQ(internal::ParseRetryAfter("soon"), std::nullopt);
  EXPECT_EQ(internal::ParseRetryAfter("5s"), std::nullopt);
  // An HTTP date in the past asks for no wait at all.
  EXPECT_EQ(internal::ParseRetryAfter("Wed, 21 Oct 2015 07:28:00 GMT"), 0.0);
}

TEST(RecordedModel, ReplayGivesTheRecordedResultsWithoutAServer) {
  TempFile file("record_replay");
  const ChatRequest first = SimpleRequest("first question");
  const ChatRequest second = SimpleRequest("second question");
  ChatResult recorded_first;
  ChatResult recorded_second;
  {
    FakeModelServer server;
    server.Script({OpenAIChatReply("answer one", 11, 1), OpenAIChatReply("answer two", 22, 2)});
    RecordedModel recorder(std::make_unique<OpenAIModel>("test-model", FastOptions(server.url())),
                           "openai:test-model", ModelOptions::Recording::kRecord, file.path());
    EXPECT_EQ(recorder.name(), "record(openai:test-model)");
    recorded_first = recorder.Complete(first);
    recorded_second = recorder.Complete(second);
    EXPECT_EQ(recorder.recorded_count(), 2);
    EXPECT_EQ(server.request_count(), 2u);
  }
  // The server is gone: everything now comes from the file.
  RecordedModel replay(nullptr, "openai:test-model", ModelOptions::Recording::kReplay, file.path());
  EXPECT_EQ(replay.name(), "replay(openai:test-model)");
  const std::vector<std::pair<ChatRequest, ChatResult>> exchanges = {{second, recorded_second},
                                                                     {first, recorded_first}};
  for (const auto& [request, expected] : exchanges) {
    const ChatResult result = replay.Complete(request);
    EXPECT_EQ(result.text, expected.text);
    EXPECT_EQ(result.finish_reason, expected.finish_reason);
    EXPECT_EQ(result.prompt_tokens, expected.prompt_tokens);
    EXPECT_EQ(result.completion_tokens, expected.completion_tokens);
    EXPECT_EQ(result.latency_ms, expected.latency_ms);
    EXPECT_EQ(result.raw, expected.raw);
  }
  EXPECT_EQ(replay.replayed_count(), 2);

  const std::optional<ModelError> error =
      CatchModelError([&] { (void)replay.Complete(SimpleRequest("never asked")); });
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind(), ModelError::Kind::kReplayMissing);
  EXPECT_NE(std::string(error->what()).find(file.path()), std::string::npos) << error->what();
  EXPECT_NE(std::string(error->what()).find("record-missing"), std::string::npos)
      << "the message says how to fix it: " << error->what();
}

TEST(RecordedModel, ReplayNeedsTheFile) {
  TempFile file("missing_recording");
  EXPECT_THROW(
      RecordedModel(nullptr, "openai:test-model", ModelOptions::Recording::kReplay, file.path()),
      std::runtime_error);
  EXPECT_THROW(
      RecordedModel(nullptr, "openai:test-model", ModelOptions::Recording::kRecord, file.path()),
      std::invalid_argument);
}

TEST(RecordedModel, RecordMissingCallsTheServerOnlyForNewRequests) {
  TempFile file("record_missing");
  FakeModelServer server;
  server.Script({OpenAIChatReply("answer one"), OpenAIChatReply("answer two")});
  {
    RecordedModel recorder(std::make_unique<OpenAIModel>("test-model", FastOptions(server.url())),
                           "openai:test-model", ModelOptions::Recording::kRecord, file.path());
    (void)recorder.Complete(SimpleRequest("first question"));
  }
  ASSERT_EQ(server.request_count(), 1u);

  ModelOptions options = FastOptions(server.url());
  options.recording = ModelOptions::Recording::kRecordMissing;
  options.recording_path = file.path();
  std::unique_ptr<LanguageModel> model = MakeLanguageModel("openai:test-model", options);
  EXPECT_EQ(model->name(), "record-missing(openai:test-model)");
  EXPECT_EQ(model->Complete(SimpleRequest("first question")).text, "answer one");
  EXPECT_EQ(server.request_count(), 1u) << "a recorded request must come from the file";
  EXPECT_EQ(model->Complete(SimpleRequest("second question")).text, "answer two");
  EXPECT_EQ(server.request_count(), 2u);
  EXPECT_EQ(model->Complete(SimpleRequest("second question")).text, "answer two");
  EXPECT_EQ(server.request_count(), 2u) << "a request recorded in this run replays too";

  // Both exchanges are now in the file, for a replay with no server at all.
  options.recording = ModelOptions::Recording::kReplay;
  options.base_url = RefusingPort().url();
  std::unique_ptr<LanguageModel> replay = MakeLanguageModel("openai:test-model", options);
  EXPECT_EQ(replay->Complete(SimpleRequest("first question")).text, "answer one");
  EXPECT_EQ(replay->Complete(SimpleRequest("second question")).text, "answer two");
}

TEST(RecordedModel, KeyDependsOnTheRequestNotTheServer) {
  const ChatRequest request = SimpleRequest();
  const std::string key = RecordedModel::RequestKey("openai:test-model", request);
  EXPECT_EQ(key.size(), 16u);
  EXPECT_EQ(key, RecordedModel::RequestKey("openai:test-model", SimpleRequest()));
  EXPECT_NE(key, RecordedModel::RequestKey("ollama:test-model", request));
  ChatRequest other = request;
  other.seed = 1;
  EXPECT_NE(key, RecordedModel::RequestKey("openai:test-model", other));
  other = request;
  other.json_schema = kSchema;
  EXPECT_NE(key, RecordedModel::RequestKey("openai:test-model", other));
}

TEST(RecordedModel, TornLastLineIsSkipped) {
  TempFile file("torn");
  {
    FakeModelServer server;
    server.Script({OpenAIChatReply("answer one")});
    RecordedModel recorder(std::make_unique<OpenAIModel>("test-model", FastOptions(server.url())),
                           "openai:test-model", ModelOptions::Recording::kRecord, file.path());
    (void)recorder.Complete(SimpleRequest("first question"));
  }
  {
    std::ofstream out(file.path(), std::ios::binary | std::ios::app);
    out << R"({"key": "0123456789abcdef", "result": {"text": "cut)";
  }
  ::testing::internal::CaptureStderr();
  RecordedModel replay(nullptr, "openai:test-model", ModelOptions::Recording::kReplay, file.path());
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(warnings.find("line 2"), std::string::npos) << warnings;
  EXPECT_EQ(replay.Complete(SimpleRequest("first question")).text, "answer one");
}

}  // namespace
}  // namespace placewise::agent
