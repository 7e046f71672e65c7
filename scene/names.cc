#include <placewise/scene/names.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <limits>

namespace placewise::scene {
namespace {

std::string Fold(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '_' || c == '-' || c == ' ') continue;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

}  // namespace

int EditDistance(std::string_view a, std::string_view b) {
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::string> NearestName(std::string_view name,
                                       std::span<const std::string> candidates) {
  // A name far longer than any candidate is near none of them (and costs length² to compare).
  if (name.size() > 128) return std::nullopt;
  const std::string folded = Fold(name);
  std::optional<std::string> best;
  int best_distance = std::numeric_limits<int>::max();
  for (const std::string& candidate : candidates) {
    const std::string other = Fold(candidate);
    const int distance = EditDistance(folded, other);
    const int allowed =
        std::max<int>(1, static_cast<int>(std::max(folded.size(), other.size())) / 3);
    if (distance <= allowed && distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

std::string DidYouMean(std::string_view name, std::span<const std::string> candidates) {
  const auto nearest = NearestName(name, candidates);
  if (!nearest || *nearest == name) return "";
  // (nearest is a candidate: a known, printable name)
  return " (did you mean \"" + *nearest + "\"?)";
}

std::string Lowercase(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string JoinList(std::span<const std::string> items, std::size_t limit) {
  std::size_t shown = items.size();
  if (limit > 0 && items.size() > limit) shown = limit;
  std::string out;
  for (std::size_t i = 0; i < shown; ++i) {
    if (i > 0) out += (i + 1 == shown && shown == items.size()) ? " and " : ", ";
    out += items[i];
  }
  if (shown < items.size()) out += " and " + std::to_string(items.size() - shown) + " more";
  return out;
}

std::string FormatMetres(double metres) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f m", metres);
  return buffer;
}

}  // namespace placewise::scene
