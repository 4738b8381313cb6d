// STL reading (plugin/stl_mesh.h) on files written here: a binary cube whose header starts with
// "solid" (as some exporters write), an ASCII tetrahedron, and broken files, each refused with
// the path and the reason; and a URDF mesh visual drawn from such a file with its scale.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "plugin/flap_model.h"
#include "plugin/model_description.h"
#include "plugin/stl_mesh.h"
#include "plugin/view_geometry.h"

namespace {

const std::string kTmp = FLAPBODY_TEST_TMP;

// The 12 triangles of the cube [-1, 1]^3: for each face, two triangles of its four corners.
std::vector<float> cube() {
  std::vector<float> t;
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {-1.f, 1.f}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      float c[4][3];
      const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        c[k][axis] = side;
        c[k][u] = su[k];
        c[k][v] = sv[k];
      }
      for (int k : {0, 1, 2, 0, 2, 3}) t.insert(t.end(), c[k], c[k] + 3);
    }
  return t;
}

std::string writeBinary(const std::string& name, const std::vector<float>& t) {
  std::filesystem::create_directories(kTmp);
  std::string bytes(80, ' ');
  bytes.replace(0, 12, "solid cube  ");
  const std::uint32_t n = static_cast<std::uint32_t>(t.size() / 9);
  for (int k = 0; k < 4; ++k) bytes += static_cast<char>((n >> (8 * k)) & 0xff);
  for (size_t i = 0; i < n; ++i) {
    bytes.append(12, '\0');  // the normal (unused)
    bytes.append(reinterpret_cast<const char*>(&t[9 * i]), 36);
    bytes.append(2, '\0');
  }
  const std::string path = kTmp + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

TEST(StlMesh, BinaryCubeEvenWhenItsHeaderSaysSolid) {
  const std::vector<float> c = cube();
  const std::vector<float> t = flapbody::readStlTriangles(writeBinary("cube.stl", c));
  EXPECT_EQ(t, c);
}

TEST(StlMesh, AsciiTetrahedron) {
  const std::string path = kTmp + "/tetra.stl";
  std::filesystem::create_directories(kTmp);
  std::ofstream out(path);
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  out << "solid tetra\n";
  for (const auto& f : std::vector<std::vector<int>>{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}) {
    out << "  facet normal 0 0 0\n    outer loop\n";
    for (int k : f) out << "      vertex " << p[k][0] << " " << p[k][1] << " " << p[k][2] << "\n";
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid tetra\n";
  out.close();
  const std::vector<float> t = flapbody::readStlTriangles(path);
  ASSERT_EQ(t.size(), 4u * 9u);
  EXPECT_EQ(t[9 * 3 + 3 * 2 + 2], 1.f);  // the last facet's third vertex is (0, 0, 1)
}

TEST(StlMesh, BrokenFilesAreRefusedWithThePathAndTheReason) {
  const std::string truncated = writeBinary("truncated.stl", cube());
  std::filesystem::resize_file(truncated, 84 + 50 * 12 - 7);
  std::ofstream(kTmp + "/bad_vertex.stl")
      << "solid x\nfacet normal 0 0 0\nouter loop\nvertex 1 2\n";
  for (const auto& [path, reason] : std::vector<std::pair<std::string, std::string>>{
           {kTmp + "/missing.stl", "cannot open"},
           {truncated, "neither a binary STL"},
           {kTmp + "/bad_vertex.stl", "does not parse"}}) {
    try {
      flapbody::readStlTriangles(path);
      ADD_FAILURE() << path << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(flapbody::readStlTriangles(writeBinary("big.stl", cube()), 11), std::runtime_error);
}

TEST(StlMesh, MeshVisualIsDrawnScaledAndAMissingOneIsANote) {
  writeBinary("arm_cube.stl", cube());
  std::ifstream in(std::string(FLAPBODY_SOURCE_DIR) +
                   "/urdf/examples/kapitza_slider_pendulum.urdf");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string arm = "<link name=\"arm\">", cart = "<link name=\"cart\">";
  text.replace(text.find(arm), arm.size(),
               arm +
                   "<visual><geometry><mesh filename=\"arm_cube.stl\" scale=\"0.1 0.02 "
                   "0.3\"/></geometry></visual>");
  text.replace(text.find(cart), cart.size(),
               cart +
                   "<visual><geometry><mesh filename=\"package://x/cart.stl\"/></geometry>"
                   "</visual>");
  const std::string path = kTmp + "/view_mesh.urdf";
  std::ofstream(path) << text;
  const flapbody::ViewGeometry g =
      flapbody::calcViewGeometry(flapbody::FlapModel::build(flapbody::readModelFile(path)));
  ASSERT_EQ(g.shapes.size(), 2u);
  const flapbody::ViewShape& mesh =
      g.shapes[0].kind == flapbody::ViewShapeKind::Mesh ? g.shapes[0] : g.shapes[1];
  ASSERT_EQ(mesh.kind, flapbody::ViewShapeKind::Mesh);
  EXPECT_EQ(g.links[mesh.link], "arm");
  EXPECT_STREQ(flapbody::toString(mesh.kind), "mesh");
  ASSERT_EQ(mesh.triangles.size(), 12u * 9u);
  const double half[3] = {0.1, 0.02, 0.3};  // the cube [-1, 1]^3 scaled
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    EXPECT_FLOAT_EQ(std::abs(mesh.triangles[i]), half[i % 3]);
  ASSERT_EQ(g.notes.size(), 1u);  // the cart's package:// mesh: left out, its ellipsoid drawn
  EXPECT_NE(g.notes[0].find("cart"), std::string::npos) << g.notes[0];
  EXPECT_NE(g.notes[0].find("package://"), std::string::npos) << g.notes[0];
}

}  // namespace
