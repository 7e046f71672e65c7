// The PCL translation unit of perception/: cloud files, the voxel grid, the table plane and the
// clusters. Hulls come from scene::ConvexHull2 (CGAL), so no CGAL here. PCL writes cloud files;
// placewise's own readers read them (PCD here, PLY in scene/mesh_io), never PCL's.
#include <placewise/perception/cloud.h>
#include <placewise/perception/settle.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <placewise/scene/error.h>
#include <placewise/scene/limits.h>
#include <placewise/scene/mesh_io.h>
#include <placewise/scene/names.h>
#include <placewise/scene/polygon.h>
#include <placewise/scene/shape.h>
#include "scene/json_util.h"

namespace placewise::perception {
namespace {

using scene::InputError;
using Point = pcl::PointXYZRGB;
using Cloud = pcl::PointCloud<Point>;

// PCL prints its own errors for unreadable files; ours name the file instead.
class QuietPcl {
 public:
  QuietPcl() : level_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(level_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL level_;
};

std::string Extension(const std::string& path) {
  return scene::Lowercase(std::filesystem::path(path).extension().string());
}

constexpr std::uintmax_t kMaxCloudBytes = std::uintmax_t{1} << 30;

[[noreturn]] void CannotRead(const std::string& path, const std::string& why) {
  throw InputError("cloud", "cannot read a point cloud from '" + path + "': " + why);
}

// The bytes of a cloud file: a regular file of at most 1 GiB.
std::string CloudFileBytes(const std::string& path) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error || !std::filesystem::is_regular_file(path, error)) CannotRead(path, "not a file");
  if (size > kMaxCloudBytes) {
    CannotRead(path,
               "it has " + std::to_string(size) + " bytes, more than the 1 GiB a cloud may have");
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.read(bytes.data(), static_cast<std::streamsize>(size))) {
    throw InputError("cloud", "cannot read a point cloud from '" + path + "'");
  }
  return bytes;
}

// A header's number: decimal digits only (no sign), at most `max`.
std::optional<std::uint64_t> WholeNumber(std::string_view word, std::uint64_t max) {
  if (word.empty() || word.size() > 12) return std::nullopt;
  std::uint64_t value = 0;
  for (char c : word) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (value > max) return std::nullopt;
  return value;
}

// A line's words, split at spaces, tabs and carriage returns, into `words`.
void SplitWords(std::string_view line, std::vector<std::string_view>& words) {
  words.clear();
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ' ' || line[i] == '\t' || line[i] == '\r') {
      if (i > start) words.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  }
}

// PCD files (v0.7, as PCL writes them) are read here, not by PCL: PCL's reader trusted its
// header (a negative SIZE, found by the fuzzer, made it allocate about 24 GB, an absurd one write
// past its buffer), and under ASan the fuzzer kept finding the heap corrupted (a freed block
// overwritten) after PCD files had gone through it. Every number of the header is checked, and
// every count against the bytes that follow, before anything is allocated.
constexpr std::size_t kMaxHeaderBytes = 1u << 20;
constexpr std::uint64_t kMaxPointBytes = 1u << 20;
constexpr std::uint64_t kMaxPoints = (std::uint64_t{1} << 32) - 1;

struct PcdField {
  std::string name;
  std::uint64_t size = 0;    // of one value: 1, 2, 4 or 8 bytes
  char type = 'F';           // F float, I signed, U unsigned
  std::uint64_t count = 1;   // values, 1 to 2^20
  std::uint64_t offset = 0;  // the bytes of the fields before it in a point
  std::uint64_t bytes() const { return size * count; }
};

enum class PcdData { kAscii, kBinary, kCompressed };

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t point_bytes = 0;  // of all fields
  std::uint64_t values = 0;       // of a point, all fields' counts
  std::uint64_t points = 0;
  std::array<std::size_t, 3> xyz = {0, 0, 0};  // fields x, y, z
  std::optional<std::size_t> color;            // rgb or rgba, 4 bytes of 0x00RRGGBB
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();
  PcdData data = PcdData::kAscii;
  std::size_t body = 0;  // the byte after DATA's line
  int lines = 0;         // the header's, DATA's included
};

