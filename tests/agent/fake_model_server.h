// A loopback HTTP server that plays a model server for the backend tests: it answers POSTs with
// scripted replies (status, headers, body, a delay, a body cut short) and keeps every request it
// received for the test to inspect.
//
//   FakeModelServer server;
//   server.Script({OpenAIChatReply("Final Answer: done"), {.status = 500, .body = "..."}});
//   ModelOptions options;
//   options.base_url = server.url();
//   OpenAIModel model("test-model", options);
//   model.Complete(request);
//   server.requests()[0].json["messages"] ...
#pragma once

#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace placewise::agent::fakes {

struct FakeReply {
  int status = 200;
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers = {};
  // Waits this long before answering; the wait ends early when the server stops, so a test
  // whose client timed out does not wait for it in teardown.
  double delay_s = 0.0;
  // When larger than body.size(): announces this Content-Length, sends the body and drops the
  // connection (a server that died mid-reply).
  std::size_t declared_length = 0;
  // When > 0: sends the body one byte at a time, this many seconds apart (a server that drips).
  double drip_s = 0.0;
};

struct ReceivedRequest {
  std::string path;
  std::string body;
  std::string authorization;  // the Authorization header, "" when absent
  nlohmann::json json;        // the body parsed; discarded when it is not JSON
};

// An OpenAI /v1/chat/completions answer with `text` as the assistant's content.
inline FakeReply OpenAIChatReply(const std::string& text, int prompt_tokens = 120,
                                 int completion_tokens = 30) {
  const nlohmann::json body = {{"id", "chatcmpl-test"},
                               {"object", "chat.completion"},
                               {"choices",
                                {{{"index", 0},
                                  {"message", {{"role", "assistant"}, {"content", text}}},
                                  {"finish_reason", "stop"}}}},
                               {"usage",
                                {{"prompt_tokens", prompt_tokens},
                                 {"completion_tokens", completion_tokens},
                                 {"total_tokens", prompt_tokens + completion_tokens}}}};
  return {.status = 200, .body = body.dump()};
}

// An Ollama /api/chat answer (not streamed) with `text` as the assistant's content.
inline FakeReply OllamaChatReply(const std::string& text, int prompt_eval_count = 120,
                                 int eval_count = 30) {
  const nlohmann::json body = {{"model", "llama3"},
                               {"created_at", "2024-05-01T12:00:00Z"},
                               {"message", {{"role", "assistant"}, {"content", text}}},
                               {"done_reason", "stop"},
                               {"done", true},
                               {"prompt_eval_count", prompt_eval_count},
                               {"eval_count", eval_count}};
  return {.status = 200, .body = body.dump()};
}

class FakeModelServer {
 public:
  using Handler = std::function<FakeReply(const ReceivedRequest&)>;

