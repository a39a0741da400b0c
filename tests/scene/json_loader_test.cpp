#include "scene/io/load.h"

#include "test_util.h"

#include <gtest/gtest.h>

namespace whitted {
namespace {

const std::string kCamera =
    R"("camera": {"type": "perspective", "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40})";

std::string scene_with(const std::string& rest) {
  return "{" + kCamera + (rest.empty() ? "" : ", " + rest) + "}";
}

/// Loads and expects an InputError whose message holds every fragment.
void expect_error(const std::string& json, std::initializer_list<std::string> fragments) {
  test::TempDir dir;
  const std::string path = dir.write("bad.json", json);
  try {
    load_scene(path);
    ADD_FAILURE() << "no error for: " << json;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    for (const std::string& f : fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

TEST(JsonLoaderErrors, MissingAndEmptyFiles) {
  test::TempDir dir;
  EXPECT_THROW(load_scene(dir.file("nope.json")), InputError);
  expect_error("", {"empty file"});
  expect_error("  \n ", {"empty file"});
}

TEST(JsonLoaderErrors, SyntaxErrorsGiveLineAndColumn) {
  expect_error("{\n  \"camera\": {\n    \"eye\": [0, 0,,\n", {":3:", "invalid JSON"});
  expect_error(R"({"camera": )", {":1:", "invalid JSON"});
  expect_error(R"({"camera": {"type": "perspective", "eye": [NaN, 0, 0]}})", {"invalid JSON"});
}

TEST(JsonLoaderErrors, SchemaViolationsNameTheJsonPointer) {
  expect_error(
      scene_with(R"("objects": [{"type": "sphere", "center": [0,0,0], "radius": 1, "colr": 1}])"),
      {"/objects/0/colr", "unknown key 'colr'"});
  expect_error(scene_with(R"("objects": [{"type": "sphere", "center": [0,0,0], "radius": -2}])"),
               {"/objects/0/radius", "positive"});
  expect_error(scene_with(R"("objects": [{"type": "sphere", "center": [0,"a",0], "radius": 1}])"),
               {"/objects/0/center/1", "expected a number"});
  expect_error(scene_with(R"("objects": [{"type": "sphere", "center": [0,0,1e999], "radius": 1}])"),
               {":1:", "1e999", "finite"});
  expect_error(
      scene_with(
          R"("objects": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "gold"}])"),
      {"/objects/0/material", "unknown material 'gold'"});
  expect_error(scene_with(R"("materials": {"m": {"diffuse": 0.5}})"),
               {"/materials/m/diffuse", "RGB"});
  expect_error(scene_with(R"("lights": [{"type": "point"}])"), {"/lights/0", "position"});
  expect_error(scene_with(R"("objects": [{"type": "torus"}])"),
               {"/objects/0/type", "unknown object type"});
  expect_error(scene_with(R"("objects": {"type": "sphere"})"), {"/objects", "expected an array"});
  expect_error(scene_with(R"("render": {"max_depth": 2.5})"), {"/render/max_depth", "integer"});
  expect_error(
      scene_with(
          R"("objects": [{"type": "mesh", "positions": [0,0,0, 1,0,0, 0,1,0], "indices": [0,1,3]}])"),
      {"/objects/0/indices/2", "[0, 2]"});
  expect_error(R"({"objects": []})", {"missing required key 'camera'"});
}

TEST(JsonLoaderErrors, DuplicateKeysAreErrorsAtTheirPointer) {
  // nlohmann::json would keep the last value: the second "objects" drops the scene.
  expect_error(scene_with(R"("objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}],
                               "objects": [])"),
               {": /objects: duplicate key 'objects'"});
  expect_error(scene_with(R"("materials": {"m": {"diffuse": [1, 1, 1], "diffuse": [0, 0, 0]}})"),
               {"/materials/m/diffuse: duplicate key"});
  expect_error(scene_with(R"("objects": [{"type": "sphere"}, {"type": "sphere", "radius": 1,
                               "radius": 2}])"),
               {"/objects/1/radius: duplicate key"});
}

TEST(JsonLoaderErrors, ColoursMustFitAFloat) {
  expect_error(scene_with(R"("materials": {"m": {"diffuse": [1e39, 0, 0]}})"),
               {"/materials/m/diffuse/0", "a float can hold"});
}

