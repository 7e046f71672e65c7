// Strict JSON reading with messages that name the field. Internal to placewise (not installed):
// used by the scene, constraint and CLI readers.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/scene/error.h>
#include <placewise/scene/names.h>

namespace placewise::scene {

inline std::string FormatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

namespace internal {

// Follows a document through nlohmann's SAX events to tell where parsing stopped, as a field path
// ("objects[0].position[1]"): the DOM parser reports a number too large for a double ("1e999")
// without saying where.
class JsonPathTracker {
 public:
  using json = nlohmann::json;

  bool null() { return Value(); }
  bool boolean(bool) { return Value(); }
  bool number_integer(json::number_integer_t) { return Value(); }
  bool number_unsigned(json::number_unsigned_t) { return Value(); }
  bool number_float(json::number_float_t, const json::string_t&) { return Value(); }
  bool string(json::string_t&) { return Value(); }
  bool binary(json::binary_t&) { return Value(); }
  bool start_object(std::size_t) { return Push(false); }
  bool key(json::string_t& key) {
    if (!frames_.empty()) frames_.back().key = key;
    return true;
  }
  bool end_object() { return Pop(); }
  bool start_array(std::size_t) { return Push(true); }
  bool end_array() { return Pop(); }
  bool parse_error(std::size_t, const std::string& token, const json::exception&) {
    token_ = token;
    return false;
  }

  // The path of the value that was being read when parsing stopped, and its text.
  std::string Path() const {
    std::string path;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& frame = frames_[i];
      if (frame.array) {
        // The value being read has not been counted yet.
        path += '[';
        path += std::to_string(frame.index + (i + 1 == frames_.size() ? 1 : 0));
        path += ']';
      } else {
        if (!path.empty()) path += '.';
        path += frame.key;
      }
    }
    return path;
  }
  const std::string& token() const { return token_; }

 private:
  struct Frame {
    bool array = false;
    long index = -1;  // arrays: of the last value read
    std::string key;  // objects: of the value being read
  };
  bool Value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool Push(bool array) {
    Value();
    frames_.push_back(Frame{array, -1, ""});
    return true;
  }
  bool Pop() {
    frames_.pop_back();
    return true;
  }

  std::vector<Frame> frames_;
  std::string token_;
};

}  // namespace internal

// Parses a whole document; a syntax error names the line and column, a number too large for a
// double names its field.
inline nlohmann::json ParseJsonDocument(std::string_view text, const std::string& what) {
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    std::string message = e.what();
    if (const auto bracket = message.find("] "); bracket != std::string::npos) {
      message = message.substr(bracket + 2);
    }
    throw InputError("", "malformed " + what + " JSON: " + message);
  } catch (const nlohmann::json::exception&) {
    internal::JsonPathTracker tracker;
    nlohmann::json::sax_parse(text.begin(), text.end(), &tracker);
    throw InputError(tracker.Path(), "expected a finite number, got " + tracker.token() +
                                         " (too large for a double) in the " + what + " JSON");
  }
}

// Rejects keys outside `allowed`, suggesting the nearest allowed key.
inline void CheckKeys(const nlohmann::json& object, const std::string& field,
                      const std::vector<std::string>& allowed) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string hint = DidYouMean(key, allowed);
    throw InputError(
        field.empty() ? key : field + "." + key,
        "unknown field" + (hint.empty() ? " (expected one of " + JoinList(allowed) + ")" : hint));
  }
}

inline double ReadNumber(const nlohmann::json& value, const std::string& field) {
  if (!value.is_number())
    throw InputError(field, "expected a number, got " + std::string(value.type_name()));
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InputError(field, "expected a finite number");
  return number;
}

inline double ReadNumber(const nlohmann::json& object, const char* key, const std::string& field) {
  const std::string path = field.empty() ? key : field + "." + key;
  if (!object.contains(key)) throw InputError(path, "missing");
  return ReadNumber(object.at(key), path);
}

template <int N>
Eigen::Matrix<double, N, 1> ReadVector(const nlohmann::json& value, const std::string& field,
                                       const char* form) {
  if (!value.is_array() || value.size() != N) {
    throw InputError(field,
                     std::string("expected ") + form + " (" + std::to_string(N) + " numbers)");
  }
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) out[i] = ReadNumber(value[i], field + "[" + std::to_string(i) + "]");
  return out;
}

}  // namespace placewise::scene
