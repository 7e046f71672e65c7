// What placewise accepts at its input boundaries — files, command-line text, model replies — and
// the checks that enforce it. Every reader fails fast with an InputError naming the limit, before
// any work that grows with the input; below the limits the parsers run in near-linear time.
//
//   scene::CheckUtf8(text, "scene file");             // throws: "invalid UTF-8 at byte 143 (0xff)"
//   std::cerr << scene::Printable(untrusted, 60);      // escaped, cut, safe to echo
//
// docs/limits.md lists every limit with the reason for its value.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace placewise::scene {

namespace limits {
// A JSON file (scene, constraints, detections, suite, camera, result, trajectory).
inline constexpr std::size_t kFileBytes = std::size_t{16} << 20;
// Arrays and objects inside each other in one JSON document.
inline constexpr int kJsonDepth = 64;
// A string in a JSON document (ids, names, commands): one long enough for any command.
inline constexpr std::size_t kJsonStringBytes = std::size_t{64} << 10;
// Objects in a scene (on the table and held), and detections in one frame.
inline constexpr std::size_t kObjects = 500;
// A table's side, metres.
inline constexpr double kTableSide = 20.0;
// An object's size along any axis (a box's side, a cylinder's diameter or height), metres.
inline constexpr double kObjectSide = 2.0;
// A command (plan, parse, a session line, a suite's command) and a --where phrase, in bytes.
inline constexpr std::size_t kCommandBytes = 2000;
// Words in a command (runs of letters, digits and the like between spaces); the longest command
// of the shipped suites has 27.
inline constexpr std::size_t kCommandWords = 100;
// Objects one constraint refers to, and the nouns a phrase lists.
inline constexpr std::size_t kReferences = 16;
// Constraints in one placement request.
inline constexpr std::size_t kConstraints = 64;
// A model's reply (its text), and the HTTP body it comes in.
inline constexpr std::size_t kReplyBytes = std::size_t{64} << 10;
inline constexpr std::size_t kReplyBodyBytes = std::size_t{1} << 20;
// What a ReAct step may carry to a tool, and what a final answer keeps.
inline constexpr std::size_t kActionInputBytes = 2000;
inline constexpr std::size_t kFinalAnswerBytes = 4000;
}  // namespace limits

// The offset of the first byte that does not start or continue a valid UTF-8 sequence (overlong
// forms, surrogates and code points past U+10FFFF are invalid), or npos when `text` is valid.
std::size_t InvalidUtf8At(std::string_view text);

// Throws InputError(field, "invalid UTF-8 at byte N (0xNN) in WHAT") when `text` is not UTF-8.
void CheckUtf8(std::string_view text, const std::string& what, const std::string& field = "");

// Throws InputError(field, "WHAT is N bytes, more than the limit of M") when it is too long.
void CheckLength(std::string_view text, std::size_t limit, const std::string& what,
                 const std::string& field = "");

// Whitespace-separated words of `text`.
std::size_t CountWords(std::string_view text);

// The checks every command passes before it is read (UTF-8, limits::kCommandBytes,
// limits::kCommandWords): "" when it passes, else why not ("the command is 2400 bytes, ...").
std::string CommandProblem(std::string_view text);

// `text` made safe to echo in a message or JSON: invalid UTF-8 bytes as \xNN, control characters
// as \n, \t or \u00NN, cut after `max_bytes` with "…" and the length left out.
std::string Printable(std::string_view text, std::size_t max_bytes = 80);

// `text` cut to at most `max_bytes` on a UTF-8 character boundary, "…" appended when cut.
std::string Truncated(std::string_view text, std::size_t max_bytes);

}  // namespace placewise::scene
