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

#include "scene/error.h"
#include "scene/names.h"

namespace placewise::scene {

inline std::string FormatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

// Parses a whole document; a syntax error names the line and column.
inline nlohmann::json ParseJsonDocument(std::string_view text, const std::string& what) {
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    std::string message = e.what();
    if (const auto bracket = message.find("] "); bracket != std::string::npos) {
      message = message.substr(bracket + 2);
    }
    throw InputError("", "malformed " + what + " JSON: " + message);
  }
}

// Rejects keys outside `allowed`, suggesting the nearest allowed key.
inline void CheckKeys(const nlohmann::json& object, const std::string& field,
                      const std::vector<std::string>& allowed) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string hint = DidYouMean(key, allowed);
    throw InputError(field.empty() ? key : field + "." + key,
                     "unknown field" + (hint.empty() ? " (expected one of " + JoinList(allowed) + ")" : hint));
  }
}

inline double ReadNumber(const nlohmann::json& value, const std::string& field) {
  if (!value.is_number()) throw InputError(field, "expected a number, got " + std::string(value.type_name()));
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
    throw InputError(field, std::string("expected ") + form + " (" + std::to_string(N) + " numbers)");
  }
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) out[i] = ReadNumber(value[i], field + "[" + std::to_string(i) + "]");
  return out;
}

}  // namespace placewise::scene
