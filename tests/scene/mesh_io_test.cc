// The PLY and OBJ readers: every encoding, the properties and elements real files carry, polygons
// split into fans, and bad files refused with the place they went wrong.
#include <placewise/scene/mesh_io.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>

#include <placewise/scene/error.h>

namespace placewise::scene {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "shape.mesh");
    return e.what();
  }
  ADD_FAILURE() << "parsed";
  return "";
}

std::string PlyError(const std::string& bytes) {
  return ErrorOf([&] { (void)ParsePly(bytes, "m.ply"); });
}

std::string ObjError(const std::string& text) {
  return ErrorOf([&] { (void)ParseObj(text, "m.obj"); });
}

template <typename T>
void Put(std::string& out, T value, bool big_endian) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (big_endian) std::reverse(raw, raw + sizeof(T));
  out.append(raw, sizeof(T));
}

// A unit square (two triangles as one quad) with normals and colours, as BOP writes its models:
// double x, float normals, uchar colours, a quad face with uint indices, and an extra element.
std::string BinarySquare(bool big_endian) {
  std::string ply = std::string("ply\nformat ") +
                    (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment made by a test\n"
                    "element vertex 4\nproperty double x\nproperty float y\nproperty float z\n"
                    "property float nx\nproperty float ny\nproperty float nz\n"
                    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                    "element face 1\nproperty list uchar uint vertex_indices\n"
                    "element material 2\nproperty short shine\nend_header\n";
  const float corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const auto& c : corners) {
    Put<double>(ply, c[0], big_endian);
    Put<float>(ply, c[1], big_endian);
    Put<float>(ply, 0.25f, big_endian);
    for (int i = 0; i < 3; ++i) Put<float>(ply, i == 2 ? 1.0f : 0.0f, big_endian);
    ply.append("\x10\x20\x30", 3);
  }
  Put<std::uint8_t>(ply, 4, big_endian);
  for (std::uint32_t i : {0u, 1u, 2u, 3u}) Put<std::uint32_t>(ply, i, big_endian);
  Put<std::int16_t>(ply, 7, big_endian);
  Put<std::int16_t>(ply, -7, big_endian);
  return ply;
}

void ExpectSquare(const Mesh& mesh) {
  ASSERT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3f(1, 1, 0.25f));
  ASSERT_EQ(mesh.triangles.size(), 2u);  // the quad as a fan
  EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(0, 2, 3));
}

TEST(MeshIo, ReadsBinaryPlyInBothByteOrders) {
  ExpectSquare(ParsePly(BinarySquare(false), "le.ply"));
  ExpectSquare(ParsePly(BinarySquare(true), "be.ply"));
}

TEST(MeshIo, ReadsAsciiPlyWithCrlfAndOtherProperties) {
  const Mesh mesh = ParsePly(
      "ply\r\nformat ascii 1.0\r\nobj_info scanned\r\nelement vertex 4\r\nproperty float32 z\r\n"
      "property float32 x\r\nproperty float32 y\r\nproperty uint8 alpha\r\n"
      "element face 1\r\nproperty list uint8 int32 vertex_index\r\nend_header\r\n"
      "0.25 0 0 255\r\n0.25 1 0 255\r\n0.25 1 1 255\r\n0.25 0 1 255\r\n4 0 1 2 3\r\n",
      "crlf.ply");
  ExpectSquare(mesh);
}

TEST(MeshIo, APlyWithoutFacesIsItsVertices) {
  const Mesh mesh = ParsePly(
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 5 6\n",
      "points.ply");
  EXPECT_EQ(mesh.vertices.size(), 2u);
  EXPECT_TRUE(mesh.triangles.empty());
}

TEST(MeshIo, ReadsObjFaceForms) {
  const Mesh mesh = ParseObj(
      "# square\nmtllib a.mtl\no square\nv 0 0 0.25\nv 1 0 0.25 1.0\nvt 0 0\nvn 0 0 1\n"
      "v 1 1 0.25\nv 0 1 0.25\nusemtl m\ns off\nf 1/1/1 2//1 3/1\ng other\nf -4 -2 -1\n",
      "square.obj");
  ASSERT_EQ(mesh.vertices.size(), 4u);
  ASSERT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(0, 2, 3));
}

TEST(MeshIo, AnObjFaceMayNameALaterVertex) {
  const Mesh mesh = ParseObj("v 0 0 0\nf 1 2 3\nv 1 0 0\nv 0 1 0\n", "forward.obj");
  EXPECT_EQ(mesh.triangles.size(), 1u);
}

