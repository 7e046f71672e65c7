#include <placewise/scene/mesh_io.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include <placewise/scene/error.h>
#include <placewise/scene/names.h>

namespace placewise::scene {
namespace {

constexpr const char* kField = "shape.mesh";
// Larger files are refused before they are read: BOP's models are a few MB each.
constexpr std::uintmax_t kMaxMeshBytes = 256u << 20;
// A header is a few hundred bytes; a long one is not a PLY header.
constexpr std::size_t kMaxHeaderBytes = 64u << 10;

[[noreturn]] void Fail(const std::string& name, const std::string& problem) {
  throw InputError(kField, "mesh '" + name + "': " + problem);
}

// Splits a polygon into a fan of triangles; its indices are checked by the caller.
void AddFan(const std::vector<long long>& polygon, Mesh& mesh) {
  for (std::size_t t = 1; t + 1 < polygon.size(); ++t) {
    mesh.triangles.emplace_back(static_cast<int>(polygon[0]), static_cast<int>(polygon[t]),
                                static_cast<int>(polygon[t + 1]));
  }
}

void CheckFinite(const Eigen::Vector3f& v, const std::string& name, std::size_t index) {
  if (!v.allFinite()) {
    Fail(name, "vertex " + std::to_string(index) + " is not a finite number");
  }
}

// The whole token as a T (a leading '+' allowed), or nothing.
template <typename T>
std::optional<T> ParseWhole(std::string_view token) {
  T value{};
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::optional<double> ParseNumber(std::string_view token) { return ParseWhole<double>(token); }
std::optional<long long> ParseInteger(std::string_view token) {
  return ParseWhole<long long>(token);
}

std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// ---- PLY ----

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<PlyType> PlyTypeOf(std::string_view word) {
  if (word == "char" || word == "int8") return PlyType::kInt8;
  if (word == "uchar" || word == "uint8") return PlyType::kUint8;
  if (word == "short" || word == "int16") return PlyType::kInt16;
  if (word == "ushort" || word == "uint16") return PlyType::kUint16;
  if (word == "int" || word == "int32") return PlyType::kInt32;
  if (word == "uint" || word == "uint32") return PlyType::kUint32;
  if (word == "float" || word == "float32") return PlyType::kFloat32;
  if (word == "double" || word == "float64") return PlyType::kFloat64;
  return std::nullopt;
}

std::size_t SizeOf(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

bool IsInteger(PlyType type) { return type != PlyType::kFloat32 && type != PlyType::kFloat64; }

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // the items' type for a list
  bool list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t body = 0;  // offset of the first byte after end_header's line
};

PlyHeader ParsePlyHeader(std::string_view bytes, const std::string& name) {
  PlyHeader header;
  bool has_format = false;
  std::size_t offset = 0;
  int line_number = 0;
  for (;;) {
    const std::size_t newline = bytes.find('\n', offset);
    if (newline == std::string_view::npos || newline > kMaxHeaderBytes) {
      Fail(name, "the PLY header has no end_header line");
    }
    std::string_view line = bytes.substr(offset, newline - offset);
    offset = newline + 1;
    ++line_number;
    const std::vector<std::string_view> words = Words(line);
    const std::string where = "header line " + std::to_string(line_number);
    if (line_number == 1) {
      if (words.size() != 1 || words[0] != "ply") Fail(name, "not a PLY file (no 'ply' line)");
      continue;
    }
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    if (words[0] == "end_header") break;
    if (words[0] == "format") {
      if (words.size() != 3 || words[2] != "1.0") {
        Fail(name, where + ": expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      }
      if (words[1] == "ascii") {
        header.format = PlyFormat::kAscii;
      } else if (words[1] == "binary_little_endian") {
        header.format = PlyFormat::kBinaryLittle;
      } else if (words[1] == "binary_big_endian") {
        header.format = PlyFormat::kBinaryBig;
      } else {
        Fail(name, where + ": unknown format '" + std::string(words[1]) + "'");
      }
      has_format = true;
    } else if (words[0] == "element") {
      const std::optional<long long> count =
          words.size() == 3 ? ParseInteger(words[2]) : std::nullopt;
      if (!count || *count < 0) Fail(name, where + ": expected 'element NAME COUNT'");
      header.elements.push_back({std::string(words[1]), static_cast<unsigned long long>(*count), {}});
    } else if (words[0] == "property") {
      if (header.elements.empty()) Fail(name, where + ": a property before any element");
      PlyProperty property;
      if (words.size() == 5 && words[1] == "list") {
        const std::optional<PlyType> count_type = PlyTypeOf(words[2]);
        const std::optional<PlyType> item_type = PlyTypeOf(words[3]);
        if (!count_type || !item_type || !IsInteger(*count_type)) {
          Fail(name, where + ": expected 'property list COUNT_TYPE ITEM_TYPE NAME'");
        }
        property = {std::string(words[4]), *item_type, true, *count_type};
      } else if (words.size() == 3) {
        const std::optional<PlyType> type = PlyTypeOf(words[1]);
        if (!type) Fail(name, where + ": unknown property type '" + std::string(words[1]) + "'");
        property = {std::string(words[2]), *type, false, PlyType::kUint8};
      } else {
        Fail(name, where + ": expected 'property TYPE NAME'");
      }
      header.elements.back().properties.push_back(std::move(property));
    } else {
      Fail(name, where + ": unknown keyword '" + std::string(words[0]) + "'");
    }
  }
  if (!has_format) Fail(name, "the PLY header has no format line");
  header.body = offset;
  return header;
}

// Values of the body, one at a time, in the file's encoding.
class PlyReader {
 public:
  PlyReader(std::string_view body, std::size_t body_offset, PlyFormat format,
            const std::string& name)
      : body_(body), base_(body_offset), format_(format), name_(name) {}

  double Next(PlyType type) {
    if (format_ == PlyFormat::kAscii) return NextAscii(type);
    const std::size_t size = SizeOf(type);
    if (body_.size() - position_ < size) {
      Fail(name_, "the file ends at byte " + std::to_string(base_ + body_.size()) +
                      " before the data its header declares");
    }
    unsigned char raw[8];
    std::memcpy(raw, body_.data() + position_, size);
    position_ += size;
    const bool little = format_ == PlyFormat::kBinaryLittle;
    if (little != (std::endian::native == std::endian::little)) std::reverse(raw, raw + size);
    switch (type) {
      case PlyType::kInt8: return static_cast<double>(static_cast<std::int8_t>(raw[0]));
      case PlyType::kUint8: return static_cast<double>(raw[0]);
      case PlyType::kInt16: return static_cast<double>(Read<std::int16_t>(raw));
      case PlyType::kUint16: return static_cast<double>(Read<std::uint16_t>(raw));
      case PlyType::kInt32: return static_cast<double>(Read<std::int32_t>(raw));
      case PlyType::kUint32: return static_cast<double>(Read<std::uint32_t>(raw));
      case PlyType::kFloat32: return static_cast<double>(Read<float>(raw));
      case PlyType::kFloat64: return Read<double>(raw);
    }
    return 0.0;
  }

  // Where the reader is, for messages.
  std::string Where() const {
    if (format_ == PlyFormat::kAscii) return "line " + std::to_string(header_lines_ + line_);
    return "byte " + std::to_string(base_ + position_);
  }

  std::size_t Remaining() const { return body_.size() - position_; }

  void set_header_lines(int lines) { header_lines_ = lines; }

 private:
  template <typename T>
  static T Read(const unsigned char* raw) {
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return value;
  }

  double NextAscii(PlyType type) {
    while (position_ < body_.size() && std::isspace(static_cast<unsigned char>(body_[position_]))) {
      if (body_[position_] == '\n') ++line_;
      ++position_;
    }
    const std::size_t start = position_;
    while (position_ < body_.size() && !std::isspace(static_cast<unsigned char>(body_[position_]))) {
      ++position_;
    }
    if (start == position_) {
      Fail(name_, "the file ends at " + Where() + " before the data its header declares");
    }
    const std::string_view token = body_.substr(start, position_ - start);
    const std::optional<double> value = ParseNumber(token);
    if (!value || (IsInteger(type) && *value != std::floor(*value))) {
      Fail(name_, Where() + ": '" + std::string(token.substr(0, 40)) + "' is not " +
                      (IsInteger(type) ? "an integer" : "a number"));
    }
    return *value;
  }

  std::string_view body_;
  std::size_t base_;
  PlyFormat format_;
  const std::string& name_;
  std::size_t position_ = 0;
  int line_ = 1;
  int header_lines_ = 0;
};

int CountLines(std::string_view text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace

namespace {

// ParsePly and ParsePlyPoints: the mesh, and with `points` the vertices' colours and the camera
// too (a cloud may have no vertices).
Mesh ReadPly(std::string_view bytes, const std::string& name, PlyPoints* points) {
  const PlyHeader header = ParsePlyHeader(bytes, name);
  PlyReader reader(bytes.substr(header.body), header.body, header.format, name);
  reader.set_header_lines(CountLines(bytes.substr(0, header.body)));
  const PlyElement* vertex_element = nullptr;
  for (const PlyElement& element : header.elements) {
    if (element.name == "vertex") vertex_element = &element;
  }
  if (!vertex_element) Fail(name, "the PLY header declares no vertex element");
  const std::size_t vertex_count = vertex_element->count;
  Mesh mesh;
  for (const PlyElement& element : header.elements) {
    // Each value takes at least one byte (ASCII: a digit and a separator, binary: its size):
    // a count the rest of the file cannot hold is refused before anything is allocated.
    std::size_t least = 0;
    for (const PlyProperty& p : element.properties) {
      least += header.format == PlyFormat::kAscii ? 1 : SizeOf(p.list ? p.count_type : p.type);
    }
    if (least > 0 && element.count > reader.Remaining() / least + 1) {
      Fail(name, "the header declares " + std::to_string(element.count) + " " + element.name +
                     " elements, more than the file's " + std::to_string(bytes.size()) +
                     " bytes can hold");
    }
    // An element without properties has no bytes, whatever its count.
    if (element.properties.empty()) continue;
    const bool is_vertex = &element == vertex_element;
    const bool is_face = element.name == "face";
    const bool is_camera = points && element.name == "camera";
    int axis[3] = {-1, -1, -1};
    int colour[3] = {-1, -1, -1};  // red, green, blue
    int view[3] = {-1, -1, -1};    // the camera's view_px, view_py, view_pz
    int indices = -1;
    for (std::size_t i = 0; i < element.properties.size(); ++i) {
      const PlyProperty& p = element.properties[i];
      if (is_vertex && !p.list) {
        if (p.name == "x") axis[0] = static_cast<int>(i);
        if (p.name == "y") axis[1] = static_cast<int>(i);
        if (p.name == "z") axis[2] = static_cast<int>(i);
        if (p.name == "red") colour[0] = static_cast<int>(i);
        if (p.name == "green") colour[1] = static_cast<int>(i);
        if (p.name == "blue") colour[2] = static_cast<int>(i);
      }
      if (is_camera && !p.list) {
        if (p.name == "view_px") view[0] = static_cast<int>(i);
        if (p.name == "view_py") view[1] = static_cast<int>(i);
        if (p.name == "view_pz") view[2] = static_cast<int>(i);
      }
      if (is_face && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        indices = static_cast<int>(i);
      }
    }
    if (is_vertex && (axis[0] < 0 || axis[1] < 0 || axis[2] < 0)) {
      Fail(name, "the vertex element lacks an x, y or z property");
    }
    if (is_vertex) mesh.vertices.reserve(element.count);
    const bool coloured = points && is_vertex && colour[0] >= 0 && colour[1] >= 0 && colour[2] >= 0;
    if (coloured) points->colors.reserve(element.count);
    std::vector<long long> polygon;
    for (unsigned long long n = 0; n < element.count; ++n) {
      Eigen::Vector3f v = Eigen::Vector3f::Zero();
      Eigen::Vector3f c = Eigen::Vector3f::Zero();
      Eigen::Vector3f seen_from = Eigen::Vector3f::Zero();
      for (std::size_t i = 0; i < element.properties.size(); ++i) {
        const PlyProperty& p = element.properties[i];
        if (!p.list) {
          const double value = reader.Next(p.type);
          for (int a = 0; a < 3; ++a) {
            if (is_vertex && axis[a] == static_cast<int>(i)) v[a] = static_cast<float>(value);
            if (coloured && colour[a] == static_cast<int>(i)) {  // within 0–255; NaN is 0
              c[a] = value >= 0.0 ? static_cast<float>(std::min(value, 255.0)) : 0.0f;
            }
            if (is_camera && view[a] == static_cast<int>(i)) seen_from[a] = static_cast<float>(value);
          }
          continue;
        }
        const double count = reader.Next(p.count_type);
        // (!(count <= …) also refuses NaN; the count is printed as a double: it may be any.)
        if (count < 0 || !(count <= static_cast<double>(reader.Remaining()))) {
          char shown[32];
          std::snprintf(shown, sizeof shown, "%.15g", count);
          Fail(name, reader.Where() + ": a list of " + shown + " items does not fit in the file");
        }
        const bool keep = static_cast<int>(i) == indices;
        if (keep) polygon.clear();
        for (long long k = 0; k < static_cast<long long>(count); ++k) {
          const double item = reader.Next(p.type);
          if (keep) {
            if (item != std::floor(item) || std::abs(item) > 1e15) {
              Fail(name, reader.Where() + ": a vertex index that is not an integer");
            }
            polygon.push_back(static_cast<long long>(item));
          }
        }
        if (keep) {
          for (const long long index : polygon) {
            if (index < 0 || static_cast<unsigned long long>(index) >= vertex_count) {
              Fail(name, "face " + std::to_string(n) + " uses vertex " + std::to_string(index) +
                             " of " + std::to_string(vertex_count) + " (they count from 0)");
            }
          }
          AddFan(polygon, mesh);
        }
      }
      if (is_vertex) {
        CheckFinite(v, name, mesh.vertices.size());
        mesh.vertices.push_back(v);
        if (coloured) points->colors.push_back(c);
      }
      if (is_camera && n == 0 && view[0] >= 0 && view[1] >= 0 && view[2] >= 0 &&
          seen_from.allFinite()) {
        points->viewpoint = seen_from;
      }
    }
  }
  if (!points && mesh.vertices.empty()) Fail(name, "the mesh has no vertices");
  return mesh;
}

}  // namespace

Mesh ParsePly(std::string_view bytes, const std::string& name) {
  return ReadPly(bytes, name, nullptr);
}

PlyPoints ParsePlyPoints(std::string_view bytes, const std::string& name) {
  PlyPoints points;
  points.vertices = ReadPly(bytes, name, &points).vertices;
  return points;
}

Mesh ParseObj(std::string_view text, const std::string& name) {
  Mesh mesh;
  // Faces are checked once every vertex is known: positive numbers may point forwards.
  struct Face {
    std::vector<long long> indices;  // from 0
    std::vector<long long> written;  // as the file numbers them: from 1, or back from -1
    int line = 0;
  };
  std::vector<Face> faces;
  std::size_t offset = 0;
  int line_number = 0;
  while (offset < text.size()) {
    std::size_t newline = text.find('\n', offset);
    if (newline == std::string_view::npos) newline = text.size();
    std::string_view line = text.substr(offset, newline - offset);
    offset = newline + 1;
    ++line_number;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    const std::vector<std::string_view> words = Words(line);
    if (words.empty()) continue;
    const std::string where = "line " + std::to_string(line_number);
    if (words[0] == "v") {
      Eigen::Vector3f v;
      for (int a = 0; a < 3; ++a) {
        const std::optional<double> value =
            words.size() > static_cast<std::size_t>(a + 1) ? ParseNumber(words[a + 1])
                                                            : std::nullopt;
        if (!value) Fail(name, where + ": 'v' needs three numbers x y z");
        v[a] = static_cast<float>(*value);
      }
      CheckFinite(v, name, mesh.vertices.size());
      mesh.vertices.push_back(v);
    } else if (words[0] == "f") {
      if (words.size() < 4) Fail(name, where + ": a face needs at least three vertices");
      Face face;
      face.line = line_number;
      for (std::size_t i = 1; i < words.size(); ++i) {
        // "7", "7/1", "7//3" and "7/1/3" all name vertex 7.
        const std::string_view reference = words[i].substr(0, words[i].find('/'));
        const std::optional<long long> index = ParseInteger(reference);
        if (!index || *index == 0) {
          Fail(name, where + ": '" + std::string(words[i].substr(0, 40)) +
                         "' is not a vertex number (they count from 1, or back from -1)");
        }
        face.written.push_back(*index);
        face.indices.push_back(*index > 0 ? *index - 1
                                          : static_cast<long long>(mesh.vertices.size()) + *index);
      }
      faces.push_back(std::move(face));
    }
    // Other statements (vt, vn, o, g, s, usemtl, mtllib, l, p) carry nothing a footprint needs.
  }
  if (mesh.vertices.empty()) Fail(name, "the mesh has no vertices ('v' lines)");
  const long long count = static_cast<long long>(mesh.vertices.size());
  for (const Face& face : faces) {
    for (std::size_t i = 0; i < face.indices.size(); ++i) {
      if (face.indices[i] < 0 || face.indices[i] >= count) {
        Fail(name, "line " + std::to_string(face.line) + ": vertex " +
                       std::to_string(face.written[i]) + " is not among the file's " +
                       std::to_string(count));
      }
    }
    AddFan(face.indices, mesh);
  }
  return mesh;
}

Mesh ReadMeshFile(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    throw InputError(kField, "mesh file '" + path + "' does not exist");
  }
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError(kField, "mesh file '" + path + "' is not a regular file");
  }
  const std::string extension = Lowercase(std::filesystem::path(path).extension().string());
  if (extension != ".ply" && extension != ".obj") {
    throw InputError(kField, "mesh file '" + path + "' is neither .ply nor .obj");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) throw InputError(kField, "cannot read mesh file '" + path + "': " + error.message());
  if (size > kMaxMeshBytes) {
    throw InputError(kField, "mesh file '" + path + "' has " + std::to_string(size) +
                                 " bytes, more than the " + std::to_string(kMaxMeshBytes >> 20) +
                                 " MB a mesh may have");
  }
  std::ifstream in(path, std::ios::binary);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in || !in.read(bytes.data(), static_cast<std::streamsize>(size))) {
    throw InputError(kField, "cannot read mesh file '" + path + "'");
  }
  return extension == ".ply" ? ParsePly(bytes, path) : ParseObj(bytes, path);
}

}  // namespace placewise::scene