TEST(JsonLoaderErrors, DegenerateCamerasAndImages) {
  expect_error(
      R"({"camera": {"type": "perspective", "eye": [0,0,5], "look_at": [0,0,0], "up": [0,0,1]}})",
      {"/camera/up", "parallel"});
  expect_error(R"({"camera": {"type": "perspective", "eye": [0,0,5], "look_at": [0,0,5]}})",
               {"/camera/look_at"});
  expect_error(
      R"({"camera": {"type": "perspective", "eye": [0,0,5], "look_at": [0,0,0], "fov_y_deg": 180}})",
      {"/camera/fov_y_deg"});
  expect_error(scene_with(R"("image": {"width": 0, "height": 10})"), {"/image/width"});
  expect_error(scene_with(R"("image": {"width": 1000000, "height": 1000000})"), {"/image/width"});
  expect_error(scene_with(R"("image": {"width": 60000, "height": 60000})"),
               {"/image", "more than the limit film-mb=4096"});
}

TEST(JsonLoader, DefaultsFollowTheFormat) {
  Scene s =
      test::load_scene_text(scene_with(R"("materials": {"m": {"diffuse": [0.1, 0.2, 0.3]}})"));
  EXPECT_EQ(s.image.width, 640);
  EXPECT_EQ(s.image.height, 480);
  EXPECT_EQ(s.settings.max_depth, 5);
  EXPECT_EQ(s.settings.spp, 1);
  EXPECT_EQ(s.settings.ambient, Color(0.f));
  EXPECT_TRUE(s.lights.empty()) << "a JSON scene never gets a default light";
  const Material& m = s.materials.back();
  EXPECT_EQ(m.ambient, m.diffuse) << "ambient defaults to the diffuse colour";
  EXPECT_FLOAT_EQ(m.shininess, 32.f);
  EXPECT_FLOAT_EQ(m.ior, 1.5f);
}

TEST(JsonLoader, TransformsApplyScaleThenRotateThenTranslate) {
  Scene s = test::load_scene_text(scene_with(R"("objects": [
    {"type": "sphere", "center": [1, 0, 0], "radius": 1, "transform": {"scale": 2, "rotate_deg": [0, 0, 90], "translate": [0, 0, -3]}},
    {"type": "sphere", "center": [0, 0, 0], "radius": 1, "transform": {"scale": [1, 2, 1]}},
    {"type": "sphere", "center": [0, 0, 0], "radius": 1, "transform": {"matrix": [1,0,0,4, 0,1,0,5, 0,0,1,6, 0,0,0,1]}}])"));
  const Geometry& g = s.geometry;
  ASSERT_EQ(g.sphere_radius.size(), 2u);
  // (1,0,0) scaled to (2,0,0), rotated about z to (0,2,0), moved to (0,2,-3); the eye is at z = 5.
  DVec3 c = DVec3(g.sphere_centre[0]) + s.origin;
  EXPECT_NEAR(c.x, 0, 1e-6);
  EXPECT_NEAR(c.y, 2, 1e-6);
  EXPECT_NEAR(c.z, -3, 1e-6);
  EXPECT_FLOAT_EQ(g.sphere_radius[0], 2.f);
  EXPECT_EQ(g.quadrics.size(), 1u) << "a non-uniformly scaled sphere is an ellipsoid";
  DVec3 m = DVec3(g.sphere_centre[1]) + s.origin;
  EXPECT_NEAR(m.x, 4, 1e-6);
  EXPECT_NEAR(m.y, 5, 1e-6);
  EXPECT_NEAR(m.z, 6, 1e-6);
}

TEST(JsonLoader, MirroringTransformKeepsTriangleNormalsOutward) {
  Scene s = test::load_scene_text(scene_with(R"("objects": [
    {"type": "triangle", "vertices": [[0,0,0],[1,0,0],[0,1,0]], "transform": {"scale": [-1, 1, 1]}}])"));
  const Geometry& g = s.geometry;
  glm::uvec3 t = g.tri_indices[0];
  Vec3 n = glm::cross(g.positions[t.y] - g.positions[t.x], g.positions[t.z] - g.positions[t.x]);
  EXPECT_GT(n.z, 0.f) << "the unmirrored triangle faces +z; so must the mirrored one";
}

TEST(JsonLoader, FloatingOriginMakesFarScenesMatchNearOnes) {
  auto at = [](double offset) {
    std::string o = std::to_string(offset);
    return test::load_scene_text(
        "{\"camera\": {\"type\": \"perspective\", \"eye\": [" + o + ", 0, 5], \"look_at\": [" + o +
        ", 0, 0]}, \"objects\": [{\"type\": \"sphere\", \"center\": [" + o +
        ", 0.123456, 0], \"radius\": 0.5}, {\"type\": \"triangle\", \"vertices\": [[" + o +
        ", 0, 0], [" + o + ", 1e-3, 0], [" + o + ", 0, 1e-3]]}]}");
  };
  Scene near = at(0.0), far = at(1e7);
  EXPECT_EQ(near.geometry.sphere_centre[0], far.geometry.sphere_centre[0]);
  EXPECT_EQ(near.geometry.positions, far.geometry.positions);
}

