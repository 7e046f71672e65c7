// Small text helpers shared by every parser that names things: nearest-name suggestions for
// misspelt fields and relations, case folding, joining lists for messages.
//
//   auto hint = NearestName("leftof", {"left_of", "right_of"});   // "left_of"
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace placewise::scene {

// Levenshtein distance (insertions, deletions, substitutions, each cost 1).
int EditDistance(std::string_view a, std::string_view b);

// The candidate closest to `name` (ignoring case, '_', '-' and spaces), if it is close enough to
// be a plausible misspelling: at most a third of the longer name's length, and at least 1 edit.
std::optional<std::string> NearestName(std::string_view name,
                                       std::span<const std::string> candidates);

// " (did you mean \"x\"?)" or "" when nothing is close.
std::string DidYouMean(std::string_view name, std::span<const std::string> candidates);

std::string Lowercase(std::string_view text);

// "a, b and c"; with `limit`, "a, b, c and 7 more".
std::string JoinList(std::span<const std::string> items, std::size_t limit = 0);

// Formats a length in metres for messages: "0.034 m".
std::string FormatMetres(double metres);

}  // namespace placewise::scene