  // Starts listening on 127.0.0.1 at a free port; replies come from Script() or SetHandler().
  FakeModelServer() {
    // A client that timed out has closed its socket before the delayed reply is written.
    std::signal(SIGPIPE, SIG_IGN);
    server_.set_keep_alive_max_count(1);
    server_.Post(".*", [this](const httplib::Request& request, httplib::Response& response) {
      Answer(request, response);
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    if (port_ <= 0) throw std::runtime_error("FakeModelServer: cannot bind 127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    // stop() does nothing until the accept loop runs, so teardown must not come before it.
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }

  ~FakeModelServer() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    stopping_cv_.notify_all();
    server_.stop();
    thread_.join();
  }

  FakeModelServer(const FakeModelServer&) = delete;
  FakeModelServer& operator=(const FakeModelServer&) = delete;

  // Replies in this order, one per request; a request after the last gets a 500 that says so.
  void Script(std::vector<FakeReply> replies) {
    std::lock_guard handler_lock(handler_mutex_);
    std::lock_guard lock(mutex_);
    script_.assign(replies.begin(), replies.end());
    handler_ = nullptr;
  }

  // Computes every reply; calls are serialized, so the handler may keep state (a mutable
  // lambda's captures) and needs no locking of its own.
  void SetHandler(Handler handler) {
    std::lock_guard handler_lock(handler_mutex_);
    std::lock_guard lock(mutex_);
    handler_ = std::move(handler);
  }

  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  int port() const { return port_; }

  std::vector<ReceivedRequest> requests() const {
    std::lock_guard lock(mutex_);
    return requests_;
  }
  std::size_t request_count() const {
    std::lock_guard lock(mutex_);
    return requests_.size();
  }

 private:
  void Answer(const httplib::Request& request, httplib::Response& response) {
    ReceivedRequest received;
    received.path = request.path;
    received.body = request.body;
    received.authorization = request.get_header_value("Authorization");
    received.json = nlohmann::json::parse(request.body, nullptr, /*allow_exceptions=*/false);

    FakeReply reply;
    {
      // Held while the handler runs (not copied: its state must carry over between requests);
      // SetHandler() takes it too.
      std::lock_guard handler_lock(handler_mutex_);
      bool use_handler = false;
      {
        std::lock_guard lock(mutex_);
        requests_.push_back(received);
        use_handler = static_cast<bool>(handler_);
        if (!use_handler) {
          if (script_.empty()) {
            reply = {.status = 500,
                     .body = R"({"error": {"message": "fake server: no scripted reply left"}})"};
          } else {
            reply = std::move(script_.front());
            script_.pop_front();
          }
        }
      }
      if (use_handler) reply = handler_(received);
    }

    if (reply.delay_s > 0.0) {
      std::unique_lock lock(mutex_);
      stopping_cv_.wait_for(lock, std::chrono::duration<double>(reply.delay_s),
                            [this] { return stopping_; });
    }
    response.status = reply.status;
    for (const auto& [name, value] : reply.headers) response.set_header(name, value);
    if (reply.drip_s > 0.0) {
      const std::string body = reply.body;
      const double drip_s = reply.drip_s;
      response.set_content_provider(
          body.size(), "application/json",
          [this, body, drip_s](std::size_t offset, std::size_t, httplib::DataSink& sink) {
            std::unique_lock lock(mutex_);
            if (stopping_cv_.wait_for(lock, std::chrono::duration<double>(drip_s),
                                      [this] { return stopping_; }))
              return false;
            lock.unlock();
            sink.write(body.data() + offset, 1);
            return true;
          });
    } else if (reply.declared_length > reply.body.size()) {
      const std::string body = reply.body;
      response.set_content_provider(
          reply.declared_length, "application/json",
          [body](std::size_t offset, std::size_t /*length*/, httplib::DataSink& sink) {
            if (offset >= body.size()) return false;  // cancels: the connection is dropped
            sink.write(body.data() + offset, body.size() - offset);
            return true;
          });
    } else {
      response.set_content(reply.body, "application/json");
    }
  }

  httplib::Server server_;
  std::thread thread_;
  int port_ = -1;
  mutable std::mutex mutex_;
  std::mutex handler_mutex_;
  std::condition_variable stopping_cv_;
  bool stopping_ = false;
  Handler handler_;
  std::deque<FakeReply> script_;
  std::vector<ReceivedRequest> requests_;
};

// A loopback port that is bound but not listening: connecting to it is refused, and no other
// process can start listening on it while this object lives.
class RefusingPort {
 public:
  RefusingPort() {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    socklen_t size = sizeof address;
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &size) != 0) {
      if (fd_ >= 0) ::close(fd_);
      throw std::runtime_error("RefusingPort: cannot bind a loopback port");
    }
    port_ = ntohs(address.sin_port);
  }
  ~RefusingPort() {
    if (fd_ >= 0) ::close(fd_);
  }
  RefusingPort(const RefusingPort&) = delete;
  RefusingPort& operator=(const RefusingPort&) = delete;

  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }

 private:
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace placewise::agent::fakes
