#include "scene/io/load.h"

#include "render/renderer.h"

#include "test_util.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>

namespace whitted {
namespace {

const char* kHeader =
    "ply\nformat %s 1.0\ncomment test\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\n"
    "end_header\n";

std::string header(const char* format) {
  char buf[512];
  std::snprintf(buf, sizeof buf, kHeader, format);
  return buf;
}

void put(std::string& out, const void* value, size_t n, bool big) {
  std::string bytes(static_cast<const char*>(value), n);
  if (big == (std::endian::native == std::endian::little)) std::reverse(bytes.begin(), bytes.end());
  out += bytes;
}

std::string binary_quad(bool big) {
  std::string s = header(big ? "binary_big_endian" : "binary_little_endian");
  const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const auto& p : v) {
    for (float c : p) put(s, &c, 4, big);
    s += char(200);  // red: skipped
  }
  s += char(4);
  for (int32_t i : {0, 1, 2, 3}) put(s, &i, 4, big);
  return s;
}

TEST(PlyLoader, AsciiAndBinaryOfBothEndiannessesGiveTheSameMesh) {
  test::TempDir dir;
  const std::string ascii = header("ascii") + "0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n4 0 1 2 3\n";
  std::vector<Scene> scenes;
  scenes.push_back(load_scene(dir.write("a.ply", ascii)));
  scenes.push_back(load_scene(dir.write("l.ply", binary_quad(false))));
  scenes.push_back(load_scene(dir.write("b.ply", binary_quad(true))));
  for (const Scene& s : scenes) {
    ASSERT_EQ(s.geometry.triangle_count(), 2u) << "the quad is fanned into two triangles";
    EXPECT_EQ(s.geometry.tri_indices[1], glm::uvec3(0, 2, 3));
    EXPECT_EQ(s.geometry.positions, scenes[0].geometry.positions);
    EXPECT_EQ(s.lights.size(), 2u) << "default lights";
  }
}

TEST(PlyLoader, BadFilesAreErrorsNamingTheFile) {
  test::TempDir dir;
  auto expect_error = [&](const std::string& name, const std::string& text,
                          const std::string& fragment) {
    const std::string path = dir.write(name, text);
    try {
      load_scene(path);
      ADD_FAILURE() << name << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  std::string truncated = binary_quad(false);
  truncated.resize(truncated.size() - 6);
  expect_error("truncated.ply", truncated, "shorter than the header says");
  expect_error("format.ply", header("binary_middle_endian"), "unknown format");
  expect_error("magic.ply", "plx\n", "not a PLY file");
  expect_error("range.ply", header("ascii") + "0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n3 0 1 9\n",
               "out of range");
  expect_error("small.ply", header("ascii") + "0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n2 0 1\n",
               "at least 3");
  std::string huge = binary_quad(false);
  huge.replace(huge.find("vertex 4"), 8, "vertex 4000000000");
  expect_error("huge.ply", huge, "more than the file");
}

TEST(PlyLoader, SharedDragonHasTheBenchRaysTriangleCount) {
  const std::string dragon = std::string(WHITTED_SHARED_DIR) + "/scenes/meshes/dragon-100k.ply";
  if (!std::filesystem::exists(dragon)) GTEST_SKIP() << "../shared/scenes/meshes not present";
  EXPECT_EQ(load_scene(dragon).geometry.triangle_count(), 100000u);
}

TEST(PlyLoader, VertexColoursAndTriangleStrips) {
  test::TempDir dir;
  const std::string ply =
      dir.write("strip.ply",
                "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
                "0 0 0 255 0 0\n1 0 0 255 0 0\n0 1 0 0 255 0\n1 1 0 0 255 0\n2 2 0 0 0 255\n"
                "6 0 1 2 3 -1 4\n");
  const Scene s = load_scene(ply);
  // 0 1 2 3 is two triangles of alternating winding; the restart leaves 4 alone.
  ASSERT_EQ(s.geometry.triangle_count(), 2u);
  EXPECT_EQ(s.geometry.tri_indices[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(s.geometry.tri_indices[1], glm::uvec3(2, 1, 3));
  ASSERT_EQ(s.geometry.vertex_colors.size(), 5u);
  EXPECT_FLOAT_EQ(s.geometry.vertex_colors[0].r, 1.f);
  EXPECT_FLOAT_EQ(s.geometry.vertex_colors[2].g, 1.f);
  EXPECT_FLOAT_EQ(s.geometry.vertex_colors[4].b, 1.f);
  EXPECT_FLOAT_EQ(s.geometry.vertex_colors[4].r, 0.f);
  // Colours tint the diffuse colour in the image.
  Scene lit = s;
  lit.image = {16, 16};
  const RenderResult r = render(lit, RenderOptions{});
  double red = 0, green = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      red += r.film.at(x, y).r;
      green += r.film.at(x, y).g;
    }
  EXPECT_GT(red, 0.1);
  EXPECT_GT(green, 0.1);
}

TEST(PlyLoader, PointCloudsAreAnErrorLikeObjWithoutFaces) {
  test::TempDir dir;
  const std::string ply = dir.write("points.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                    "property float y\nproperty float z\nend_header\n"
                                    "0 0 0\n1 0 0\n");
  try {
    load_scene(ply);
    ADD_FAILURE() << "a point cloud loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace whitted
