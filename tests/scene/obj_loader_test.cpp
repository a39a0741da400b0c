#include "scene/io/load.h"

#include "test_util.h"

#include <gtest/gtest.h>

namespace whitted {
namespace {

std::string data(const std::string& name) {
  return std::string(WHITTED_TEST_DATA_DIR) + "/" + name;
}

TEST(ObjLoader, BareMeshGetsTheDefaultCameraAndLightWithWarnings) {
  Scene s = load_scene(data("quad_with_normals.obj"));
  EXPECT_EQ(s.geometry.triangle_count(), 2u);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.warnings.messages.size(), 2u);
  // Default framing: looks at the box centre (0.5, 0.5, 0) from direction (0.3, 0.3, 1).
  DVec3 dir = -glm::normalize(DVec3(0.3, 0.3, 1.0));
  EXPECT_NEAR(s.camera.forward.x, dir.x, 1e-6);
  EXPECT_NEAR(s.camera.forward.z, dir.z, 1e-6);
  EXPECT_FLOAT_EQ(s.camera.fov_y_deg, 45.f);
  // Light at c + r (0.4, 1.2, 0.6), r = half the box diagonal.
  const double r = 0.5 * std::sqrt(2.0);
  EXPECT_NEAR(s.lights[0].position.y + s.origin.y, 0.5 + 1.2 * r, 1e-5);
}

TEST(ObjLoader, MaterialsAndSmoothNormalsComeThrough) {
  Scene s = load_scene(data("quad_with_normals.obj"));
  const Material& m = s.materials[s.geometry.tri_material[0]];
  EXPECT_EQ(m.name, "shiny");
  EXPECT_EQ(m.diffuse, Color(0.5f, 0.25f, 0.125f));
  EXPECT_FLOAT_EQ(m.shininess, 64.f);
  EXPECT_EQ(m.reflective, m.specular) << "illum 3 reflects Ks";
  ASSERT_EQ(s.geometry.vertex_normals.size(), s.geometry.positions.size());
}

TEST(ObjLoader, OutOfRangeIndicesAreErrorsNamingTheFile) {
  try {
    load_scene(data("bad_index.obj"));
    ADD_FAILURE() << "accepted a face with index 7 of 3 vertices";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_index.obj"), std::string::npos) << e.what();
  }
}

TEST(ObjLoader, MeshFileInAJsonSceneIsRelativeToTheScene) {
  Scene s = load_scene(test::source_path("scenes/showcase.json"));
  EXPECT_GE(s.geometry.triangle_count(), 200u + 20u) << "checker squares plus the icosahedron";
}

TEST(ObjLoader, SharedMeshesLoadWhenPresent) {
  const std::string bunny = std::string(WHITTED_SHARED_DIR) + "/scenes/meshes/stanford-bunny.obj";
  if (!std::filesystem::exists(bunny)) GTEST_SKIP() << "../shared/scenes/meshes not present";
  Scene s = load_scene(bunny);
  EXPECT_EQ(s.geometry.triangle_count(), 69451u) << "BENCH_RAYS.md's triangle count";
}

}  // namespace
}  // namespace whitted
