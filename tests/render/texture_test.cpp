#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>

namespace whitted {
namespace {

/// A 2x2 image: red, green / blue, white (sRGB-encoded PNG of those linear values).
std::string write_quadrants(const test::TempDir& dir) {
  Film f(2, 2);
  f.set(0, 0, Color(1.f, 0.f, 0.f));
  f.set(1, 0, Color(0.f, 1.f, 0.f));
  f.set(0, 1, Color(0.f, 0.f, 1.f));
  f.set(1, 1, Color(1.f, 1.f, 1.f));
  const std::string path = dir.file("quadrants.png");
  write_image(path, f, ImageMetadata{});
  return path;
}

/// An orthographic view straight at a unit quad carrying `material_json`.
std::string quad_scene(const std::string& material_json) {
  return R"({"camera": {"type": "orthographic", "eye": [0.5, 0.5, 2], "look_at": [0.5, 0.5, 0],
             "height": 1.0},
  "image": {"width": 8, "height": 8},
  "materials": {"m": )" +
         material_json + R"(},
  "lights": [{"type": "directional", "direction": [0, 0, -1]}],
  "objects": [{"type": "mesh", "positions": [0,0,0, 1,0,0, 1,1,0, 0,1,0],
               "indices": [0,1,2, 0,2,3], "uvs": [0,0, 1,0, 1,1, 0,1], "material": "m"}]})";
}

Film render_film(const Scene& s, int threads = 0) {
  RenderOptions o;
  o.accel = "list";
  o.threads = threads;
  return render(s, o).film;
}

TEST(Texture, ImageOnAMeshFollowsItsUvsWithVUp) {
  test::TempDir dir;
  write_quadrants(dir);
  Scene s = load_scene(dir.write(
      "s.json", quad_scene(R"({"diffuse": [1,1,1], "diffuse_texture": {"file": "quadrants.png",
                              "filter": "nearest", "mipmap": false}})")));
  ASSERT_EQ(s.textures.size(), 1u);
  Film f = render_film(s);
  // v = 0 is the bottom of the image (OBJ convention): the top image row is at the top.
  const Color top_left = f.at(1, 1), top_right = f.at(6, 1);
  const Color bottom_left = f.at(1, 6), bottom_right = f.at(6, 6);
  EXPECT_GT(top_left.r, 0.9f);
  EXPECT_LT(top_left.g + top_left.b, 0.05f);
  EXPECT_GT(top_right.g, 0.9f);
  EXPECT_GT(bottom_left.b, 0.9f);
  EXPECT_GT(bottom_right.r + bottom_right.g + bottom_right.b, 2.7f);
}

TEST(Texture, UvTransformAndClampWrap) {
  test::TempDir dir;
  write_quadrants(dir);
  // Scale 0.5: the whole quad shows the image's lower-left quadrant (blue).
  Scene s = load_scene(dir.write(
      "s.json", quad_scene(R"({"diffuse_texture": {"file": "quadrants.png", "filter": "nearest",
                              "mipmap": false, "uv_scale": 0.5, "wrap": "clamp"}})")));
  Film f = render_film(s);
  for (int y : {1, 6})
    for (int x : {1, 6}) EXPECT_GT(f.at(x, y).b, 0.5f) << x << "," << y;
}

TEST(Texture, CheckerAlternatesCellsInUvAndWorldSpace) {
  test::TempDir dir;
  std::string uv = quad_scene(
      R"({"diffuse_checker": {"colors": [[1,1,1], [0,0,0]], "size": 0.5, "space": "uv"}})");
  // World space: the same quad moved to z = 0.25, inside one layer of cells
  // (a surface lying on a cell boundary would flip with rounding).
  std::string world =
      quad_scene(R"({"diffuse_checker": {"colors": [[1,1,1], [0,0,0]], "size": 0.5}})");
  world.replace(world.find(R"("material": "m"})"), 16,
                R"("material": "m", "transform": {"translate": [0, 0, 0.25]}})");
  for (const std::string& text : {uv, world}) {
    Film f = render_film(load_scene(dir.write("s.json", text)));
    // Cells of 0.5: [0, 0.5) x [0, 0.5) is even (first colour, times the default
    // diffuse 0.8), its neighbours odd.
    EXPECT_NEAR(f.at(1, 6).r, 0.8f, 1e-5f);
    EXPECT_LT(f.at(6, 6).r, 0.05f);
    EXPECT_LT(f.at(1, 1).r, 0.05f);
    EXPECT_NEAR(f.at(6, 1).r, 0.8f, 1e-5f);
  }
}