// The header of a PCD file: `# comment` lines, blank lines and the lines VERSION, FIELDS (or
// COLUMNS), SIZE, TYPE, COUNT (default 1 each), WIDTH, HEIGHT (default 1), VIEWPOINT, POINTS,
// each once, up to DATA ascii | binary | binary_compressed; every other line is an error.
PcdHeader ParsePcdHeader(std::string_view bytes, const std::string& path) {
  PcdHeader header;
  std::vector<std::string_view> fields;
  std::vector<std::uint64_t> sizes, counts;
  std::vector<char> types;
  std::map<std::string, int, std::less<>> seen;  // a keyword's line
  std::optional<std::uint64_t> width, height, points;
  const std::string_view head = bytes.substr(0, kMaxHeaderBytes + 1);
  std::vector<std::string_view> words;
  std::size_t pos = 0;
  int number = 0;
  for (bool data = false; !data;) {
    if (pos >= bytes.size()) {
      CannotRead(path, number == 0 ? "the file is empty"
                                   : "the header ends at line " + std::to_string(number) +
                                         " without a DATA line");
    }
    const std::size_t eol = head.find('\n', pos);
    if (eol == std::string_view::npos && head.size() > kMaxHeaderBytes) {
      CannotRead(path, "the header is longer than 1 MiB");
    }
    const std::size_t end = eol == std::string_view::npos ? bytes.size() : eol;
    SplitWords(bytes.substr(pos, end - pos), words);
    pos = end == bytes.size() ? end : end + 1;
    ++number;
    if (words.empty() || words[0][0] == '#') continue;
    const std::string at = " (header line " + std::to_string(number) + ")";
    const std::string key = words[0] == "COLUMNS" ? "FIELDS" : std::string(words[0]);
    static constexpr std::string_view kKeywords[] = {"VERSION", "FIELDS", "SIZE",   "TYPE",
                                                     "COUNT",   "WIDTH",  "HEIGHT", "VIEWPOINT",
                                                     "POINTS",  "DATA"};
    if (std::find(std::begin(kKeywords), std::end(kKeywords), key) == std::end(kKeywords)) {
      CannotRead(path, "header line " + std::to_string(number) + " starts with '" +
                           scene::Printable(words[0], 40) +
                           "', not VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, "
                           "POINTS or DATA");
    }
    if (const auto [first, fresh] = seen.emplace(key, number); !fresh) {
      CannotRead(path, "a second " + key + " line" + at + ", after the one of line " +
                           std::to_string(first->second));
    }
    // The words after the keyword, for a message.
    std::string rest;
    for (std::size_t i = 1; i < words.size(); ++i) {
      if (i > 1) rest += ' ';
      rest += words[i];
    }
    rest = scene::Printable(rest, 40);
    if (key == "VERSION") {
      if (words.size() != 2) CannotRead(path, "VERSION '" + rest + "' is not one word" + at);
    } else if (key == "FIELDS") {
      if (words.size() < 2) CannotRead(path, "FIELDS names no field" + at);
      fields.assign(words.begin() + 1, words.end());
    } else if (key == "SIZE" || key == "COUNT") {
      const bool size = key == "SIZE";
      for (std::size_t i = 1; i < words.size(); ++i) {
        const auto n = WholeNumber(words[i], size ? 8 : 1u << 20);
        if (size && (!n || (*n != 1 && *n != 2 && *n != 4 && *n != 8))) {
          CannotRead(path, "SIZE " + scene::Printable(words[i], 20) + " of field " +
                               std::to_string(i) + " is not 1, 2, 4 or 8 bytes" + at);
        }
        if (!size && (!n || *n == 0)) {
          CannotRead(path, "COUNT " + scene::Printable(words[i], 20) + " of field " +
                               std::to_string(i) + " is not a whole number from 1 to 1048576" + at);
        }
        (size ? sizes : counts).push_back(*n);
      }
    } else if (key == "TYPE") {
      for (std::size_t i = 1; i < words.size(); ++i) {
        if (words[i] != "F" && words[i] != "I" && words[i] != "U") {
          CannotRead(path, "TYPE " + scene::Printable(words[i], 20) + " of field " +
                               std::to_string(i) + " is not F, I or U" + at);
        }
        types.push_back(words[i][0]);
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      const auto n = words.size() == 2 ? WholeNumber(words[1], kMaxPoints) : std::nullopt;
      if (!n) CannotRead(path, key + " " + rest + " is not a whole number of points" + at);
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = *n;
    } else if (key == "VIEWPOINT") {
      double v[7];
      bool good = words.size() == 8;
      for (std::size_t i = 1; good && i < 8; ++i) {
        const char* const first = words[i].data();
        const char* const last = first + words[i].size();
        const auto [ptr, ec] = std::from_chars(first, last, v[i - 1]);
        good = ec == std::errc() && ptr == last && std::isfinite(v[i - 1]);
      }
      if (!good) {
        CannotRead(path,
                   "VIEWPOINT '" + rest + "' is not 7 finite numbers (tx ty tz qw qx qy qz)" + at);
      }
      header.viewpoint = {v[0], v[1], v[2]};
    } else {  // DATA
      const std::string_view mode = words.size() == 2 ? words[1] : "";
      if (mode != "ascii" && mode != "binary" && mode != "binary_compressed") {
        CannotRead(path, "DATA '" + rest + "' is not ascii, binary or binary_compressed" + at);
      }
      header.data = mode == "ascii"    ? PcdData::kAscii
                    : mode == "binary" ? PcdData::kBinary
                                       : PcdData::kCompressed;
      data = true;
    }
  }
  header.body = pos;
  header.lines = number;

  // The fields.
  const auto line_of = [&](const std::string& key) {
    return " (header line " + std::to_string(seen.at(key)) + ")";
  };
  if (!seen.contains("FIELDS")) CannotRead(path, "the header has no FIELDS line");
  for (const char* key : {"SIZE", "TYPE"}) {
    if (!seen.contains(key)) CannotRead(path, "the header has no " + std::string(key) + " line");
  }
  if (!seen.contains("COUNT")) counts.assign(fields.size(), 1);
  const std::pair<const char*, std::size_t> entries_of[] = {
      {"SIZE", sizes.size()}, {"TYPE", types.size()}, {"COUNT", counts.size()}};
  for (const auto& [key, entries] : entries_of) {
    if (entries != fields.size()) {
      CannotRead(path, "FIELDS names " + std::to_string(fields.size()) + " fields, but " +
                           std::string(key) + " gives " + std::to_string(entries) + line_of(key));
    }
  }
  std::optional<std::size_t> xyz[3];
  for (std::size_t i = 0; i < fields.size(); ++i) {
    PcdField& field = header.fields.emplace_back();
    field.name = std::string(fields[i]);
    field.size = sizes[i], field.type = types[i], field.count = counts[i];
    field.offset = header.point_bytes;
    header.point_bytes += field.bytes();
    header.values += field.count;
    const std::string name = "field '" + scene::Printable(field.name, 40) + "'";
    if (field.type == 'F' && field.size != 4 && field.size != 8) {
      CannotRead(path, name + " is TYPE F of SIZE " + std::to_string(field.size) +
                           ": a float has 4 or 8 bytes" + line_of("TYPE"));
    }
    const int axis = field.name == "x" ? 0 : field.name == "y" ? 1 : field.name == "z" ? 2 : -1;
    if (axis >= 0) {
      if (xyz[axis]) CannotRead(path, name + " is named twice in FIELDS" + line_of("FIELDS"));
      if (field.count != 1) {
        CannotRead(path, name + " has COUNT " + std::to_string(field.count) +
                             ": x, y and z take one value each" + line_of("COUNT"));
      }
      xyz[axis] = i;
    } else if ((field.name == "rgb" || field.name == "rgba") && !header.color) {
      if (field.size != 4 || field.count != 1) {
        CannotRead(path, name + " has SIZE " + std::to_string(field.size) + " and COUNT " +
                             std::to_string(field.count) +
                             ": a colour is one value of 4 bytes (0x00RRGGBB)" + line_of("SIZE"));
      }
      header.color = i;
    }
  }
  if (header.point_bytes > kMaxPointBytes) {
    CannotRead(path, "a point of its fields has " + std::to_string(header.point_bytes) +
                         " bytes, more than the 1 MiB a point may have" + line_of("SIZE"));
  }
  if (!xyz[0] || !xyz[1] || !xyz[2]) {
    throw InputError("cloud", "'" + path + "' has no x, y, z fields");
  }
  header.xyz = {*xyz[0], *xyz[1], *xyz[2]};

  // The points: POINTS, or WIDTH × HEIGHT, and both the same when both are given.
  if (width) {
    const std::uint64_t product = *width * height.value_or(1);
    const std::string grid = "WIDTH " + std::to_string(*width) + " × HEIGHT " +
                             std::to_string(height.value_or(1)) + " is " + std::to_string(product) +
                             " points";
    if (points && product != *points) {
      CannotRead(path, grid + ", but POINTS is " + std::to_string(*points) + line_of("POINTS"));
    }
    if (product > kMaxPoints) CannotRead(path, grid + ", more than 2^32 − 1" + line_of("WIDTH"));
    header.points = product;
  } else if (points) {
    header.points = *points;
  } else {
    CannotRead(path, "the header has neither WIDTH nor POINTS");
  }
  // A compressed body expands at most 88 times (3 bytes of LZF make at most 264).
  const std::uint64_t file_bytes = bytes.size();
  if (header.points * header.point_bytes > 100 * file_bytes + (1u << 16)) {
    CannotRead(path, "the header counts " + std::to_string(header.points) + " points of " +
                         std::to_string(header.point_bytes) + " bytes, more than a file of " +
                         std::to_string(file_bytes) + " bytes can hold");
  }
  return header;
}

// A double as a float: past a float's range, infinite (a conversion would be undefined).
float NarrowToFloat(double value) {
  if (std::isfinite(value) && std::abs(value) > std::numeric_limits<float>::max()) {
    return value > 0 ? std::numeric_limits<float>::infinity()
                     : -std::numeric_limits<float>::infinity();
  }
  return static_cast<float>(value);
}

// A float of the value at `p` (little endian) of a field.
float PcdValue(const unsigned char* p, const PcdField& field) {
  std::uint64_t bits = 0;
  for (std::uint64_t k = 0; k < field.size; ++k) bits |= std::uint64_t{p[k]} << (8 * k);
  if (field.type == 'U') return static_cast<float>(bits);
  if (field.type == 'I') {
    const unsigned shift = static_cast<unsigned>(64 - 8 * field.size);
    return static_cast<float>(static_cast<std::int64_t>(bits << shift) >> shift);
  }
  if (field.size == 4) return std::bit_cast<float>(static_cast<std::uint32_t>(bits));
  return NarrowToFloat(std::bit_cast<double>(bits));
}

// The cloud of a binary body's bytes: point after point, each its fields in order (`field_major`
// false), or, as a compressed body expands, each field's values of every point, field after
// field. `data` holds at least points × point_bytes bytes.
PointCloud DecodePcdPoints(std::string_view data, const PcdHeader& header, bool field_major) {
  PointCloud out;
  out.sensor_origin = header.viewpoint;
  const auto n = static_cast<Eigen::Index>(header.points);
  out.points.resize(3, n);
  if (header.color) out.colors.resize(3, n);
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  // Where field `f`'s value of point `i` starts.
  auto at = [&](std::size_t f, Eigen::Index i) {
    const PcdField& field = header.fields[f];
    const auto index = static_cast<std::uint64_t>(i);
    return bytes + (field_major ? header.points * field.offset + index * field.bytes()
                                : index * header.point_bytes + field.offset);
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      const std::size_t f = header.xyz[static_cast<std::size_t>(axis)];
      out.points(axis, i) = PcdValue(at(f, i), header.fields[f]);
    }
    if (header.color) {
      const unsigned char* p = at(*header.color, i);  // 0x00RRGGBB, little endian
      out.colors.col(i) << p[2], p[1], p[0];
    }
  }
  return out;
}

