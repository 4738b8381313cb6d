#include "plugin/stl_mesh.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace flapbody {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

void checkFinite(const std::string& path, const std::vector<float>& t) {
  for (size_t i = 0; i < t.size(); ++i)
    if (!std::isfinite(t[i]))
      fail(path, "non-finite coordinate in triangle " + std::to_string(i / 9));
}

std::vector<float> readBinary(const std::string& path, const std::string& bytes, size_t max) {
  std::uint32_t n = 0;
  for (int k = 3; k >= 0; --k) n = (n << 8) | static_cast<unsigned char>(bytes[80 + k]);
  if (n > max) fail(path, std::to_string(n) + " triangles (more than " + std::to_string(max) + ")");
  std::vector<float> t(9 * static_cast<size_t>(n));
  for (size_t i = 0; i < n; ++i)
    for (int v = 0; v < 9; ++v) {
      // Little-endian IEEE floats, as on every platform this builds on.
      std::memcpy(&t[9 * i + v], bytes.data() + 84 + 50 * i + 12 + 4 * v, 4);
    }
  return t;
}

std::vector<float> readAscii(const std::string& path, const std::string& text, size_t max) {
  std::istringstream in(text);
  std::vector<float> t;
  std::string word;
  while (in >> word) {
    if (word != "vertex") continue;
    double x, y, z;
    if (!(in >> x >> y >> z))
      fail(path,
           "a vertex that does not parse after " + std::to_string(t.size() / 3) + " vertices");
    t.insert(t.end(), {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
    if (t.size() > 9 * max) fail(path, "more than " + std::to_string(max) + " triangles");
  }
  if (t.size() % 9 != 0) fail(path, "the vertices do not make whole triangles");
  return t;
}

}  // namespace

std::vector<float> readStlTriangles(const std::string& path, size_t max_triangles) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the STL file");
  std::stringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  bool binary_size = false;
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    for (int k = 3; k >= 0; --k) n = (n << 8) | static_cast<unsigned char>(bytes[80 + k]);
    binary_size = bytes.size() == 84 + 50 * static_cast<size_t>(n);
  }
  std::vector<float> t;
  if (binary_size)
    t = readBinary(path, bytes, max_triangles);
  else if (bytes.compare(0, 5, "solid") == 0)
    t = readAscii(path, bytes, max_triangles);
  if (t.empty())
    fail(path, "neither a binary STL (size " + std::to_string(bytes.size()) +
                   " is not 84 + 50 n) nor an ASCII one with facets");
  checkFinite(path, t);
  return t;
}

}  // namespace flapbody
