#include <placewise/agent/recorded_model.h>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace placewise::agent {
namespace {

using nlohmann::json;

std::string Dump(const json& value) {
  return value.dump(-1, ' ', /*ensure_ascii=*/false, json::error_handler_t::replace);
}

json CanonicalRequest(const std::string& model_name, const ChatRequest& request) {
  json messages = json::array();
  for (const ChatMessage& message : request.messages) {
    messages.push_back({{"role", message.role}, {"content", message.content}});
  }
  // nlohmann::json keeps object keys sorted, so the dump is canonical; a schema is parsed and
  // re-dumped so that its formatting does not change the key.
  json canonical = {{"model", model_name},
                    {"messages", std::move(messages)},
                    {"temperature", request.temperature},
                    {"seed", request.seed ? json(*request.seed) : json(nullptr)},
                    {"stop", request.stop},
                    {"max_tokens", request.max_tokens},
                    {"json_schema", nullptr}};
  if (!request.json_schema.empty()) {
    canonical["json_schema"] = json::parse(request.json_schema, nullptr, false);
    canonical["schema_name"] = request.schema_name;
  }
  return canonical;
}

json ResultToJson(const ChatResult& result) {
  return {{"text", result.text},
          {"finish_reason", result.finish_reason},
          {"prompt_tokens", result.prompt_tokens},
          {"completion_tokens", result.completion_tokens},
          {"latency_ms", result.latency_ms},
          {"raw", result.raw}};
}

// Throws std::runtime_error when `line` is not one exchange.
std::pair<std::string, ChatResult> ParseExchange(const std::string& line) {
  const json doc = json::parse(line);  // json::parse_error on bad JSON
  if (!doc.is_object()) throw std::runtime_error("not a JSON object");
  const auto key = doc.find("key");
  const auto result = doc.find("result");
  if (key == doc.end() || !key->is_string()) throw std::runtime_error("no \"key\" string");
  if (result == doc.end() || !result->is_object()) throw std::runtime_error("no \"result\" object");
  ChatResult parsed;
  parsed.text = result->at("text").get<std::string>();
  parsed.finish_reason = result->at("finish_reason").get<std::string>();
  parsed.prompt_tokens = result->at("prompt_tokens").get<int>();
  parsed.completion_tokens = result->at("completion_tokens").get<int>();
  parsed.latency_ms = result->at("latency_ms").get<double>();
  parsed.raw = result->at("raw").get<std::string>();
  return {key->get<std::string>(), std::move(parsed)};
}

const char* ModeName(ModelOptions::Recording mode) {
  switch (mode) {
    case ModelOptions::Recording::kRecord:
      return "record";
    case ModelOptions::Recording::kReplay:
      return "replay";
    case ModelOptions::Recording::kRecordMissing:
      return "record-missing";
    case ModelOptions::Recording::kOff:
      break;
  }
  return "off";
}

}  // namespace

RecordedModel::RecordedModel(std::unique_ptr<LanguageModel> inner, std::string model_name,
                             Mode mode, std::string path)
    : inner_(std::move(inner)),
      model_name_(std::move(model_name)),
      mode_(mode),
      path_(std::move(path)) {
  if (mode_ == Mode::kOff) throw std::invalid_argument("RecordedModel: the mode is kOff");
  if (path_.empty()) throw std::invalid_argument("ModelOptions::recording_path: empty");
  if (model_name_.empty() && inner_) model_name_ = inner_->name();
  if (model_name_.empty()) throw std::invalid_argument("RecordedModel: the model name is empty");
  if (!inner_ && mode_ != Mode::kReplay) {
    throw std::invalid_argument(std::string("RecordedModel: mode ") + ModeName(mode_) +
                                " needs a model to call");
  }

  std::ifstream in(path_, std::ios::binary);
  if (!in && mode_ == Mode::kReplay) {
    throw std::runtime_error("recording '" + path_ +
                             "' cannot be read; record it first against a live server (--record, "
                             "or --record-missing; in C++, Recording::kRecord or "
                             "kRecordMissing)");
  }
  if (in) {
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();
    needs_newline_ = !text.empty() && text.back() != '\n';
    std::size_t line_start = 0;
    for (int line_number = 1; line_start < text.size(); ++line_number) {
      std::size_t line_end = text.find('\n', line_start);
      const bool last = line_end == std::string::npos;
      if (last) line_end = text.size();
      const std::string line = text.substr(line_start, line_end - line_start);
      line_start = line_end + 1;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      // Only the replaying modes need the exchanges; kRecord just appends.
      if (mode_ == Mode::kRecord) continue;
      try {
        auto [key, result] = ParseExchange(line);
        recorded_[key].push_back(std::move(result));
      } catch (const std::exception& e) {
        if (last && needs_newline_) {
          std::cerr << "placewise: warning: recording '" << path_ << "' line " << line_number
                    << " is incomplete (a run stopped while writing it?); skipped\n";
          continue;
        }
        throw std::runtime_error("recording '" + path_ + "' line " + std::to_string(line_number) +
                                 ": not an exchange (" + e.what() + "); fix or delete the line");
      }
    }
  }
  if (mode_ != Mode::kReplay) {
    out_.open(path_, std::ios::binary | std::ios::app);
    if (!out_) {
      throw std::runtime_error("recording '" + path_ + "' cannot be opened for appending");
    }
  }
}

std::string RecordedModel::name() const {
  return std::string(ModeName(mode_)) + "(" + model_name_ + ")";
}

std::string RecordedModel::RequestKey(const std::string& model_name, const ChatRequest& request) {
  const std::string canonical = Dump(CanonicalRequest(model_name, request));
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : canonical) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

int RecordedModel::replayed_count() const {
  std::lock_guard lock(mutex_);
  return replayed_;
}

int RecordedModel::recorded_count() const {
  std::lock_guard lock(mutex_);
  return recorded_new_;
}

ChatResult RecordedModel::DoComplete(const ChatRequest& request) {
  const std::string key = RequestKey(model_name_, request);
  if (mode_ != Mode::kRecord) {
    std::lock_guard lock(mutex_);
    if (auto it = recorded_.find(key); it != recorded_.end()) {
      std::size_t& next = next_replay_[key];
      const ChatResult& result = it->second[std::min(next, it->second.size() - 1)];
      ++next;
      ++replayed_;
      return result;
    }
    if (mode_ == Mode::kReplay) {
      std::size_t exchanges = 0;
      for (const auto& [recorded_key, results] : recorded_) exchanges += results.size();
      throw ModelError(
          ModelError::Kind::kReplayMissing, path_, 0,
          name() + ": request " + key + " (" + std::to_string(request.messages.size()) +
              " messages) was never recorded in '" + path_ + "' (" + std::to_string(exchanges) +
              " exchanges there); record it against a live server with "
              "--record-missing (in C++, Recording::kRecordMissing)");
    }
  }
  ChatResult result = inner_->Complete(request);
  Append(key, request, result);
  return result;
}

void RecordedModel::Append(const std::string& key, const ChatRequest& request,
                           const ChatResult& result) {
  const json line = {{"key", key},
                     {"model", model_name_},
                     {"request", CanonicalRequest(model_name_, request)},
                     {"result", ResultToJson(result)}};
  std::lock_guard lock(mutex_);
  if (needs_newline_) out_ << '\n';
  needs_newline_ = false;
  out_ << Dump(line) << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error("recording '" + path_ + "': writing failed");
  ++recorded_new_;
  if (mode_ == Mode::kRecordMissing) {
    recorded_[key].push_back(result);
    ++next_replay_[key];
  }
}

}  // namespace placewise::agent