TEST(JsonLoader, IncludesBringObjectsAndLightsButNotSettings) {
  test::TempDir dir;
  dir.write("part.json", R"({"camera": {"type": "perspective", "eye": [9,9,9], "look_at": [0,0,0]},
    "render": {"max_depth": 1}, "materials": {"red": {"diffuse": [1, 0, 0]}},
    "lights": [{"type": "point", "position": [0, 1, 0]}],
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "red"}]})");
  const std::string main = dir.write("main.json", scene_with(R"("objects": [
    {"type": "include", "file": "part.json", "transform": {"translate": [0, 0, -2]}}])"));
  Scene s = load_scene(main);
  EXPECT_EQ(s.settings.max_depth, 5) << "included render settings are ignored";
  ASSERT_EQ(s.geometry.sphere_radius.size(), 1u);
  EXPECT_NEAR(s.geometry.sphere_centre[0].z + s.origin.z, -2.0, 1e-6);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_NEAR(s.lights[0].position.y + s.origin.y, 1.0, 1e-6);
  EXPECT_EQ(s.materials[s.geometry.sphere_material[0]].diffuse, Color(1, 0, 0));
}

TEST(JsonLoader, IncludeCyclesAndMissingIncludesAreErrors) {
  test::TempDir dir;
  dir.write("a.json", R"({"objects": [{"type": "include", "file": "b.json"}]})");
  dir.write("b.json", R"({"objects": [{"type": "include", "file": "a.json"}]})");
  const std::string main =
      dir.write("main.json", scene_with(R"("objects": [{"type": "include", "file": "a.json"}])"));
  try {
    load_scene(main);
    ADD_FAILURE() << "cycle not detected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("include cycle"), std::string::npos) << e.what();
  }
  const std::string missing =
      dir.write("m.json", scene_with(R"("objects": [{"type": "include", "file": "none.json"}])"));
  try {
    load_scene(missing);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.json"), std::string::npos) << e.what();
  }
}

TEST(JsonLoader, EveryShapeOfTheFormatLoads) {
  Scene s = test::load_scene_text(scene_with(R"("objects": [
    {"type": "plane", "point": [0, -1, 0], "normal": [0, 2, 0]},
    {"type": "mesh", "positions": [0,0,0, 1,0,0, 0,1,0, 1,1,0], "indices": [0,1,2, 1,3,2], "normals": [0,0,1, 0,0,1, 0,0,1, 0,0,1]},
    {"type": "quadric", "coefficients": [1,1,0, 0,0,0, 0,0,0, -1], "clip": {"min": [-1,-1,0], "max": [1,1,2]}},
    {"type": "quadric", "coefficients": [1,1,1, 0,0,0, 0,0,0, -1]},
    {"type": "ellipsoid", "center": [0,0,0], "radii": [1,2,3]},
    {"type": "cylinder", "base": [0,0,0], "axis": [0,2,0], "radius": 0.5, "capped": true},
    {"type": "cone", "base": [0,0,0], "axis": [0,2,0], "radius": 0.5, "capped": true},
    {"type": "paraboloid", "base": [0,0,0], "axis": [0,1,0], "radius": 0.5},
    {"type": "hyperboloid", "base": [0,0,0], "axis": [0,1,0], "radius": 0.3, "end_radius": 0.6, "capped": true}])"));
  const Geometry& g = s.geometry;
  EXPECT_EQ(g.plane_point.size(), 1u);
  EXPECT_FLOAT_EQ(glm::length(g.plane_normal[0]), 1.f);
  EXPECT_EQ(g.triangle_count(), 2u);
  EXPECT_EQ(g.vertex_normals.size(), 4u);
  EXPECT_EQ(g.open_quadrics.size(), 1u);
  // clipped quadric 1 + ellipsoid 1 + cylinder 3 + cone 2 + paraboloid 1 + hyperboloid 3
  EXPECT_EQ(g.quadrics.size(), 11u);
  for (const Aabb& b : g.quadric_box) EXPECT_TRUE(b.finite() && !b.empty());
}

}  // namespace
}  // namespace whitted
