#include "scene/io/load.h"

#include "image/image_io.h"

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
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.warnings.messages.size(), 2u);
  // Default framing: looks at the box centre (0.5, 0.5, 0) from direction (0.3, 0.3, 1).
  DVec3 dir = -glm::normalize(DVec3(0.3, 0.3, 1.0));
  EXPECT_NEAR(s.camera.forward.x, dir.x, 1e-6);
  EXPECT_NEAR(s.camera.forward.z, dir.z, 1e-6);
  EXPECT_FLOAT_EQ(s.camera.fov_y_deg, 45.f);
  // A headlight at the eye (the floating origin), and a key light above the view.
  EXPECT_NEAR(glm::length(s.lights[0].position - s.camera.eye), 0.f, 1e-6f);
  EXPECT_GT(glm::dot(s.lights[1].position - s.camera.eye, s.camera.up), 0.f);
  EXPECT_GT(max_component(s.settings.ambient), 0.f);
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

TEST(ObjLoader, MtlEmissionCutOutsAndMissingFilesAreWarnings) {
  test::TempDir dir;
  dir.write("m.mtl",
            "newmtl glow\nKd 0.5 0.5 0.5\nKe 2 1 0\n"
            "newmtl leaf\nKd 0 1 0\nmap_d leaf.png\nmap_Kd nowhere.png\n"
            "newmtl veil\nKd 1 1 1\nd 0.25\n");
  const std::string obj = dir.write(
      "a.obj",
      "mtllib m.mtl\nmtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
      "usemtl glow\nf 1/1 2/2 3/3\nusemtl leaf\nf 1/1 2/2 3/3\nusemtl veil\nf 1/1 2/2 3/3\n");
  // map_d's image exists, map_Kd's does not.
  std::vector<float> px(16, 1.f);
  write_raw_image(dir.file("leaf.png"), 2, 2, 4, px, {"R", "G", "B", "A"});
  const Scene s = load_scene(obj);
  auto material = [&](uint32_t tri) -> const Material& {
    return s.materials[s.geometry.tri_material[tri]];
  };
  EXPECT_FLOAT_EQ(material(0).emission.r, 2.f);
  EXPECT_FLOAT_EQ(material(0).emission.g, 1.f);
  EXPECT_EQ(material(1).alpha_mode, AlphaMode::kMask);
  EXPECT_GE(material(1).alpha_texture, 0);
  EXPECT_EQ(material(1).diffuse_texture, -1);
  EXPECT_EQ(material(1).diffuse, Color(1.f, 0.f, 1.f));  // the placeholder for a missing image
  EXPECT_EQ(material(2).alpha_mode, AlphaMode::kBlend);
  EXPECT_FLOAT_EQ(material(2).alpha, 0.25f);
  int gone = 0, nowhere = 0;
  for (const std::string& w : s.warnings.messages) {
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;
    EXPECT_EQ(w.rfind(obj, 0), 0u) << "prefixed with the file: " << w;
    gone += w.find("gone.mtl") != std::string::npos;
    nowhere += w.find("nowhere.png") != std::string::npos;
  }
  EXPECT_EQ(gone, 1);
  EXPECT_EQ(nowhere, 1);
}

TEST(ObjLoader, ConcavePolygonsAreEarClipped) {
  test::TempDir dir;
  // An L in z = 0 written from corner (2, 1): its fan would cover the notch
  // (x, y in (1, 2)) with a triangle wound backwards.
  const std::string obj =
      dir.write("l.obj", "v 1 1 0\nv 2 1 0\nv 2 0 0\nv 0 0 0\nv 0 2 0\nv 1 2 0\nf 2 1 6 5 4 3\n");
  const Scene s = load_scene(obj);
  ASSERT_EQ(s.geometry.triangle_count(), 4u);
  double area = 0;
  for (const glm::uvec3& t : s.geometry.tri_indices) {
    const DVec3 a(s.geometry.positions[t.x]), b(s.geometry.positions[t.y]),
        c(s.geometry.positions[t.z]);
    const double z = glm::cross(b - a, c - a).z;
    EXPECT_GT(z, 0.0);  // counter-clockwise, as written
    area += 0.5 * z;
  }
  EXPECT_NEAR(area, 3.0, 1e-5);
}

}  // namespace
}  // namespace whitted
