// Meshes from files: PLY (ASCII, binary little- and big-endian) and Wavefront OBJ, read into
// vertices and triangles. Normals, colours, texture coordinates and other elements are skipped;
// polygons are split into triangle fans.
//
//   Mesh mesh = ReadMeshFile("models/obj_000001.ply");   // InputError("shape.mesh", ...) if bad
//   for (const Eigen::Vector3i& t : mesh.triangles) area += TriangleArea(mesh, t);
//
// Every face index is checked against the vertex count and every vertex is finite; the counts a
// header declares are checked against the bytes that follow before anything is allocated.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace placewise::scene {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  // Indices into `vertices`.
  std::vector<Eigen::Vector3i> triangles;
};

// Reads a .ply or .obj file (by its extension, any case). Throws InputError with field
// "shape.mesh" and a message naming the path, and the line or byte offset where it went wrong.
Mesh ReadMeshFile(const std::string& path);

// The parsers behind ReadMeshFile; `name` is what error messages call the input.
Mesh ParsePly(std::string_view bytes, const std::string& name);

// A PLY file as a point cloud (what `scene import --cloud C.ply` reads): its vertices, which may
// be none; their colours (0–255 each) when the vertex element has red, green and blue
// properties, else none; and the camera's position when a camera element has view_px, view_py
// and view_pz (as PCL writes it), else the origin. Checked as ParsePly checks a mesh.
struct PlyPoints {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> colors;
  Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
};
PlyPoints ParsePlyPoints(std::string_view bytes, const std::string& name);
Mesh ParseObj(std::string_view text, const std::string& name);

}  // namespace placewise::scene
