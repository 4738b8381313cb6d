#pragma once
// Triangles of an STL file (binary or ASCII), for drawing a URDF mesh visual.
//
//   std::vector<float> t = readStlTriangles("meshes/body.stl");   // 9 floats per triangle
//   t.size() / 9;   // triangles; vertices in the file's units (URDF: metres), unscaled
//
// Binary STL: an 80-byte header, a little-endian uint32 triangle count, then 50 bytes per
// triangle (normal, three vertices, a 16-bit attribute); the size must be 84 + 50 n exactly.
// ASCII STL: "solid", then "vertex x y z" lines, three per facet. A file is read as ASCII when
// it starts with "solid" and its size does not fit the binary layout (some binary files start
// with "solid" too).
#include <string>
#include <vector>

namespace flapbody {

/// Throws std::runtime_error naming the file and what is wrong (missing, truncated, a vertex
/// that does not parse, a non-finite coordinate, more than max_triangles triangles).
std::vector<float> readStlTriangles(const std::string& path, size_t max_triangles = 200000);

}  // namespace flapbody
