#include <placewise/scene/limits.h>

#include <cstdio>

#include <placewise/scene/error.h>

namespace placewise::scene {
namespace {

// The length of the valid UTF-8 sequence starting at text[i], or 0 when it is not one.
std::size_t SequenceAt(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xbf;  // the range of the second byte
  if (lead >= 0xc2 && lead <= 0xdf) {
    length = 2;
  } else if (lead >= 0xe0 && lead <= 0xef) {
    length = 3;
    if (lead == 0xe0) low = 0xa0;   // overlong
    if (lead == 0xed) high = 0x9f;  // surrogates
  } else if (lead >= 0xf0 && lead <= 0xf4) {
    length = 4;
    if (lead == 0xf0) low = 0x90;   // overlong
    if (lead == 0xf4) high = 0x8f;  // past U+10FFFF
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xbf) return 0;
  }
  return length;
}

std::string Hex(unsigned char c) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "0x%02x", c);
  return buffer;
}

}  // namespace

std::size_t InvalidUtf8At(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = SequenceAt(text, i);
    if (length == 0) return i;
    i += length;
  }
  return std::string_view::npos;
}

void CheckUtf8(std::string_view text, const std::string& what, const std::string& field) {
  const std::size_t at = InvalidUtf8At(text);
  if (at == std::string_view::npos) return;
  throw InputError(field, "invalid UTF-8 at byte " + std::to_string(at) + " (" +
                              Hex(static_cast<unsigned char>(text[at])) + ") in " + what +
                              " (placewise reads UTF-8 text only)");
}

void CheckLength(std::string_view text, std::size_t limit, const std::string& what,
                 const std::string& field) {
  if (text.size() <= limit) return;
  throw InputError(field, what + " is " + std::to_string(text.size()) +
                              " bytes, more than the limit of " + std::to_string(limit));
}

std::size_t CountWords(std::string_view text) {
  std::size_t words = 0;
  bool in_word = false;
  for (const char c : text) {
    const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
    if (!space && !in_word) ++words;
    in_word = !space;
  }
  return words;
}

std::string CommandProblem(std::string_view text) {
  if (const std::size_t at = InvalidUtf8At(text); at != std::string_view::npos)
    return "the command is not UTF-8 text (byte " + std::to_string(at) + ")";
  if (text.size() > limits::kCommandBytes) {
    return "the command is " + std::to_string(text.size()) + " bytes, more than the limit of " +
           std::to_string(limits::kCommandBytes);
  }
  if (const std::size_t words = CountWords(text); words > limits::kCommandWords) {
    return "the command has " + std::to_string(words) + " words, more than the limit of " +
           std::to_string(limits::kCommandWords) + "; say it as several commands";
  }
  return "";
}

std::string Printable(std::string_view text, std::size_t max_bytes) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (out.size() >= max_bytes) {
      out += "… (" + std::to_string(text.size() - i) + " more bytes)";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const std::size_t length = SequenceAt(text, i);
    if (length == 0) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02x", c);
      out += buffer;
      ++i;
    } else if (c < 0x20 || c == 0x7f) {
      if (c == '\n') {
        out += "\\n";
      } else if (c == '\t') {
        out += "\\t";
      } else if (c == '\r') {
        out += "\\r";
      } else {
        char buffer[8];
        std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
        out += buffer;
      }
      ++i;
    } else {
      out.append(text.substr(i, length));
      i += length;
    }
  }
  return out;
}

std::string Truncated(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  std::size_t end = max_bytes;
  // Back to the start of a character: continuation bytes are 10xxxxxx.
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xc0) == 0x80) --end;
  return std::string(text.substr(0, end)) + "…";
}

}  // namespace placewise::scene
