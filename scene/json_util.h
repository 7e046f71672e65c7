// Strict JSON reading with messages that name the field. Internal to placewise (not installed):
// used by the scene, constraint and CLI readers.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <set>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/scene/error.h>
#include <placewise/scene/limits.h>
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

// A value of a document for a message: compact, cut after 60 bytes, never invalid UTF-8.
inline std::string EchoJson(const nlohmann::json& value) {
  return Printable(value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), 60);
}

// Reads JSON text one character at a time and tells which characters are its structure
// (brackets, commas, colons, literals) rather than part of a string: for one-pass scans of the
// text itself.
class JsonScanner {
 public:
  // Whether `c`, the next character, is outside every string (quotes count as inside).
  bool Structural(char c) {
    if (in_string_) {
      if (escaped_) {
        escaped_ = false;
      } else if (c == '\\') {
        escaped_ = true;
      } else if (c == '"') {
        in_string_ = false;
      }
      return false;
    }
    if (c == '"') {
      in_string_ = true;
      return false;
    }
    return true;
  }

 private:
  bool in_string_ = false;
  bool escaped_ = false;
};

namespace internal {

// Throws when arrays and objects nest deeper than limits::kJsonDepth: one pass over the text,
// before the parser (whose values would be destroyed, and echoed, recursively).
inline void CheckJsonDepth(std::string_view text, const std::string& what) {
  int depth = 0;
  JsonScanner scanner;
  std::size_t line = 1;
  for (const char c : text) {
    if (c == '\n') ++line;
    if (!scanner.Structural(c)) continue;
    if (c == '[' || c == '{') {
      if (++depth > limits::kJsonDepth) {
        throw InputError("", "the " + what + " JSON nests arrays and objects more than " +
                                 std::to_string(limits::kJsonDepth) + " levels deep (line " +
                                 std::to_string(line) + ")");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// Throws for a key or string with a NUL character or longer than limits::kJsonStringBytes,
// naming its field. Depth is bounded by CheckJsonDepth.
inline void CheckJsonStrings(const nlohmann::json& value, const std::string& field,
                             const std::string& what) {
  auto check = [&](const std::string& text, const std::string& at) {
    if (text.find('\0') != std::string::npos) {
      throw InputError(at, "a NUL character (\\u0000) is not allowed in the " + what + " JSON");
    }
    CheckLength(text, limits::kJsonStringBytes, "a string", at);
  };
  if (value.is_string()) {
    check(value.get_ref<const std::string&>(), field);
  } else if (value.is_object()) {
    for (const auto& [key, item] : value.items()) {
      const std::string at = field.empty() ? Printable(key, 40) : field + "." + Printable(key, 40);
      check(key, at);
      CheckJsonStrings(item, at, what);
    }
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i)
      CheckJsonStrings(value[i], field + "[" + std::to_string(i) + "]", what);
  }
}

}  // namespace internal

// Parses a whole document; a syntax error names the line and column, a number too large for a
// double names its field. Before parsing, the text is held to the input limits (limits.h):
// at most limits::kFileBytes, UTF-8, nested at most limits::kJsonDepth deep; after, no string
// holds a NUL or is longer than limits::kJsonStringBytes.
inline nlohmann::json ParseJsonDocument(std::string_view text, const std::string& what) {
  CheckLength(text, limits::kFileBytes, "the " + what + " JSON");
  CheckUtf8(text, "the " + what + " JSON");
  internal::CheckJsonDepth(text, what);
  nlohmann::json document;
  // A key given twice in one object is refused (the parser alone keeps the last silently).
  std::vector<std::set<std::string>> keys;
  const auto on_event = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) {
      keys.emplace_back();
    } else if (event == Event::object_end) {
      if (!keys.empty()) keys.pop_back();
    } else if (event == Event::key && !keys.empty()) {
      const std::string& key = parsed.get_ref<const std::string&>();
      if (!keys.back().insert(key).second) {
        throw InputError(Printable(key, 40),
                         "the key is given twice in one object of the " + what + " JSON");
      }
    }
    return true;
  };
  try {
    document = nlohmann::json::parse(text.begin(), text.end(), on_event);
  } catch (const nlohmann::json::parse_error& e) {
    std::string message = e.what();
    if (const auto bracket = message.find("] "); bracket != std::string::npos) {
      message = message.substr(bracket + 2);
    }
    throw InputError("", "malformed " + what + " JSON: " + Printable(message, 300));
  } catch (const nlohmann::json::exception&) {
    internal::JsonPathTracker tracker;
    nlohmann::json::sax_parse(text.begin(), text.end(), &tracker);
    throw InputError(tracker.Path(), "expected a finite number, got " +
                                         Printable(tracker.token(), 40) +
                                         " (too large for a double) in the " + what + " JSON");
  }
  internal::CheckJsonStrings(document, "", what);
  return document;
}

// Rejects keys outside `allowed`, suggesting the nearest allowed key.
inline void CheckKeys(const nlohmann::json& object, const std::string& field,
                      const std::vector<std::string>& allowed) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string hint = key.size() <= 64 ? DidYouMean(key, allowed) : "";
    const std::string name = Printable(key, 40);
    throw InputError(
        field.empty() ? name : field + "." + name,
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