// LZF-decompresses `in` (liblzf's format, which PCL's compressed bodies hold) into `out`, which
// it must fill exactly: what is wrong, or nothing. Control byte c: below 32, a literal run of
// c + 1 bytes follows; else a back-reference of (c >> 5) + 2 bytes (c >> 5 of 7 adds the next
// byte), ((c & 31) << 8) + the next byte + 1 bytes back from the end of the output.
std::optional<std::string> LzfDecompress(std::string_view in, std::string& out) {
  std::size_t ip = 0, op = 0;
  const std::size_t out_size = out.size();
  auto byte = [&](std::size_t i) { return static_cast<unsigned char>(in[i]); };
  const auto past_end = [&](std::size_t at) {
    return "the compressed data ends inside the instruction at its byte " + std::to_string(at);
  };
  const auto too_long = [&](std::size_t at) {
    return "the instruction at compressed byte " + std::to_string(at) +
           " expands past the stated " + std::to_string(out_size) + " bytes";
  };
  while (ip < in.size()) {
    const std::size_t at = ip;
    const unsigned control = byte(ip++);
    if (control < 32) {
      const std::size_t run = control + 1;
      if (run > in.size() - ip) return past_end(at);
      if (run > out_size - op) return too_long(at);
      std::copy_n(in.data() + ip, run, out.data() + op);
      ip += run, op += run;
      continue;
    }
    std::size_t length = control >> 5;
    if (length == 7) {
      if (ip >= in.size()) return past_end(at);
      length += byte(ip++);
    }
    if (ip >= in.size()) return past_end(at);
    const std::size_t back = ((control & 0x1fu) << 8) + byte(ip++) + 1;
    length += 2;
    if (back > op) {
      return "the back-reference at compressed byte " + std::to_string(at) + " points " +
             std::to_string(back) + " bytes back from output byte " + std::to_string(op) +
             ", before the start";
    }
    if (length > out_size - op) return too_long(at);
    for (std::size_t k = 0; k < length; ++k, ++op) out[op] = out[op - back];  // may overlap
  }
  if (op != out_size) {
    return "the compressed data expands to " + std::to_string(op) + " bytes, not the stated " +
           std::to_string(out_size);
  }
  return std::nullopt;
}

std::uint32_t LittleEndian32(std::string_view bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    value |= std::uint32_t{static_cast<unsigned char>(bytes[at + k])} << (8 * k);
  }
  return value;
}

// An ASCII body: one point a line, its values separated by spaces or tabs, in field order
// (COUNT values a field); blank lines are skipped. Every value is read strictly in its field's
// type and range ("nan" and "inf" are floats); an rgb value is its 32 bits, written as an
// integer (as PCL writes it) or as the float of those bits (as older files do).
PointCloud ReadPcdAscii(std::string_view body, const PcdHeader& header, const std::string& path) {
  // Each value takes at least a character and a separator (the last line may lack its newline).
  if (2 * header.values * header.points > body.size() + 1) {
    CannotRead(path, "the header counts " + std::to_string(header.points) + " points of " +
                         std::to_string(header.values) + " values, more than an ASCII body of " +
                         std::to_string(body.size()) + " bytes can hold");
  }
  PointCloud out;
  out.sensor_origin = header.viewpoint;
  const auto n = static_cast<Eigen::Index>(header.points);
  out.points.resize(3, n);
  if (header.color) out.colors.resize(3, n);
  std::size_t pos = 0;
  int number = header.lines;
  Eigen::Index point = 0;
  std::vector<std::string_view> words;
  while (pos < body.size()) {
    const std::size_t eol = std::min(body.find('\n', pos), body.size());
    SplitWords(body.substr(pos, eol - pos), words);
    pos = eol + 1;
    ++number;
    if (words.empty()) continue;
    const std::string line = "line " + std::to_string(number);
    if (point == n) {
      CannotRead(path, line + ": more points than the header's " + std::to_string(header.points));
    }
    if (words.size() != header.values) {
      CannotRead(path, line + " has " + std::to_string(words.size()) + " values, but a point has " +
                           std::to_string(header.values) + " (point " + std::to_string(point + 1) +
                           " of " + std::to_string(header.points) + ")");
    }
    std::size_t w = 0;
    for (std::size_t f = 0; f < header.fields.size(); ++f) {
      const PcdField& field = header.fields[f];
      for (std::uint64_t c = 0; c < field.count; ++c, ++w) {
        const std::string_view word = words[w];
        const char* const first = word.data();
        const char* const last = first + word.size();
        auto bad = [&](const std::string& what) {
          CannotRead(path, line + ": '" + scene::Printable(word, 40) + "' of field '" +
                               scene::Printable(field.name, 40) + "' is not " + what);
        };
        if (header.color && f == *header.color) {
          const bool integer =
              std::all_of(word.begin() + (word.starts_with('-') ? 1 : 0), word.end(),
                          [](char ch) { return ch >= '0' && ch <= '9'; });
          std::uint32_t bits = 0;
          if (integer) {
            std::int64_t value = 0;
            const auto [ptr, ec] = std::from_chars(first, last, value);
            if (ec != std::errc() || ptr != last || value < -(std::int64_t{1} << 31) ||
                value > std::int64_t{std::numeric_limits<std::uint32_t>::max()}) {
              bad("a colour: 32 bits as an integer or a float");
            }
            bits = static_cast<std::uint32_t>(value);
          } else {
            float value = 0.0f;
            const auto [ptr, ec] = std::from_chars(first, last, value);
            if (ec != std::errc() || ptr != last) bad("a colour: 32 bits as an integer or a float");
            bits = std::bit_cast<std::uint32_t>(value);
          }
          out.colors.col(point) << static_cast<std::uint8_t>(bits >> 16),
              static_cast<std::uint8_t>(bits >> 8), static_cast<std::uint8_t>(bits);
          continue;
        }
        float value = 0.0f;
        if (field.type == 'F') {
          double d = 0.0;
          const auto [ptr, ec] = std::from_chars(first, last, d);
          if (ec != std::errc() || ptr != last) bad("a number");
          value = NarrowToFloat(d);
          float f = 0.0f;  // rounded once from the text, not twice through the double
          if (field.size == 4 && std::isfinite(value) &&
              std::from_chars(first, last, f).ec == std::errc()) {
            value = f;
          }
        } else {
          const unsigned bits = static_cast<unsigned>(8 * field.size);
          bool good = false;
          if (field.type == 'U') {
            std::uint64_t u = 0;
            const auto [ptr, ec] = std::from_chars(first, last, u);
            good =
                ec == std::errc() && ptr == last && (bits == 64 || u < (std::uint64_t{1} << bits));
            value = static_cast<float>(u);
          } else {
            std::int64_t i = 0;
            const auto [ptr, ec] = std::from_chars(first, last, i);
            good = ec == std::errc() && ptr == last &&
                   (bits == 64 ||
                    (i >= -(std::int64_t{1} << (bits - 1)) && i < (std::int64_t{1} << (bits - 1))));
            value = static_cast<float>(i);
          }
          if (!good) {
            bad(std::string("a whole number of ") +
                (field.type == 'U' ? "an unsigned" : "a signed") + " " + std::to_string(bits) +
                "-bit field");
          }
        }
        for (int axis = 0; axis < 3; ++axis) {
          if (f == header.xyz[static_cast<std::size_t>(axis)]) out.points(axis, point) = value;
        }
      }
    }
    ++point;
  }
  if (point < n) {
    CannotRead(path, "the ASCII body ends at line " + std::to_string(number) + " after " +
                         std::to_string(point) + " of " + std::to_string(header.points) +
                         " points");
  }
  return out;
}

