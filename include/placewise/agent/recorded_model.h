// Record / replay of model exchanges, one JSON line each in a JSONL file, keyed by a hash of the
// canonical request (model name, messages, temperature, seed, stop, max_tokens, schema; never
// the server, never credentials).
//
//   auto live = std::make_unique<OpenAIModel>("gpt-4o", options);
//   RecordedModel recorder(std::move(live), "openai:gpt-4o", ModelOptions::Recording::kRecord,
//                          "run.jsonl");
//   ...
//   RecordedModel replay(nullptr, "openai:gpt-4o", ModelOptions::Recording::kReplay, "run.jsonl");
//
// Modes: kRecord calls the inner model every time and appends; kReplay answers from the file only
// (an unrecorded request is ModelError kReplayMissing naming the key and the file);
// kRecordMissing answers from the file when it can and otherwise calls and appends. A replay
// returns the recorded ChatResult exactly, latency included. When one request was recorded
// several times, its n-th replay returns its n-th recording (the last one once they run out), so
// a run that repeated a request replays as it happened.
//
// The file is read once, by the constructor. A torn last line (a run killed mid-write) is
// skipped with a warning on stderr and the next append starts on a fresh line; any other
// unreadable line is an error.
#pragma once

#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <placewise/agent/language_model.h>

namespace placewise::agent {

class RecordedModel final : public LanguageModel {
 public:
  using Mode = ModelOptions::Recording;

  // `model_name` (a backend's name(), "openai:gpt-4o") goes into every key; `inner` may be null
  // in kReplay only. Throws std::invalid_argument for kOff, a missing inner model or an empty
  // path, and std::runtime_error naming the file and line when it cannot be read or opened for
  // appending (kReplay needs the file to exist).
  RecordedModel(std::unique_ptr<LanguageModel> inner, std::string model_name, Mode mode,
                std::string path);

  // "record(openai:gpt-4o)", "replay(openai:gpt-4o)", "record-missing(openai:gpt-4o)".
  std::string name() const override;

  // The key of `request` for `model_name`: FNV-1a 64 of the canonical request JSON, 16 hex digits.
  static std::string RequestKey(const std::string& model_name, const ChatRequest& request);

  int replayed_count() const;  // requests answered from the file
  int recorded_count() const;  // requests sent to the inner model and appended

 protected:
  ChatResult DoComplete(const ChatRequest& request) override;

 private:
  void Append(const std::string& key, const ChatRequest& request, const ChatResult& result);

  std::unique_ptr<LanguageModel> inner_;
  std::string model_name_;
  Mode mode_;
  std::string path_;
  mutable std::mutex mutex_;
  std::map<std::string, std::vector<ChatResult>> recorded_;
  std::map<std::string, std::size_t> next_replay_;
  std::ofstream out_;
  bool needs_newline_ = false;
  int replayed_ = 0;
  int recorded_new_ = 0;
};

}  // namespace placewise::agent