TEST(MeshIo, BadPlyHeadersNameTheProblem) {
  EXPECT_THAT(PlyError("solid stl\n"), HasSubstr("not a PLY file"));
  EXPECT_THAT(PlyError("ply\nformat ascii 1.0\nelement vertex 1\n"), HasSubstr("no end_header"));
  EXPECT_THAT(PlyError("ply\nformat ascii 2.0\nend_header\n"), HasSubstr("header line 2"));
  EXPECT_THAT(PlyError("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"),
              HasSubstr("unknown property type 'quad'"));
  EXPECT_THAT(PlyError("ply\nformat ascii 1.0\nproperty float x\nend_header\n"),
              HasSubstr("before any element"));
  EXPECT_THAT(PlyError("ply\nelement vertex 1\nproperty float x\nend_header\n1\n"),
              HasSubstr("no format line"));
  EXPECT_THAT(PlyError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                       "property float y\nend_header\n1 2\n"),
              HasSubstr("lacks an x, y or z"));
  EXPECT_THAT(PlyError("ply\nformat ascii 1.0\nelement face 0\nend_header\n"),
              HasSubstr("no vertex element"));
  EXPECT_THAT(PlyError("ply\nformat ascii 1.0\nelement vertex -3\nend_header\n"),
              HasSubstr("element NAME COUNT"));
}

TEST(MeshIo, BadPlyBodiesNameWhereTheyWentWrong) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_THAT(PlyError(header + "0 0 0\n1 0 0\n0 1 zero\n3 0 1 2\n"), HasSubstr("line 12"));
  EXPECT_THAT(PlyError(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n"),
              HasSubstr("face 0 uses vertex 5 of 3"));
  EXPECT_THAT(PlyError(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 1.5\n"), HasSubstr("not an integer"));
  EXPECT_THAT(PlyError(header + "0 0 0\n1 0 0\n0 1 nan\n3 0 1 2\n"),
              HasSubstr("vertex 2 is not a finite number"));
  EXPECT_THAT(PlyError(header + "0 0 0\n1 0 0\n"), HasSubstr("ends at"));
  // Found by the fuzzer (bench/fuzz mesh): a list count past any integer type, once undefined
  // behaviour when printed.
  EXPECT_THAT(PlyError(header + "0 0 0\n1 0 0\n0 1 0\n3555555555555555555554\r65\n"),
              HasSubstr("a list of 3.55555555555556e+21 items does not fit"));
  // A binary body that stops short names the byte.
  const std::string square = BinarySquare(false);
  EXPECT_THAT(PlyError(square.substr(0, square.size() - 20)), HasSubstr("byte"));
}

TEST(MeshIo, CountsTheFileCannotHoldAreRefusedAtOnce) {
  // Before anything is allocated or read: a billion vertices in a 200-byte file.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT(PlyError("ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
                       "property float x\nproperty float y\nproperty float z\nend_header\n"),
              HasSubstr("more than the file's"));
  // A list longer than the rest of the file.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uint int vertex_indices\nend_header\n";
  Put<float>(ply, 0, false);
  Put<float>(ply, 0, false);
  Put<float>(ply, 0, false);
  Put<std::uint32_t>(ply, 4000000000u, false);
  EXPECT_THAT(PlyError(ply), HasSubstr("does not fit"));
  // An element of no properties holds no bytes however many it claims.
  const Mesh mesh = ParsePly(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement nothing 999999999999\nend_header\n1 2 3\n",
      "empty_element.ply");
  EXPECT_EQ(mesh.vertices.size(), 1u);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

TEST(MeshIo, BadObjLinesNameTheLine) {
  EXPECT_THAT(ObjError("v 0 0\n"), HasSubstr("line 1: 'v' needs three numbers"));
  EXPECT_THAT(ObjError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"), HasSubstr("line 4"));
  EXPECT_THAT(ObjError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"), HasSubstr("'x' is not a vertex"));
  EXPECT_THAT(ObjError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), HasSubstr("count from 1"));
  EXPECT_THAT(ObjError("v 0 0 0\nf -1 -2 -3\n"), HasSubstr("line 2: vertex -2 is not among"));
  EXPECT_THAT(ObjError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
              HasSubstr("vertex 9 is not among the file's 3"));
  EXPECT_THAT(ObjError("v inf 0 0\n"), HasSubstr("not a finite number"));
  EXPECT_THAT(ObjError("lorem ipsum\n"), HasSubstr("no vertices"));
}

TEST(MeshIo, ReadMeshFileChecksThePathFirst) {
  EXPECT_THAT(ErrorOf([] { (void)ReadMeshFile("/nonexistent/placewise/m.ply"); }),
              HasSubstr("does not exist"));
  EXPECT_THAT(ErrorOf([] { (void)ReadMeshFile("/tmp"); }), HasSubstr("not a regular file"));
}

}  // namespace
}  // namespace placewise::scene