PointCloud ReadPcdCloud(const std::string& path) {
  const std::string file = CloudFileBytes(path);
  const std::string_view bytes = file;
  const PcdHeader header = ParsePcdHeader(bytes, path);
  const std::string_view body = bytes.substr(header.body);
  const std::uint64_t need = header.points * header.point_bytes;
  const std::string counts = "the header counts " + std::to_string(header.points) + " points of " +
                             std::to_string(header.point_bytes) + " bytes (" +
                             std::to_string(need) + " bytes)";
  switch (header.data) {
    case PcdData::kAscii:
      return ReadPcdAscii(body, header, path);
    case PcdData::kBinary:
      if (body.size() < need) {
        CannotRead(path, counts + ", but the binary body holds " + std::to_string(body.size()));
      }
      return DecodePcdPoints(body, header, false);
    case PcdData::kCompressed:
      break;
  }
  // binary_compressed: the compressed and the uncompressed size (uint32, little endian), then
  // the compressed bytes.
  if (body.size() < 8) {
    CannotRead(path, "the binary_compressed body has " + std::to_string(body.size()) +
                         " bytes, fewer than the 8 of its two sizes");
  }
  const std::uint64_t compressed = LittleEndian32(body, 0);
  const std::uint64_t uncompressed = LittleEndian32(body, 4);
  if (compressed > body.size() - 8) {
    CannotRead(path, "the compressed body is cut short: it says " + std::to_string(compressed) +
                         " compressed bytes, but " + std::to_string(body.size() - 8) + " follow");
  }
  if (uncompressed != need) {
    CannotRead(path,
               counts + ", but the compressed body expands to " + std::to_string(uncompressed));
  }
  if (uncompressed > 88 * compressed || uncompressed > kMaxCloudBytes) {
    CannotRead(path, "the compressed body's " + std::to_string(compressed) +
                         " bytes cannot expand to " + std::to_string(uncompressed) +
                         " (LZF expands at most 88 times, to at most 1 GiB)");
  }
  std::string data(static_cast<std::size_t>(uncompressed), '\0');
  if (const auto problem = LzfDecompress(body.substr(8, compressed), data)) {
    CannotRead(path, "the compressed body is corrupt: " + *problem);
  }
  return DecodePcdPoints(data, header, true);
}

// A PLY cloud, read by placewise's own PLY reader (scene::ParsePlyPoints), not PCL's: PCL's
// trusted its header ("element vertex -2", found by the fuzzer, made it allocate about 48 GB),
// and its header parser reads memory it never wrote on some fuzzed files (valgrind). Ours checks
// every count against the bytes that follow before it allocates, and every value.
PointCloud ReadPlyCloud(const std::string& path) {
  const std::string bytes = CloudFileBytes(path);
  scene::PlyPoints ply;
  try {
    ply = scene::ParsePlyPoints(bytes, path);
  } catch (const InputError& e) {
    // ("mesh 'C.ply': the PLY header …": the reader's words, said of a cloud.)
    std::string why = e.message();
    const std::string own = "mesh '" + path + "': ";
    if (why.rfind(own, 0) == 0) why = why.substr(own.size());
    throw InputError("cloud", "cannot read a point cloud from '" + path + "': " + why);
  }
  PointCloud out;
  out.sensor_origin = ply.viewpoint.cast<double>();
  const auto n = static_cast<Eigen::Index>(ply.vertices.size());
  out.points.resize(3, n);
  for (Eigen::Index i = 0; i < n; ++i) out.points.col(i) = ply.vertices[static_cast<std::size_t>(i)];
  if (!ply.colors.empty()) {
    out.colors.resize(3, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      out.colors.col(i) = ply.colors[static_cast<std::size_t>(i)].cast<std::uint8_t>();
    }
  }
  return out;
}

// The smallest-area rectangle around a convex polygon: one of its sides lies on a hull edge.
struct Rectangle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();   // along the longer side
  Eigen::Vector2d extent = Eigen::Vector2d::Zero();  // longer side first
};

Rectangle MinAreaRectangle(const scene::Polygon2& hull) {
  Rectangle best;
  double best_area = std::numeric_limits<double>::infinity();
  const std::size_t n = hull.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % n] - hull[i];
    if (edge.norm() < 1e-12) continue;
    const Eigen::Vector2d u = edge.normalized();
    const Eigen::Vector2d v(-u.y(), u.x());
    double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
    for (const Eigen::Vector2d& p : hull) {
      u0 = std::min(u0, p.dot(u)), u1 = std::max(u1, p.dot(u));
      v0 = std::min(v0, p.dot(v)), v1 = std::max(v1, p.dot(v));
    }
    const double area = (u1 - u0) * (v1 - v0);
    if (area >= best_area) continue;
    best_area = area;
    best.center = 0.5 * (u0 + u1) * u + 0.5 * (v0 + v1) * v;
    if (u1 - u0 >= v1 - v0) {
      best.axis = u, best.extent = {u1 - u0, v1 - v0};
    } else {
      best.axis = v, best.extent = {v1 - v0, u1 - u0};
    }
  }
  if (n == 1) best.center = hull.front();
  return best;
}

double WrapHalfTurn(double angle) {
  while (angle > 0.5 * std::numbers::pi) angle -= std::numbers::pi;
  while (angle <= -0.5 * std::numbers::pi) angle += std::numbers::pi;
  return angle;
}

