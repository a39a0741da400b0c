#include "scene/io/nff_loader.h"
#include "scene/io/load.h"

#include "test_util.h"

#include <gtest/gtest.h>

namespace whitted {
namespace {

const char* kNff = R"(# a small SPD-style scene
b 0.1 0.2 0.3
v
from 0 0 10
at 0 0 0
up 0 1 0
angle 40
hither 1
resolution 64 48
l 5 5 5
l -5 5 5 1 0.5 0.25
f 1 0 0 0.8 0.2 10 0 0
s 0 0 0 1
f 0 1 0 0.5 0.5 20 0.5 1.5
c 0 -1 0 0.5  0 1 0 0.25
p 4
-2 -2 -1
2 -2 -1
2 2 -1
-2 2 -1
pp 3
0 0 -2 0 0 1
1 0 -2 0 0 1
0 1 -2 0 0 1
)";

TEST(NffLoader, ReadsEveryEntityWithTheSpdRules) {
  test::TempDir dir;
  Scene n = load_scene(dir.write("s.nff", kNff));
  EXPECT_EQ(n.image.width, 64);
  EXPECT_EQ(n.image.height, 48);
  EXPECT_EQ(n.settings.max_depth, 5);
  EXPECT_EQ(n.settings.min_contribution, 0.f);
  EXPECT_EQ(n.settings.background, Color(0.1f, 0.2f, 0.3f));
  ASSERT_EQ(n.lights.size(), 2u);
  const float share = std::sqrt(2.f) / 4.f;  // sqrt(n) / (2 n)
  EXPECT_FLOAT_EQ(n.lights[0].radiance.r, share);
  EXPECT_FLOAT_EQ(n.lights[1].radiance.b, 0.25f * share);
  EXPECT_FLOAT_EQ(n.settings.ambient.r, share);
  EXPECT_EQ(n.geometry.sphere_radius.size(), 1u);
  EXPECT_EQ(n.geometry.quadrics.size(), 1u) << "an uncapped cone";
  EXPECT_EQ(n.geometry.triangle_count(), 3u) << "a quad and a patch";
  EXPECT_EQ(n.geometry.vertex_normals.size(), n.geometry.positions.size());
  const Material& glass = n.materials[n.geometry.quadric_material[0]];
  EXPECT_FLOAT_EQ(glass.transmissive.r, 0.5f);
  EXPECT_FLOAT_EQ(glass.reflective.r, 0.5f) << "one Ks weights highlight and mirror";
  EXPECT_FLOAT_EQ(glass.ior, 1.5f);
  // 'angle' spans the centres of the first and last rows: the edge-to-edge fov is wider.
  const double want = 2 * std::atan(std::tan(20 * kPi / 180) * 48 / 47) * 180 / kPi;
  EXPECT_NEAR(n.camera.fov_y_deg, want, 1e-4);
}

TEST(NffLoader, BadInputNamesFileAndLine) {
  test::TempDir dir;
  auto expect_error = [&](const char* name, const std::string& text, const std::string& fragment) {
    const std::string path = dir.write(name, text);
    try {
      load_scene(path);
      ADD_FAILURE() << name;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error("empty.nff", "  # nothing\n", "empty file");
  expect_error("unknown.nff", "s 0 0 0 1\nq 1 2 3\n", ":2: unknown NFF entity 'q'");
  expect_error("truncated.nff", "p 3\n0 0 0\n1 0 0\n", "file ends");
  expect_error("nan.nff", "s 0 nan 0 1\n", ":1: expected the sphere centre");
  expect_error("count.nff", "p 2\n0 0 0\n1 0 0\n", "vertex count");
}

TEST(NffLoader, ConcavePolygonsAreTriangulatedWithoutLeavingTheirOutline) {
  // An L shape (concave at (1, 1)): ear clipping gives 4 triangles of total area 3.
  const std::vector<DVec3> l{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  std::vector<glm::uvec3> tris = triangulate_polygon(l);
  ASSERT_EQ(tris.size(), 4u);
  double area = 0;
  for (const glm::uvec3& t : tris) {
    const DVec3 n = glm::cross(l[t.y] - l[t.x], l[t.z] - l[t.x]);
    EXPECT_GT(n.z, 0) << "same winding as the polygon";
    area += 0.5 * glm::length(n);
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
}

TEST(NffLoader, SpdScenesLoadWithTheirPrimitiveCounts) {
  const std::string dir = std::string(WHITTED_SHARED_DIR) + "/scenes/spd/";
  if (!std::filesystem::exists(dir + "balls-s4.nff"))
    GTEST_SKIP() << "../shared/scenes/spd not present";
  Scene balls = load_scene(dir + "balls-s4.nff");
  EXPECT_EQ(balls.geometry.sphere_radius.size(), 7381u);
  EXPECT_EQ(balls.lights.size(), 3u);
  Scene rings = load_scene(dir + "rings-s7.nff");
  EXPECT_EQ(rings.geometry.quadrics.size(), 4200u) << "uncapped cylinders";
  Scene teapot = load_scene(dir + "teapot-s12.nff");
  EXPECT_EQ(teapot.geometry.triangle_count(), 9120u + 2 * 144u);
}

}  // namespace
}  // namespace whitted