TEST(Texture, TexturedRenderIsTheSameForAnyThreadCount) {
  test::TempDir dir;
  write_quadrants(dir);
  Scene s = load_scene(dir.write("s.json", quad_scene(R"({"diffuse_texture": "quadrants.png"})")));
  s.image = {64, 64};
  const Film one = render_film(s, 1), two = render_film(s, 2);
  EXPECT_EQ(one.rgb, two.rgb);
}

TEST(Texture, MissingOrBadTexturesAreInputErrors) {
  test::TempDir dir;
  auto expect_error = [&](const std::string& material, const std::string& needle) {
    try {
      load_scene(dir.write("s.json", quad_scene(material)));
      ADD_FAILURE() << "expected an error for " << material;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"diffuse_texture": "nope.png"})", "/materials/m/diffuse_texture");
  write_quadrants(dir);
  expect_error(R"({"diffuse_texture": {"file": "quadrants.png", "wrap": "tile"}})",
               "/materials/m/diffuse_texture/wrap");
  expect_error(R"({"diffuse_checker": {"size": -1}})", "/materials/m/diffuse_checker/size");
  expect_error(R"({"diffuse_texture": "quadrants.png", "diffuse_checker": {}})", "not both");
  // A file that exists but is not an image: caught when the render opens it, exit 2.
  dir.write("fake.png", "not a png");
  const std::string scene =
      dir.write("fake.json", quad_scene(R"({"diffuse_texture": "fake.png"})"));
  test::AppRun r = test::run_whitted({"render", scene, "-o", dir.file("out.png"), "-q"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("fake.png"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.png")));
}

TEST(Texture, ObjMapKdWithTextureCoordinates) {
  test::TempDir dir;
  write_quadrants(dir);
  dir.write("q.mtl", "newmtl t\nKd 1 1 1\nmap_Kd -s 2 2 1 quadrants.png\n");
  const std::string obj =
      dir.write("q.obj",
                "mtllib q.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl t\nf 1/1 2/2 3/3 4/4\n");
  Scene s = load_scene(obj);
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_FLOAT_EQ(s.textures[0].uv_matrix[0][0], 2.f);
  ASSERT_EQ(s.geometry.vertex_uvs.size(), 4u);
  // Here every vertex's texture coordinates equal its x, y.
  for (size_t i = 0; i < 4; ++i) {
    const DVec3 p = DVec3(s.geometry.positions[i]) + s.origin;
    EXPECT_NEAR(s.geometry.vertex_uvs[i].x, p.x, 1e-6) << i;
    EXPECT_NEAR(s.geometry.vertex_uvs[i].y, p.y, 1e-6) << i;
  }
  EXPECT_GE(s.materials[s.geometry.tri_material[0]].diffuse_texture, 0);
  // A missing image is a warning, and the material shows the placeholder magenta.
  dir.write("q.mtl", "newmtl t\nKd 1 1 1\nmap_Kd gone.png\n");
  const Scene missing = load_scene(obj);
  const Material& m = missing.materials[missing.geometry.tri_material[0]];
  EXPECT_EQ(m.diffuse_texture, -1);
  EXPECT_EQ(m.diffuse, Color(1.f, 0.f, 1.f));
  ASSERT_FALSE(missing.warnings.messages.empty());
  bool named = false;
  for (const std::string& w : missing.warnings.messages)
    named = named || w.find("gone.png") != std::string::npos;
  EXPECT_TRUE(named);
}

}  // namespace
}  // namespace whitted