// Signed distance (approximate off the surface for elliptic shapes) from a point in the object
// frame to the primitive's surface.
double SurfaceDistance(scene::ShapeKind kind, const Eigen::Vector3d& size,
                       const Eigen::Vector3d& p) {
  const double h = 0.5 * size.z();
  switch (kind) {
    case scene::ShapeKind::kBox: {
      const Eigen::Vector3d q = (p - Eigen::Vector3d(0, 0, h)).cwiseAbs() - 0.5 * size;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case scene::ShapeKind::kCylinder: {
      const double rx = 0.5 * size.x(), ry = 0.5 * size.y();
      const double k0 = std::hypot(p.x() / rx, p.y() / ry);
      const double k1 = std::hypot(p.x() / (rx * rx), p.y() / (ry * ry));
      const double radial = k1 > 1e-12 ? k0 * (k0 - 1.0) / k1 : -std::min(rx, ry);
      const Eigen::Vector2d q(radial, std::abs(p.z() - h) - h);
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case scene::ShapeKind::kEllipsoid: {
      const Eigen::Vector3d r = 0.5 * size;
      const Eigen::Vector3d c = p - Eigen::Vector3d(0, 0, r.z());
      const double k0 = c.cwiseQuotient(r).norm();
      const double k1 = c.cwiseQuotient(r.cwiseProduct(r)).norm();
      return k1 > 1e-12 ? k0 * (k0 - 1.0) / k1 : -r.minCoeff();
    }
    case scene::ShapeKind::kMesh:
      break;
  }
  return 0.0;
}

// Fits the pose (x, y, yaw) of a primitive standing on the table to surface points (table frame)
// by Gauss–Newton with Huber weights; `fit_yaw` false keeps yaw (a round footprint).
Eigen::Vector3d FitPose(const scene::Shape& shape, const std::vector<Eigen::Vector3d>& points,
                        Eigen::Vector3d pose, bool fit_yaw) {
  constexpr double kHuber = 0.004;
  const int n = static_cast<int>(points.size());
  auto residuals = [&](const Eigen::Vector3d& x, Eigen::VectorXd& r) {
    const double c = std::cos(x.z()), s = std::sin(x.z());
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d d = points[i] - Eigen::Vector3d(x.x(), x.y(), 0.0);
      const Eigen::Vector3d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
      r[i] = SurfaceDistance(shape.kind, shape.size, local);
    }
  };
  auto cost = [&](const Eigen::VectorXd& r) {
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
      const double a = std::abs(r[i]);
      total += a < kHuber ? 0.5 * a * a : kHuber * (a - 0.5 * kHuber);
    }
    return total;
  };
  const int dims = fit_yaw ? 3 : 2;
  Eigen::VectorXd r(n), r_step(n);
  Eigen::MatrixXd jacobian(n, dims);
  residuals(pose, r);
  double current = cost(r);
  double lambda = 1e-3;
  for (int iteration = 0; iteration < 30; ++iteration) {
    for (int k = 0; k < dims; ++k) {
      const double step = k < 2 ? 1e-5 : 1e-4;
      Eigen::Vector3d plus = pose, minus = pose;
      plus[k] += step, minus[k] -= step;
      Eigen::VectorXd rp(n), rm(n);
      residuals(plus, rp);
      residuals(minus, rm);
      jacobian.col(k) = (rp - rm) / (2.0 * step);
    }
    Eigen::VectorXd w(n);
    for (int i = 0; i < n; ++i) {
      const double a = std::abs(r[i]);
      w[i] = a < kHuber ? 1.0 : kHuber / a;
    }
    const Eigen::MatrixXd jtw = jacobian.transpose() * w.asDiagonal();
    Eigen::MatrixXd normal = jtw * jacobian;
    const Eigen::VectorXd gradient = jtw * r;
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() += lambda * (normal.diagonal().array() + 1e-9).matrix();
      const Eigen::VectorXd delta = damped.ldlt().solve(-gradient);
      Eigen::Vector3d candidate = pose;
      candidate.head(dims) += delta;
      residuals(candidate, r_step);
      const double next = cost(r_step);
      if (next < current) {
        improved = true;
        const double gain = current - next;
        pose = candidate, r = r_step, current = next;
        lambda = std::max(lambda * 0.3, 1e-9);
        if (gain < 1e-12 * (1.0 + current) || delta.norm() < 1e-7) return pose;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  return pose;
}

// The catalog colour `rgb` comes closest to, under a brightness change (shading, exposure).
double ColorDistance(const Eigen::Vector3d& measured, const Eigen::Vector3d& reference) {
  const double denom = reference.squaredNorm();
  const double s = std::clamp(denom > 0.0 ? measured.dot(reference) / denom : 1.0, 0.8, 1.05);
  return (measured - s * reference).norm();
}

struct Measured {
  Eigen::Vector2d extent;  // long, short
  double height = 0.0;
  double fill = 1.0;  // hull area / rectangle area: 1 for boxes, π/4 for round footprints
  std::optional<Eigen::Vector3d> rgb;
};

// How well a class explains a cluster, in (0, 1]: a Gaussian of the root-mean-square of the
// normalised errors in size, height, roundness and colour. A camera sees only part of an object
// (its near side, or over a neighbour), so smaller than the model is more likely than larger.
double ClassScore(const Measured& m, const scene::CatalogEntry& entry,
                  const scene::Catalog& catalog) {
  const Eigen::Vector3d& size = entry.shape.size;
  const double long_side = std::max(size.x(), size.y());
  const double short_side = std::min(size.x(), size.y());
  auto z = [](double measured, double model, double sigma_small, double sigma_large) {
    const double e = measured - model;
    return e / (e < 0.0 ? sigma_small : sigma_large);
  };
  double sum = 0.0;
  int terms = 0;
  auto add = [&](double value, double weight) {
    sum += weight * value * value;
    terms += static_cast<int>(weight);
  };
  add(z(m.extent.x(), long_side, 0.006 + 0.15 * long_side, 0.006 + 0.05 * long_side), 1);
  add(z(m.extent.y(), short_side, 0.006 + 0.15 * short_side, 0.006 + 0.05 * short_side), 1);
  add(z(m.height, size.z(), 0.005 + 0.1 * size.z(), 0.005 + 0.04 * size.z()), 1);
  const double fill = entry.shape.kind == scene::ShapeKind::kBox ? 1.0 : std::numbers::pi / 4.0;
  add((m.fill - fill) / 0.08, 1);
  if (m.rgb) {
    const Eigen::Vector3d reference = catalog.ColorRgb(entry.color).cast<double>();
    add(ColorDistance(*m.rgb, reference) / 20.0, 2);
  }
  return std::exp(-0.5 * sum / terms);
}

std::string NearestColorName(const Eigen::Vector3d& rgb, const scene::Catalog& catalog) {
  std::string best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const std::string& name : catalog.color_names()) {
    const double d = ColorDistance(rgb, catalog.ColorRgb(name).cast<double>());
    if (d < best_distance) best_distance = d, best = name;
  }
  return best;
}

std::string UniqueId(const std::string& base, std::map<std::string, int>& used) {
  const int n = ++used[base];
  return n == 1 ? base : base + "_" + std::to_string(n);
}

Cloud FiniteCloud(const PointCloud& in, int& dropped) {
  Cloud out;
  out.reserve(in.size());
  const bool colors = in.has_colors();
  for (Eigen::Index i = 0; i < in.points.cols(); ++i) {
    const Eigen::Vector3f p = in.points.col(i);
    if (!p.allFinite()) continue;
    Point q;
    q.x = p.x(), q.y = p.y(), q.z = p.z();
    if (colors) {
      q.r = in.colors(0, i), q.g = in.colors(1, i), q.b = in.colors(2, i);
    } else {
      q.r = q.g = q.b = 0;
    }
    out.push_back(q);
  }
  dropped = static_cast<int>(in.size() - out.size());
  return out;
}

// Points of one cluster in the table frame.
struct Fragment {
  std::vector<Eigen::Vector3d> points;
  std::vector<scene::Point2> flat;
  std::vector<Eigen::Vector3d> colors;
  Eigen::Vector3d color_sum = Eigen::Vector3d::Zero();
  scene::Polygon2 hull;

  void Add(const Point& p) { Add(Eigen::Vector3d(p.x, p.y, p.z), Eigen::Vector3d(p.r, p.g, p.b)); }
  void Add(const Eigen::Vector3d& p, const Eigen::Vector3d& rgb) {
    points.push_back(p);
    flat.emplace_back(p.x(), p.y());
    colors.push_back(rgb);
    color_sum += rgb;
  }
  // Least distance from `others` to this footprint (≤ 0 inside).
  double Distance(const std::vector<scene::Point2>& others) const {
    double best = std::numeric_limits<double>::infinity();
    for (const scene::Point2& p : others)
      best = std::min(best, scene::PointSignedDistance(hull, p));
    return best;
  }
  void Absorb(Fragment& other) {
    points.insert(points.end(), other.points.begin(), other.points.end());
    flat.insert(flat.end(), other.flat.begin(), other.flat.end());
    colors.insert(colors.end(), other.colors.begin(), other.colors.end());
    color_sum += other.color_sum;
    hull = scene::ConvexHull2(flat);
    other = Fragment();
  }
};

std::vector<pcl::PointIndices> EuclideanClusters(const Cloud::Ptr& cloud,
                                                 const CloudOptions& options, int min_points) {
  std::vector<pcl::PointIndices> clusters;
  if (cloud->empty()) return clusters;
  pcl::search::KdTree<Point>::Ptr tree(new pcl::search::KdTree<Point>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<Point> extraction;
  extraction.setClusterTolerance(options.cluster_tolerance);
  extraction.setMinClusterSize(min_points);
  extraction.setMaxClusterSize(options.max_cluster_points);
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  extraction.extract(clusters);
  return clusters;
}

// A support with objects standing on its flat top.
struct Stack {
  Fragment support;
  double top = 0.0;
  std::vector<Fragment> above;
};

// Splits a fragment standing at `base` at the lowest flat top — a horizontal layer of points
// within plane_distance of one height — with points more than min_height above it that stand
// over it and are smaller than it. Those points, clustered, are the objects on the support.
std::optional<Stack> SplitAtFlatTop(const Fragment& fragment, double base,
                                    const CloudOptions& options) {
  constexpr double kBin = 0.002;
  double high = base;
  for (const Eigen::Vector3d& p : fragment.points) high = std::max(high, p.z());
  const int bins = static_cast<int>((high - base) / kBin) + 1;
  if (bins < 4) return std::nullopt;
  std::vector<int> histogram(static_cast<std::size_t>(bins), 0);
  for (const Eigen::Vector3d& p : fragment.points) {
    ++histogram[static_cast<std::size_t>(
        std::clamp(static_cast<int>((p.z() - base) / kBin), 0, bins - 1))];
  }
  const int half_band = std::max(1, static_cast<int>(0.5 * options.plane_distance / kBin));
  auto count = [&](int from, int to) {
    int sum = 0;
    for (int b = std::max(0, from); b <= std::min(bins - 1, to); ++b) {
      sum += histogram[static_cast<std::size_t>(b)];
    }
    return sum;
  };
  const int band = 2 * half_band + 1;
  for (int bin = 0; bin < bins; ++bin) {
    const double height = base + (bin + 0.5) * kBin;
    if (height < base + 0.01) continue;
    // A flat top is a spike in the heights: many points in one band, three times as many as in
    // the band beneath. Curved tops (fruit) rise smoothly.
    const int layer = count(bin - half_band, bin + half_band);
    if (layer < 30 || layer < 3 * count(bin - half_band - band, bin - half_band - 1)) continue;
    // The layer's peak, not its shoulder.
    if (bin + 1 < bins &&
        histogram[static_cast<std::size_t>(bin + 1)] > histogram[static_cast<std::size_t>(bin)]) {
      continue;
    }
    const double cut = height + options.min_height;
    std::vector<scene::Point2> layer_points;
    Stack stack;
    stack.top = height;
    Cloud::Ptr upper(new Cloud);
    for (std::size_t i = 0; i < fragment.points.size(); ++i) {
      const Eigen::Vector3d& p = fragment.points[i];
      if (std::abs(p.z() - height) <= half_band * kBin) layer_points.emplace_back(p.x(), p.y());
      if (p.z() <= cut) {
        stack.support.Add(p, fragment.colors[i]);
        continue;
      }
      Point q;
      q.getVector3fMap() = p.cast<float>();
      q.r = static_cast<std::uint8_t>(fragment.colors[i].x());
      q.g = static_cast<std::uint8_t>(fragment.colors[i].y());
      q.b = static_cast<std::uint8_t>(fragment.colors[i].z());
      upper->push_back(q);
    }
    if (static_cast<int>(upper->size()) < options.min_cluster_points) return std::nullopt;
    const scene::Polygon2 layer_hull = scene::ConvexHull2(layer_points);
    if (layer_hull.size() < 3) continue;
    // And a surface, filled with points: not the outline a band across side faces leaves, nor
    // the ring a band across a rounded top leaves.
    const double spacing = options.voxel_leaf > 0.0 ? options.voxel_leaf : 0.005;
    if (static_cast<double>(layer_points.size()) * spacing * spacing <
        0.3 * scene::Area(layer_hull)) {
      continue;
    }
    // What is above must stand over the support — its centre inside what the camera saw of it
    // (the support's far side may hide behind what stands on it) — else it is a taller
    // neighbour's. And be smaller than it: a band across an object's straight sides has the same
    // footprint above as below.
    stack.support.hull = scene::ConvexHull2(stack.support.flat);
    if (stack.support.hull.size() < 3) continue;
    std::vector<scene::Point2> upper_flat;
    for (const Point& q : *upper) upper_flat.emplace_back(q.x, q.y);
    const scene::Polygon2 upper_hull = scene::ConvexHull2(upper_flat);
    if (upper_hull.size() < 3 ||
        scene::PointSignedDistance(stack.support.hull, scene::Centroid(upper_hull)) > 0.0) {
      continue;
    }
    if (scene::Area(upper_hull) > 0.8 * scene::Area(stack.support.hull)) continue;
    // The support reaches at least under what stands on it: its footprint for the classes.
    std::vector<scene::Point2> under = stack.support.flat;
    under.insert(under.end(), upper_flat.begin(), upper_flat.end());
    stack.support.hull = scene::ConvexHull2(under);
    for (const pcl::PointIndices& indices :
         EuclideanClusters(upper, options, options.min_cluster_points)) {
      Fragment& part = stack.above.emplace_back();
      for (const int i : indices.indices) part.Add((*upper)[i]);
      part.hull = scene::ConvexHull2(part.flat);
    }
    if (stack.above.empty()) return std::nullopt;
    return stack;
  }
  return std::nullopt;
}

}  // namespace

void CloudOptions::Validate() const {
  auto positive = [](double value, const char* field) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw InputError(field, "must be finite and > 0, got " + scene::FormatNumber(value));
    }
  };
  if (!std::isfinite(voxel_leaf) || voxel_leaf < 0.0) {
    throw InputError("voxel_leaf",
                     "must be finite and ≥ 0, got " + scene::FormatNumber(voxel_leaf));
  }
  positive(plane_distance, "plane_distance");
  positive(cluster_tolerance, "cluster_tolerance");
  positive(max_height, "max_height");
  if (!std::isfinite(min_height) || min_height < 0.0 || min_height >= max_height) {
    throw InputError("min_height",
                     "must be in [0, max_height), got " + scene::FormatNumber(min_height));
  }
  if (plane_iterations < 1) throw InputError("plane_iterations", "must be ≥ 1");
  if (min_plane_points < 3) throw InputError("min_plane_points", "must be ≥ 3");
  if (min_cluster_points < 1 || max_cluster_points < min_cluster_points) {
    throw InputError("min_cluster_points", "need 1 ≤ min_cluster_points ≤ max_cluster_points");
  }
  if (!std::isfinite(min_score) || min_score < 0.0 || min_score > 1.0) {
    throw InputError("min_score", "must be in [0, 1], got " + scene::FormatNumber(min_score));
  }
  if (cloud_to_table && !cloud_to_table->matrix().allFinite()) {
    throw InputError("cloud_to_table", "must be finite");
  }
  if (!catalog) throw InputError("catalog", "must not be null");
}

CloudScene AnalyseCloud(const PointCloud& input, const CloudOptions& options,
                        const std::string& source) {
  options.Validate();
  const scene::Catalog& catalog = *options.catalog;
  if (input.size() == 0) throw InputError(source, "the cloud has no points");
  if (input.colors.cols() != 0 && !input.has_colors()) {
    throw InputError(source, "has " + std::to_string(input.colors.cols()) + " colours for " +
                                 std::to_string(input.size()) + " points");
  }
  CloudScene result;
  Cloud finite = FiniteCloud(input, result.dropped_points);
  if (finite.empty()) {
    throw InputError(
        source, "every one of its " + std::to_string(input.size()) + " points is NaN or infinite");
  }
  if (result.dropped_points > 0) {
    result.imported.warnings.push_back(
        source + ": dropped " + std::to_string(result.dropped_points) + " of " +
        std::to_string(input.size()) + " points that are NaN or infinite");
  }
  Cloud::Ptr cloud(new Cloud);
  if (options.voxel_leaf > 0.0) {
    pcl::VoxelGrid<Point> grid;
    grid.setInputCloud(finite.makeShared());
    const float leaf = static_cast<float>(options.voxel_leaf);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.filter(*cloud);
  } else {
    *cloud = std::move(finite);
  }

  pcl::SACSegmentation<Point> segmentation;
  segmentation.setOptimizeCoefficients(true);
  segmentation.setModelType(pcl::SACMODEL_PLANE);
  segmentation.setMethodType(pcl::SAC_RANSAC);
  segmentation.setDistanceThreshold(options.plane_distance);
  segmentation.setMaxIterations(options.plane_iterations);
  segmentation.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  if (cloud->size() >= 3) {
    QuietPcl quiet;
    segmentation.segment(inliers, coefficients);
  }
  result.plane_points = static_cast<int>(inliers.indices.size());
  if (result.plane_points < options.min_plane_points || coefficients.values.size() != 4) {
    throw InputError(source, "no table plane found: the largest plane has " +
                                 std::to_string(result.plane_points) + " of " +
                                 std::to_string(cloud->size()) +
                                 " points after the voxel filter, min_plane_points is " +
                                 std::to_string(options.min_plane_points) + " (plane_distance " +
                                 scene::FormatMetres(options.plane_distance) + ")");
  }

  // The table frame.
  Eigen::Isometry3d to_table = Eigen::Isometry3d::Identity();
  Eigen::Vector2d table_size;
  if (options.cloud_to_table) {
    to_table = *options.cloud_to_table;
    Eigen::Vector2d reach = Eigen::Vector2d::Zero();
    for (const int i : inliers.indices) {
      const Eigen::Vector3d p = to_table * (*cloud)[i].getVector3fMap().cast<double>();
      reach = reach.cwiseMax(p.head<2>().cwiseAbs());
    }
    table_size = 2.0 * reach;
  } else {
    Eigen::Vector3d normal(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    double offset = coefficients.values[3];
    const double length = normal.norm();
    normal /= length, offset /= length;
    // Towards the sensor; a sensor origin on the plane (a file without one, a cloud already in a
    // table frame) says nothing, and then the side with more points off the plane is up.
    double side = normal.dot(input.sensor_origin) + offset;
    if (std::abs(side) < options.min_height) {
      side = 0.0;
      for (const Point& p : *cloud) {
        const double d = normal.dot(p.getVector3fMap().cast<double>()) + offset;
        if (std::abs(d) > options.min_height) side += d > 0.0 ? 1.0 : -1.0;
      }
    }
    if (side < 0.0) normal = -normal, offset = -offset;
    const Eigen::Vector3d e1 = normal.unitOrthogonal();
    const Eigen::Vector3d e2 = normal.cross(e1);
    std::vector<scene::Point2> projected;
    projected.reserve(inliers.indices.size());
    for (const int i : inliers.indices) {
      const Eigen::Vector3d p = (*cloud)[i].getVector3fMap().cast<double>();
      projected.emplace_back(p.dot(e1), p.dot(e2));
    }
    const Rectangle table = MinAreaRectangle(scene::ConvexHull2(projected));
    const Eigen::Vector3d origin = -offset * normal + table.center.x() * e1 + table.center.y() * e2;
    Eigen::Vector3d x_axis = table.axis.x() * e1 + table.axis.y() * e2;
    if ((input.sensor_origin - origin).dot(x_axis) > 0.0) x_axis = -x_axis;
    Eigen::Matrix3d table_to_cloud;
    table_to_cloud.col(0) = x_axis;
    table_to_cloud.col(1) = normal.cross(x_axis);
    table_to_cloud.col(2) = normal;
    to_table.linear() = table_to_cloud.transpose();
    to_table.translation() = -(table_to_cloud.transpose() * origin);
    table_size = table.extent;
  }
  result.cloud_to_table = to_table;
  scene::Scene& scene = result.imported.scene;
  scene.table.size = table_size;

  // Points above the table, over it.
  Cloud::Ptr above(new Cloud);
  const Eigen::Affine3f to_table_f = to_table.cast<float>();
  const Eigen::Vector2d half = 0.5 * table_size + Eigen::Vector2d::Constant(0.02);
  for (const Point& p : *cloud) {
    Point q = p;
    q.getVector3fMap() = to_table_f * p.getVector3fMap();
    if (q.z > options.min_height && q.z < options.max_height && std::abs(q.x) <= half.x() &&
        std::abs(q.y) <= half.y()) {
      above->push_back(q);
    }
  }
  const std::vector<pcl::PointIndices> clusters = EuclideanClusters(above, options, 1);

  // Surfaces seen at a grazing angle come out as sparse strips that Euclidean clustering splits
  // off their object: a cluster whose points lie within the tolerance of a larger cluster's
  // footprint joins it. Fragments are kept until then, and only whole clusters must be large.
  std::vector<Fragment> fragments;
  for (const pcl::PointIndices& indices : clusters) {
    Fragment fragment;
    for (const int i : indices.indices) fragment.Add((*above)[i]);
    fragment.hull = scene::ConvexHull2(fragment.flat);
    fragments.push_back(std::move(fragment));
  }
  std::sort(fragments.begin(), fragments.end(),
            [](const Fragment& a, const Fragment& b) { return a.points.size() > b.points.size(); });
  for (std::size_t j = 1; j < fragments.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      if (fragments[i].points.empty() || fragments[i].hull.size() < 3) continue;
      if (fragments[i].Distance(fragments[j].flat) > options.cluster_tolerance) continue;
      fragments[i].Absorb(fragments[j]);
      break;
    }
  }

  std::map<std::string, int> used_ids;
  int unknown = 0;
  // One object from a fragment standing at height `base` (the table, or a support's top).
  auto make_object = [&](const Fragment& fragment, double base) {
    const std::vector<Eigen::Vector3d>& points = fragment.points;
    const Rectangle rectangle = MinAreaRectangle(fragment.hull);
    Measured measured;
    measured.extent = rectangle.extent;
    for (const Eigen::Vector3d& p : points) measured.height = std::max(measured.height, p.z());
    measured.height -= base;
    measured.fill = scene::Area(fragment.hull) / std::max(1e-12, rectangle.extent.prod());
    if (input.has_colors()) {
      measured.rgb = fragment.color_sum / static_cast<double>(points.size());
    }
    const scene::CatalogEntry* best = nullptr;
    double best_score = -1.0;
    for (const scene::CatalogEntry& entry : catalog.entries()) {
      const double score = ClassScore(measured, entry, catalog);
      if (score > best_score) best_score = score, best = &entry;
    }
    ClusterReport report;
    report.points = static_cast<int>(points.size());
    report.extent = measured.extent;
    report.height = measured.height;
    if (measured.rgb) report.rgb = measured.rgb->array().round().cast<int>().matrix();
    report.best_class = best ? best->class_id : "";
    report.score = best_score;
    const double axis_angle = std::atan2(rectangle.axis.y(), rectangle.axis.x());

    scene::Object object;
    if (best && best_score >= options.min_score) {
      object = scene::MakeObject(UniqueId(best->class_id, used_ids), best->class_id, catalog);
      const Eigen::Vector3d& size = object.shape.size;
      const double yaw =
          WrapHalfTurn(size.x() >= size.y() ? axis_angle : axis_angle - 0.5 * std::numbers::pi);
      Eigen::Vector3d pose(rectangle.center.x(), rectangle.center.y(), yaw);
      if (options.refine_pose && object.shape.kind != scene::ShapeKind::kMesh) {
        // A subsample keeps the fit fast on large objects; every point still shapes the hull.
        std::vector<Eigen::Vector3d> sample;
        const std::size_t stride = std::max<std::size_t>(1, points.size() / 800);
        for (std::size_t i = 0; i < points.size(); i += stride) {
          sample.push_back(points[i] - Eigen::Vector3d(0, 0, base));
        }
        const bool round = std::abs(size.x() - size.y()) < 0.005;
        const Eigen::Vector3d fitted = FitPose(object.shape, sample, pose, !round);
        // A fit that wanders off the cluster found a wrong minimum: keep the rectangle's pose.
        if ((fitted.head<2>() - pose.head<2>()).norm() < 0.05) pose = fitted;
      }
      object.position = Eigen::Vector3d(pose.x(), pose.y(), base);
      object.yaw = WrapHalfTurn(pose.z());
    } else {
      const std::string id = "unknown_" + std::to_string(++unknown);
      const bool round = measured.fill < 0.5 * (1.0 + std::numbers::pi / 4.0);
      const scene::Shape shape =
          round ? scene::Shape::Cylinder(0.25 * (measured.extent.x() + measured.extent.y()),
                                         measured.height)
                : scene::Shape::Box(measured.extent.x(), measured.extent.y(), measured.height);
      object = scene::MakeCustomObject(id, shape);
      object.position = Eigen::Vector3d(rectangle.center.x(), rectangle.center.y(), base);
      object.yaw = axis_angle;
      if (measured.rgb) object.color = NearestColorName(*measured.rgb, catalog);
      result.imported.warnings.push_back(
          id + ": no catalog class fits the cluster of " + std::to_string(report.points) +
          " points (" + scene::FormatMetres(measured.extent.x()) + " × " +
          scene::FormatMetres(measured.extent.y()) + ", " + scene::FormatMetres(measured.height) +
          " high; best " + report.best_class + ", score " + scene::FormatNumber(best_score) +
          "): kept as a custom " + (round ? "cylinder" : "box"));
    }
    report.id = object.id;
    report.class_id = object.class_id;
    result.clusters.push_back(report);
    scene.objects.push_back(std::move(object));
    return scene.objects.back().top();
  };
  // A cluster may be a support with objects on its flat top: split it there, the support first,
  // then what stands on it at the support's top height (the scene's rule for resting objects).
  std::function<void(const Fragment&, double, int)> add = [&](const Fragment& fragment, double base,
                                                              int depth) {
    if (static_cast<int>(fragment.points.size()) < options.min_cluster_points) return;
    if (fragment.hull.size() < 3) return;
    std::optional<Stack> stack;
    if (depth < 3) stack = SplitAtFlatTop(fragment, base, options);
    if (!stack) {
      make_object(fragment, base);
      return;
    }
    const double top = make_object(stack->support, base);
    // The support's model top, when it agrees with the measured one, so that the objects on it
    // rest on it exactly.
    const double rest = std::abs(top - stack->top) < 0.01 ? top : stack->top;
    for (const Fragment& upper : stack->above) add(upper, rest, depth + 1);
  };
  for (const Fragment& fragment : fragments) add(fragment, 0.0, 0);
  // Clusters of neighbours a few millimetres apart can overlap a little, or stand a hair off
  // their support: kept, snapped, and said.
  const std::vector<std::string> settled = Settle(result.imported.scene);
  result.imported.warnings.insert(result.imported.warnings.end(), settled.begin(), settled.end());
  return result;
}

PointCloud ReadPointCloud(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw InputError("cloud", "cloud file '" + path + "' does not exist");
  }
  const std::string extension = Extension(path);
  if (extension == ".ply") return ReadPlyCloud(path);
  if (extension == ".pcd") return ReadPcdCloud(path);
  throw InputError("cloud", "cloud file '" + path + "' is neither .pcd nor .ply");
}

void WritePointCloud(const PointCloud& in, const std::string& path) {
  const std::string extension = Extension(path);
  if (extension != ".pcd" && extension != ".ply") {
    throw InputError("output", "cloud file '" + path + "' is neither .pcd nor .ply");
  }
  if (in.colors.cols() != 0 && !in.has_colors()) {
    throw InputError("cloud", "has " + std::to_string(in.colors.cols()) + " colours for " +
                                  std::to_string(in.size()) + " points");
  }
  int status = -1;
  QuietPcl quiet;
  auto save = [&](const auto& cloud) {
    if (extension == ".pcd") {
      status = cloud.empty() ? pcl::io::savePCDFileASCII(path, cloud)
                             : pcl::io::savePCDFileBinary(path, cloud);
    } else {
      status = pcl::io::savePLYFileBinary(path, cloud);
    }
  };
  const Eigen::Vector4f origin(static_cast<float>(in.sensor_origin.x()),
                               static_cast<float>(in.sensor_origin.y()),
                               static_cast<float>(in.sensor_origin.z()), 0.0f);
  try {
    if (in.has_colors()) {
      Cloud cloud;
      cloud.resize(in.size());
      for (std::size_t i = 0; i < in.size(); ++i) {
        const Eigen::Index c = static_cast<Eigen::Index>(i);
        cloud[i].getVector3fMap() = in.points.col(c);
        cloud[i].r = in.colors(0, c), cloud[i].g = in.colors(1, c), cloud[i].b = in.colors(2, c);
      }
      cloud.sensor_origin_ = origin;
      save(cloud);
    } else {
      pcl::PointCloud<pcl::PointXYZ> cloud;
      cloud.resize(in.size());
      for (std::size_t i = 0; i < in.size(); ++i) {
        cloud[i].getVector3fMap() = in.points.col(static_cast<Eigen::Index>(i));
      }
      cloud.sensor_origin_ = origin;
      save(cloud);
    }
  } catch (const pcl::PCLException&) {
    status = -1;
  }
  if (status < 0) throw InputError("output", "cannot write '" + path + "'");
}

CloudSource::CloudSource(std::string path, CloudOptions options)
    : path_(std::move(path)), options_(std::move(options)) {}

CloudSource::CloudSource(PointCloud cloud, CloudOptions options)
    : cloud_(std::move(cloud)), options_(std::move(options)) {}

std::string CloudSource::Describe() const {
  if (cloud_) return "cloud in memory (" + std::to_string(cloud_->size()) + " points)";
  return "cloud " + path_;
}

ImportedScene CloudSource::DoLoad() const {
  if (cloud_) return AnalyseCloud(*cloud_, options_, "cloud").imported;
  return AnalyseCloud(ReadPointCloud(path_), options_, path_).imported;
}

}  // namespace placewise::perception
