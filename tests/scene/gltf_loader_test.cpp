#include "scene/io/gltf_loader.h"

#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace whitted {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

using test::base64;

template <class T>
void append(std::string& buf, const std::vector<T>& v) {
  const size_t at = buf.size();
  buf.resize(at + v.size() * sizeof(T));
  std::memcpy(buf.data() + at, v.data(), v.size() * sizeof(T));
}

/// A glTF document with one triangle-pair mesh (a unit quad in z = 0, normals +z,
/// uvs) in an embedded buffer: accessors 0 positions, 1 normals, 2 uvs, 3 indices.
json quad_document() {
  std::string buf;
  append(buf, std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  append(buf, std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
  append(buf, std::vector<float>{0, 1, 1, 1, 1, 0, 0, 0});
  append(buf, std::vector<uint16_t>{0, 1, 2, 0, 2, 3});
  json d;
  d["asset"] = {{"version", "2.0"}};
  d["buffers"] = json::array({{{"byteLength", buf.size()},
                               {"uri", "data:application/octet-stream;base64," + base64(buf)}}});
  d["bufferViews"] = json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                                  {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 48}},
                                  {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 32}},
                                  {{"buffer", 0}, {"byteOffset", 128}, {"byteLength", 12}}});
  d["accessors"] =
      json::array({{{"bufferView", 0},
                    {"componentType", 5126},
                    {"count", 4},
                    {"type", "VEC3"},
                    {"min", {0, 0, 0}},
                    {"max", {1, 1, 0}}},
                   {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
                   {{"bufferView", 2}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
                   {{"bufferView", 3}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}});
  d["meshes"] = json::array(
      {{{"primitives",
         json::array({{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}},
                       {"indices", 3}}})}}});
  d["nodes"] = json::array({{{"mesh", 0}}});
  d["scenes"] = json::array({{{"nodes", {0}}}});
  d["scene"] = 0;
  return d;
}

Scene load_doc(const test::TempDir& dir, const json& d, const LoadOptions& o = {}) {
  return load_scene(dir.write("s.gltf", d.dump()), o);
}

DVec3 world_position(const Scene& s, size_t i) {
  return DVec3(s.geometry.positions[i]) + s.origin;
}

TEST(GltfMaterial, OpaqueDielectricIsDiffuseWithAFaintMirror) {
  GltfMaterialParams p;
  p.base_color = Color(0.8f, 0.4f, 0.2f);
  p.metallic = 0.f;
  p.roughness = 0.5f;
  Material m = classify_gltf_material(p);
  EXPECT_FLOAT_EQ(m.diffuse.r, 0.8f);
  EXPECT_FLOAT_EQ(m.diffuse.g, 0.4f);
  EXPECT_NEAR(m.specular.r, 0.04f, 1e-6f);  // F0 of ior 1.5
  EXPECT_NEAR(m.reflective.r, 0.04f * 0.25f, 1e-6f);
  EXPECT_FALSE(m.is_transmissive());
  EXPECT_EQ(m.specular_model, SpecularModel::kBlinn);
  // Rougher means a broader highlight.
  p.roughness = 0.9f;
  EXPECT_LT(classify_gltf_material(p).shininess, m.shininess);
}

TEST(GltfMaterial, SmoothMetalIsATintedMirror) {
  GltfMaterialParams p;
  p.base_color = Color(1.f, 0.8f, 0.3f);
  p.metallic = 1.f;
  p.roughness = 0.f;
  Material m = classify_gltf_material(p);
  EXPECT_FLOAT_EQ(m.diffuse.r, 0.f);
  EXPECT_FLOAT_EQ(m.reflective.g, 0.8f);
  // metallic = 1 is opaque whatever transmission says.
  p.transmission = 1.f;
  EXPECT_FALSE(classify_gltf_material(p).is_transmissive());
}

TEST(GltfMaterial, TransmissionWithoutVolumeIsThinWalled) {
  GltfMaterialParams p;
  p.base_color = Color(0.9f, 0.5f, 0.5f);
  p.metallic = 0.f;
  p.roughness = 0.f;
  p.transmission = 1.f;
  Material m = classify_gltf_material(p);
  EXPECT_TRUE(m.thin_walled);
  EXPECT_TRUE(m.fresnel);
  EXPECT_FLOAT_EQ(m.transmissive.g, 0.5f);  // tinted by baseColor
  EXPECT_FLOAT_EQ(m.diffuse.r, 0.f);
  EXPECT_FLOAT_EQ(m.ior, 1.5f);
  EXPECT_FLOAT_EQ(max_component(m.absorption), 0.f);
}

TEST(GltfMaterial, TransmissionWithVolumeRefractsAndAbsorbs) {
  GltfMaterialParams p;
  p.metallic = 0.f;
  p.roughness = 0.f;
  p.transmission = 1.f;
  p.thickness = 1.f;
  p.ior = 1.33f;
  p.attenuation_color = Color(0.5f, 1.f, 0.25f);
  p.attenuation_distance = 2.f;
  Material m = classify_gltf_material(p);
  EXPECT_FALSE(m.thin_walled);
  EXPECT_FLOAT_EQ(m.ior, 1.33f);
  // Beer-Lambert: after attenuationDistance the light is attenuationColor.
  EXPECT_NEAR(std::exp(-m.absorption.r * 2.f), 0.5f, 1e-6f);
  EXPECT_NEAR(m.absorption.g, 0.f, 1e-6f);
  EXPECT_NEAR(std::exp(-m.absorption.b * 2.f), 0.25f, 1e-6f);
}

TEST(GltfLoader, NestedNodeTransformsPlaceTheMesh) {
  test::TempDir dir;
  json d = quad_document();
  // Root: translate (10, 0, 0) and scale 2; child: rotate 90 degrees about z by a matrix.
  d["nodes"] =
      json::array({{{"children", {1}}, {"translation", {10, 0, 0}}, {"scale", {2, 2, 2}}},
                   {{"matrix", {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1}}, {"mesh", 0}}});
  Scene s = load_doc(dir, d);
  ASSERT_EQ(s.geometry.triangle_count(), 2u);
  // Vertex (1, 0, 0): rotated to (0, 1, 0), moved to (0, 1, 5), scaled and translated.
  const DVec3 p1 = world_position(s, 1);
  EXPECT_NEAR(p1.x, 10.0, 1e-5);
  EXPECT_NEAR(p1.y, 2.0, 1e-5);
  EXPECT_NEAR(p1.z, 10.0, 1e-5);
  ASSERT_EQ(s.geometry.vertex_normals.size(), 4u);
  EXPECT_NEAR(s.geometry.vertex_normals[0].z, 1.f, 1e-6f);
  ASSERT_EQ(s.geometry.vertex_uvs.size(), 4u);
  EXPECT_FLOAT_EQ(s.geometry.vertex_uvs[2].x, 1.f);
  EXPECT_FLOAT_EQ(s.geometry.vertex_uvs[2].y, 0.f);
}

TEST(GltfLoader, NonIndexedAndStripPrimitives) {
  test::TempDir dir;
  json d = quad_document();
  json strip = {{"attributes", {{"POSITION", 0}}}, {"mode", 5}};
  json list = {{"attributes", {{"POSITION", 0}}}};  // 4 vertices: not a whole triangle list
  d["meshes"][0]["primitives"] = json::array({strip});
  Scene s = load_doc(dir, d);
  EXPECT_EQ(s.geometry.triangle_count(), 2u);  // a strip of 4 vertices
  d["meshes"][0]["primitives"] = json::array({list});
  try {
    load_doc(dir, d);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/meshes/0/primitives/0"), std::string::npos) << e.what();
  }
}

TEST(GltfLoader, CamerasBySelectionAndDefaultFraming) {
  test::TempDir dir;
  json d = quad_document();
  d["cameras"] = json::array(
      {{{"type", "perspective"},
        {"name", "wide"},
        {"perspective", {{"yfov", 1.0}, {"znear", 0.1}, {"aspectRatio", 2.0}}}},
       {{"type", "orthographic"},
        {"name", "plan"},
        {"orthographic", {{"xmag", 3.0}, {"ymag", 1.5}, {"znear", 0.1}, {"zfar", 100}}}}});
  d["nodes"] = json::array({{{"mesh", 0}},
                            {{"camera", 0}, {"name", "cam-a"}, {"translation", {0.5, 0.5, 4}}},
                            {{"camera", 1}, {"name", "cam-b"}, {"translation", {0.5, 0.5, 9}}}});
  d["scenes"][0]["nodes"] = {0, 1, 2};
  Scene a = load_doc(dir, d);
  EXPECT_EQ(a.camera.type, CameraType::kPerspective);
  EXPECT_NEAR(a.camera.fov_y_deg, 1.0 * 180.0 / kPi, 1e-4);
  EXPECT_NEAR(a.origin.z, 4.0, 1e-9);  // the eye is the floating origin
  EXPECT_NEAR(a.camera.forward.z, -1.f, 1e-6f);
  EXPECT_EQ(a.image.width, 960);  // aspectRatio 2 at 480 rows
  LoadOptions by_name;
  by_name.camera = "plan";
  Scene b = load_doc(dir, d, by_name);
  EXPECT_EQ(b.camera.type, CameraType::kOrthographic);
  EXPECT_FLOAT_EQ(b.camera.ortho_height, 3.f);
  LoadOptions by_index;
  by_index.camera = "1";
  EXPECT_NEAR(load_doc(dir, d, by_index).origin.z, 9.0, 1e-9);
  LoadOptions bad;
  bad.camera = "7";
  EXPECT_THROW(load_doc(dir, d, bad), InputError);
  // No camera: the default framing, with a warning.
  Scene none = load_doc(dir, quad_document());
  bool warned = false;
  for (const std::string& w : none.warnings.messages)
    warned |= w.find("no camera") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(GltfLoader, PunctualLightsFollowTheSpec) {
  test::TempDir dir;
  json d = quad_document();
  d["extensionsUsed"] = {"KHR_lights_punctual"};
  d["extensions"]["KHR_lights_punctual"]["lights"] = json::array(
      {{{"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 10.0}, {"range", 4.0}},
       {{"type", "spot"}, {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.5}}}},
       {{"type", "directional"}, {"intensity", 2.0}}});
  d["nodes"] = json::array(
      {{{"mesh", 0}},
       {{"translation", {1, 2, 3}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
       {{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}},
       // Rotated -90 degrees about x: local -z becomes world -y (pointing down).
       {{"rotation", {-0.70710678, 0, 0, 0.70710678}},
        {"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}}});
  d["scenes"][0]["nodes"] = {0, 1, 2, 3};
  Scene s = load_doc(dir, d);
  ASSERT_EQ(s.lights.size(), 3u);
  const Light& point = s.lights[0];
  EXPECT_EQ(point.type, LightType::kPoint);
  EXPECT_NEAR(point.radiance.g, 10.f * 0.5f / kPi, 1e-5f);  // candela through the 1/pi
  EXPECT_EQ(point.attenuation, Vec3(0.f, 0.f, 1.f));        // inverse square
  EXPECT_FLOAT_EQ(point.range, 4.f);
  EXPECT_NEAR(DVec3(point.position).x + s.origin.x, 1.0, 1e-5);
  const Light& spot = s.lights[1];
  EXPECT_EQ(spot.type, LightType::kSpot);
  EXPECT_EQ(spot.spot_falloff, SpotFalloff::kLinearSquared);
  EXPECT_NEAR(spot.cos_inner, std::cos(0.2f), 1e-6f);
  EXPECT_NEAR(spot.cos_outer, std::cos(0.5f), 1e-6f);
  EXPECT_NEAR(spot.direction.z, -1.f, 1e-6f);
  const Light& sun = s.lights[2];
  EXPECT_EQ(sun.type, LightType::kDirectional);
  EXPECT_NEAR(sun.direction.y, -1.f, 1e-5f);
  // A file without lights gets the default headlight and key light, with a warning.
  Scene dark = load_doc(dir, quad_document());
  EXPECT_EQ(dark.lights.size(), 2u);
}

TEST(GltfLoader, MaterialsAndUnsupportedExtensions) {
  test::TempDir dir;
  json d = quad_document();
  d["extensionsUsed"] = {"KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_ior",
                         "KHR_materials_sheen"};
  d["materials"] = json::array(
      {{{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 0.0}}},
        {"extensions",
         {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
          {"KHR_materials_ior", {{"ior", 1.7}}},
          {"KHR_materials_volume",
           {{"thicknessFactor", 0.5},
            {"attenuationColor", {0.5, 0.5, 0.5}},
            {"attenuationDistance", 1.0}}}}}}});
  d["meshes"][0]["primitives"][0]["material"] = 0;
  Scene s = load_doc(dir, d);
  const Material& m = s.materials[s.geometry.tri_material[0]];
  EXPECT_TRUE(m.is_transmissive());
  EXPECT_FALSE(m.thin_walled);
  EXPECT_FLOAT_EQ(m.ior, 1.7f);
  EXPECT_NEAR(m.absorption.r, std::log(2.f), 1e-5f);
  int sheen = 0;
  for (const std::string& w : s.warnings.messages)
    sheen += w.find("KHR_materials_sheen") != std::string::npos;
  EXPECT_EQ(sheen, 1);
  // A required extension we cannot honour is an error, not a wrong picture.
  d["extensionsRequired"] = {"KHR_materials_pbrSpecularGlossiness"};
  EXPECT_THROW(load_doc(dir, d), InputError);
}

TEST(GltfLoader, EmbeddedBaseColourTextureReachesThePixels) {
  test::TempDir dir;
  // A 2x1 PNG: left half pure red, right half pure blue.
  Film tex(2, 1);
  tex.set(0, 0, Color(1.f, 0.f, 0.f));
  tex.set(1, 0, Color(0.f, 0.f, 1.f));
  const std::string png = dir.file("tex.png");
  write_image(png, tex, ImageMetadata{});
  const std::string bytes = read_file(png);
  json d = quad_document();
  d["images"] = json::array({{{"uri", "data:image/png;base64," + base64(bytes)}}});
  d["samplers"] = json::array({{{"magFilter", 9728}, {"minFilter", 9728}}});
  d["textures"] = json::array({{{"source", 0}, {"sampler", 0}}});
  d["materials"] = json::array({{{"pbrMetallicRoughness",
                                  {{"baseColorTexture", {{"index", 0}}},
                                   {"metallicFactor", 0.0},
                                   {"roughnessFactor", 1.0}}}}});
  d["meshes"][0]["primitives"][0]["material"] = 0;
  d["cameras"] = json::array(
      {{{"type", "orthographic"},
        {"orthographic", {{"xmag", 0.5}, {"ymag", 0.5}, {"znear", 0.1}, {"zfar", 10}}}}});
  d["nodes"] = json::array({{{"mesh", 0}}, {{"camera", 0}, {"translation", {0.5, 0.5, 2}}}});
  d["scenes"][0]["nodes"] = {0, 1};
  d["extensionsUsed"] = {"KHR_lights_punctual"};
  d["extensions"]["KHR_lights_punctual"]["lights"] =
      json::array({{{"type", "directional"}, {"intensity", kPi}}});
  d["nodes"].push_back({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  d["scenes"][0]["nodes"].push_back(2);
  Scene s = load_doc(dir, d);
  s.image = {8, 8};
  ASSERT_EQ(s.textures.size(), 1u);
  RenderOptions o;
  o.accel = "list";
  RenderResult r = render(s, o);
  const Color left = r.film.at(1, 4), right = r.film.at(6, 4);
  EXPECT_GT(left.r, 0.5f);
  EXPECT_LT(left.b, 0.05f);
  EXPECT_GT(right.b, 0.5f);
  EXPECT_LT(right.r, 0.05f);
}

TEST(GltfLoader, BadFilesGiveTheFileAndPointer) {
  test::TempDir dir;
  auto expect_error = [&](const json& d, const std::string& needle) {
    try {
      load_doc(dir, d);
      ADD_FAILURE() << "expected an error mentioning " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("s.gltf"), std::string::npos) << e.what();
    }
  };
  json d = quad_document();
  d["accessors"][0]["count"] = 400;  // runs past its buffer view
  expect_error(d, "/accessors/0");
  d = quad_document();
  d["accessors"][0]["count"] = 2000000000;  // a lying count is refused before any allocation
  expect_error(d, "/accessors/0");
  d = quad_document();
  d["accessors"][0].erase("bufferView");  // all zeros, and far too many of them
  d["accessors"][0]["count"] = 100000000;
  expect_error(d, "/accessors/0/count");
  d = quad_document();
  d["bufferViews"][3]["byteLength"] = 4000;
  expect_error(d, "/bufferViews/3");
  d = quad_document();
  d["nodes"] = json::array({{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}});
  expect_error(d, "cycle");
  d = quad_document();
  d["meshes"][0]["primitives"][0]["material"] = 5;
  expect_error(d, "/meshes/0/primitives/0/material");
  d = quad_document();
  d["buffers"][0]["uri"] = "missing.bin";
  expect_error(d, "missing.bin");
  d = quad_document();
  d["images"] = json::array({{{"uri", "nowhere.png"}}});
  d["textures"] = json::array({{{"source", 0}}});
  d["materials"] =
      json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
  d["meshes"][0]["primitives"][0]["material"] = 0;
  expect_error(d, "nowhere.png");
  EXPECT_THROW(load_scene(dir.write("empty.gltf", "")), InputError);
  EXPECT_THROW(load_scene(dir.write("bad.gltf", "{\"asset\": ")), InputError);
}

TEST(GltfLoader, TruncatedAndCorruptBinaryFilesAreRejected) {
  test::TempDir dir;
  const std::string json_text = quad_document().dump();
  std::string chunk = json_text;
  while (chunk.size() % 4) chunk += ' ';
  auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string good = "glTF" + u32(2) + u32(static_cast<uint32_t>(12 + 8 + chunk.size())) +
                           u32(static_cast<uint32_t>(chunk.size())) + "JSON" + chunk;
  {
    std::ofstream(dir.file("good.glb"), std::ios::binary) << good;
    EXPECT_EQ(load_scene(dir.file("good.glb")).geometry.triangle_count(), 2u);
  }
  std::string wrong_chunk = good;
  const uint32_t huge = 0x7fffff00u;
  std::memcpy(wrong_chunk.data() + 12, &huge, 4);
  std::ofstream(dir.file("chunk.glb"), std::ios::binary) << wrong_chunk;
  EXPECT_THROW(load_scene(dir.file("chunk.glb")), InputError);
  std::ofstream(dir.file("short.glb"), std::ios::binary) << good.substr(0, good.size() / 2);
  EXPECT_THROW(load_scene(dir.file("short.glb")), InputError);
  std::ofstream(dir.file("tiny.glb"), std::ios::binary) << "glTF";
  EXPECT_THROW(load_scene(dir.file("tiny.glb")), InputError);
}

TEST(GltfLoader, CommandLineExitsTwoAndWritesNothing) {
  test::TempDir dir;
  json d = quad_document();
  d["accessors"][3]["count"] = 600;
  const std::string scene = dir.write("bad.gltf", d.dump());
  const std::string out = dir.file("out.png");
  test::AppRun r = test::run_whitted({"render", scene, "-o", out, "-q"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.gltf"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  test::AppRun cam = test::run_whitted(
      {"render", dir.write("ok.gltf", quad_document().dump()), "-o", out, "--camera", "x", "-q"});
  EXPECT_EQ(cam.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(GltfLoader, SharedDragonHasTheDocumentedTriangleCountAndBounds) {
  const std::string path = test::source_path("../shared/scenes/meshes/dragon-attenuation.glb");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared meshes not present";
  Scene s = load_scene(path);
  EXPECT_EQ(s.geometry.triangle_count(), 91216u);  // ../shared/scenes/meshes/README.md
  DVec3 lo(INFINITY), hi(-INFINITY);
  for (size_t i = 0; i < s.geometry.positions.size(); ++i) {
    lo = glm::min(lo, world_position(s, i));
    hi = glm::max(hi, world_position(s, i));
  }
  EXPECT_NEAR(lo.x, -1.76168, 1e-4);
  EXPECT_NEAR(hi.y, 2.00996, 1e-4);
  EXPECT_NEAR(hi.z, 0.78783, 1e-4);
  const Material& m = s.materials[s.geometry.tri_material[0]];
  EXPECT_TRUE(m.is_transmissive());
  EXPECT_GT(m.absorption.b, m.absorption.r);  // amber: blue is absorbed fastest
}

/// quad_document() seen face-on by an orthographic camera (8 x 8 pixels, all on the
/// quad) and lit by a directional light of radiance 1 arriving at `light_deg`
/// from the normal, or by nothing when `light_deg` is negative.
json lit_quad_document(double light_deg) {
  json d = quad_document();
  d["cameras"] = json::array(
      {{{"type", "orthographic"},
        {"orthographic", {{"xmag", 0.4}, {"ymag", 0.4}, {"znear", 0.1}, {"zfar", 10}}}}});
  d["nodes"] = json::array({{{"mesh", 0}}, {{"camera", 0}, {"translation", {0.5, 0.5, 2}}}});
  d["scenes"][0]["nodes"] = {0, 1};
  if (light_deg >= 0) {
    const double h = light_deg * kPi / 360.0;
    d["extensionsUsed"] = {"KHR_lights_punctual"};
    d["extensions"]["KHR_lights_punctual"]["lights"] =
        json::array({{{"type", "directional"}, {"intensity", kPi}}});
    d["nodes"].push_back({{"rotation", {std::sin(h), 0, 0, std::cos(h)}},
                          {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    d["scenes"][0]["nodes"].push_back(2);
  }
  d["meshes"][0]["primitives"][0]["material"] = 0;
  return d;
}

/// A w x h RGBA PNG of one colour (8-bit values as given, no transfer curve).
std::string solid_png(const test::TempDir& dir, const std::string& name, glm::vec4 rgba, int w = 4,
                      int h = 4) {
  std::vector<float> px;
  for (int i = 0; i < w * h; ++i)
    for (int k = 0; k < 4; ++k) px.push_back(rgba[k]);
  const std::string path = dir.file(name);
  write_raw_image(path, w, h, 4, px, {"R", "G", "B", "A"});
  return path;
}

Color centre_pixel(Scene s) {
  s.image = {8, 8};
  RenderOptions o;
  o.accel = "list";
  return render(s, o).film.at(4, 4);
}

/// A material whose metallic and roughness come from a texture (G, B).
json textured_metal_document(const test::TempDir& dir, float metal) {
  json d = lit_quad_document(60);
  solid_png(dir, "mr.png", {0.f, 0.f, metal, 1.f});
  d["images"] = json::array({{{"uri", "mr.png"}}});
  d["textures"] = json::array({{{"source", 0}}});
  // metallicFactor left out: the spec's 1, which the texture scales.
  d["materials"] = json::array(
      {{{"pbrMetallicRoughness",
         {{"baseColorFactor", {1, 0, 0, 1}}, {"metallicRoughnessTexture", {{"index", 0}}}}}}});
  return d;
}

TEST(GltfPbr, MetallicRoughnessTextureDecidesPerHit) {
  test::TempDir dir;
  // Metal 0, roughness 0 from the texture: a red dielectric lit at 60 degrees
  // returns kd (n.l) = 0.5 in red; its faint mirror sees only black.
  const Color dielectric = centre_pixel(load_doc(dir, textured_metal_document(dir, 0.f)));
  EXPECT_NEAR(dielectric.r, 0.5f, 1e-3f);
  EXPECT_NEAR(dielectric.g, 0.f, 1e-3f);
  // Metal 1: no diffuse; a smooth mirror of nothing, its highlight far from the viewer.
  const Color metal = centre_pixel(load_doc(dir, textured_metal_document(dir, 1.f)));
  EXPECT_LT(metal.r, 0.01f);
}

TEST(GltfPbr, EmissionIsFactorTimesTextureTimesStrength) {
  test::TempDir dir;
  json d = lit_quad_document(-1);
  solid_png(dir, "e.png", {1.f, 1.f, 0.f, 1.f});
  d["images"] = json::array({{{"uri", "e.png"}}});
  d["textures"] = json::array({{{"source", 0}}});
  d["extensionsUsed"] = {"KHR_materials_emissive_strength"};
  d["materials"] = json::array(
      {{{"emissiveFactor", {0.25, 0.5, 1.0}},
        {"emissiveTexture", {{"index", 0}}},
        {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}}}}}});
  LoadOptions no_lights;
  no_lights.default_lights = false;
  const Color c = centre_pixel(load_doc(dir, d, no_lights));
  EXPECT_NEAR(c.r, 1.f, 1e-4f);  // 0.25 x 1 x 4
  EXPECT_NEAR(c.g, 2.f, 1e-4f);
  EXPECT_NEAR(c.b, 0.f, 1e-4f);  // the texture has no blue
}

TEST(GltfPbr, VertexColoursTintTheBaseColour) {
  test::TempDir dir;
  json d = lit_quad_document(0);
  std::string buf;
  append(buf, std::vector<float>{0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0});  // green everywhere
  d["buffers"].push_back(
      {{"byteLength", buf.size()}, {"uri", "data:application/octet-stream;base64," + base64(buf)}});
  d["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", 48}});
  d["accessors"].push_back(
      {{"bufferView", 4}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}});
  d["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = 4;
  d["materials"] = json::array(
      {{{"pbrMetallicRoughness", {{"baseColorFactor", {1, 0.5, 1, 1}}, {"metallicFactor", 0}}}}});
  const Color c = centre_pixel(load_doc(dir, d));
  EXPECT_GT(c.g, 0.45f);  // 0.5 x 1, plus a faint highlight
  EXPECT_LT(c.r, 0.1f);   // 1 x 0: only the grey highlight
  EXPECT_NEAR(c.r, c.b, 1e-5f);
}

TEST(GltfPbr, MaskCutsOutForCameraAndShadowRays) {
  test::TempDir dir;
  // Two quads: a cut-out one at z = 1 over an opaque one at z = 0, lit from above.
  auto scene_with_alpha = [&](double alpha) {
    json d = lit_quad_document(0);
    d["materials"] = json::array(
        {{{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 0}}}},
         {{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 1, alpha}}, {"metallicFactor", 0}}},
          {"alphaMode", "MASK"},
          {"alphaCutoff", 0.5}}});
    d["meshes"].push_back(d["meshes"][0]);
    d["meshes"][1]["primitives"][0]["material"] = 1;
    d["nodes"].push_back({{"mesh", 1}, {"translation", {0, 0, 1}}});
    d["scenes"][0]["nodes"].push_back(3);
    return load_doc(dir, d);
  };
  const Color solid = centre_pixel(scene_with_alpha(1.0));
  EXPECT_GT(solid.b, 0.9f);  // the blue quad in front
  EXPECT_LT(solid.r, 0.1f);
  const Color cut = centre_pixel(scene_with_alpha(0.2));
  // Through the cut-out to the white quad, which the light reaches through it too.
  EXPECT_GT(cut.r, 0.9f);
  EXPECT_GT(cut.b, 0.9f);
}

TEST(GltfPbr, BlendIsCoverageAndOneSidedMaterialsHideTheirBacks) {
  test::TempDir dir;
  json d = lit_quad_document(-1);
  d["materials"] = json::array({{{"emissiveFactor", {1, 1, 1}},
                                 {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 0.25}}}},
                                 {"alphaMode", "BLEND"}}});
  LoadOptions no_lights;
  no_lights.default_lights = false;
  // A quarter of the emission; the rest passes to the black background.
  EXPECT_NEAR(centre_pixel(load_doc(dir, d, no_lights)).g, 0.25f, 1e-4f);
  // Seen from behind, a one-sided (the default) quad is not there; a double-sided one is.
  d["materials"][0].erase("alphaMode");
  d["nodes"][1]["translation"] = {0.5, 0.5, -2};
  d["nodes"][1]["rotation"] = {0, 1, 0, 0};  // half a turn about y: looking along +z
  EXPECT_NEAR(centre_pixel(load_doc(dir, d, no_lights)).g, 0.f, 1e-6f);
  d["materials"][0]["doubleSided"] = true;
  EXPECT_NEAR(centre_pixel(load_doc(dir, d, no_lights)).g, 1.f, 1e-4f);
}

TEST(GltfPbr, TextureTransformRotatesAsGltfViewersDo) {
  test::TempDir dir;
  json d = lit_quad_document(0);
  solid_png(dir, "t.png", {1, 1, 1, 1});
  d["images"] = json::array({{{"uri", "t.png"}}});
  d["textures"] = json::array({{{"source", 0}}});
  d["extensionsUsed"] = {"KHR_texture_transform", "KHR_lights_punctual"};
  d["materials"] = json::array(
      {{{"pbrMetallicRoughness",
         {{"baseColorTexture",
           {{"index", 0},
            {"extensions",
             {{"KHR_texture_transform", {{"rotation", kPi / 2}, {"offset", {0.5, 0}}}}}}}}}}}});
  const Scene s = load_doc(dir, d);
  ASSERT_EQ(s.textures.size(), 1u);
  // KhronosGroup/glTF issue 1563: in glTF's v-down uv space a positive rotation
  // maps (u, v) to (c u + s v, -s u + c v): (1, 0) goes to (0, -1), then the offset.
  const glm::vec3 m = s.textures[0].uv_matrix * glm::vec3(1, 0, 1);
  EXPECT_NEAR(m.x, 0.5f, 1e-6f);
  EXPECT_NEAR(m.y, -1.f, 1e-6f);
}

TEST(GltfPbr, PercentEncodedImageUrisAreDecoded) {
  test::TempDir dir;
  json d = lit_quad_document(0);
  solid_png(dir, "a b.png", {0, 1, 0, 1});
  d["images"] = json::array({{{"uri", "a%20b.png"}}});
  d["textures"] = json::array({{{"source", 0}}});
  d["materials"] = json::array(
      {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0}}}}});
  const Scene s = load_doc(dir, d);
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(fs::path(s.textures[0].file).filename().string(), "a b.png");
  EXPECT_GT(centre_pixel(s).g, 0.9f);
}

TEST(GltfPbr, DefaultLightsLeaveNoCoveredPixelBlack) {
  test::TempDir dir;
  json d = quad_document();  // no camera, no lights: default framing and lighting
  d["materials"] = json::array({{{"pbrMetallicRoughness", {{"metallicFactor", 0}}}}});
  d["meshes"][0]["primitives"][0]["material"] = 0;
  Scene s = load_doc(dir, d);
  EXPECT_TRUE(s.settings.default_lights);
  EXPECT_EQ(s.lights.size(), 2u);
  s.image = {32, 24};
  const RenderResult r = render(s, RenderOptions{});
  size_t covered = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      if (!r.covered[static_cast<size_t>(y) * 32 + x]) continue;
      ++covered;
      EXPECT_GT(max_component(r.film.at(x, y)), 0.1f) << x << "," << y;
    }
  EXPECT_GT(covered, 50u);
  LoadOptions none;
  none.default_lights = false;
  EXPECT_TRUE(load_doc(dir, d, none).lights.empty());
}

TEST(GltfPbr, QuantizedAvocadoHasThePlainFilesTriangles) {
  const fs::path root = fs::path(WHITTED_SHARED_DIR) / "scenes" / "gltf-samples" / "Avocado";
  if (!fs::exists(root)) GTEST_SKIP() << "../shared/scenes/gltf-samples not present";
  const Scene plain = load_scene((root / "glTF" / "Avocado.gltf").string());
  const Scene quantized = load_scene((root / "glTF-Quantized" / "Avocado.gltf").string());
  ASSERT_EQ(plain.geometry.triangle_count(), quantized.geometry.triangle_count());
  ASSERT_EQ(plain.geometry.positions.size(), quantized.geometry.positions.size());
  // Dequantized by the node transform: the same shape to 16-bit precision.
  Aabb a, b;
  for (size_t i = 0; i < plain.geometry.positions.size(); ++i) {
    a.extend(Vec3(DVec3(plain.geometry.positions[i]) + plain.origin));
    b.extend(Vec3(DVec3(quantized.geometry.positions[i]) + quantized.origin));
  }
  const float size = glm::length(a.hi - a.lo);
  EXPECT_LT(glm::length(a.lo - b.lo), 1e-3f * size);
  EXPECT_LT(glm::length(a.hi - b.hi), 1e-3f * size);
}

/// quad_document() with every bufferView compressed by meshoptimizer, as gltfpack
/// writes it: the encoded streams in buffer 0, a fallback buffer 1 without data.
json meshopt_quad_document(bool corrupt) {
  const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const std::vector<float> nrm = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::vector<float> uv = {0, 1, 1, 1, 1, 0, 0, 0};
  const std::vector<unsigned int> idx = {0, 1, 2, 0, 2, 3};
  std::string enc;
  json views = json::array();
  size_t raw_offset = 0;
  auto vertices = [&](const std::vector<float>& v, size_t stride) {
    const size_t n = v.size() * 4 / stride;
    std::vector<unsigned char> out(meshopt_encodeVertexBufferBound(n, stride));
    out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), v.data(), n, stride));
    views.push_back({{"buffer", 1},
                     {"byteOffset", raw_offset},
                     {"byteLength", n * stride},
                     {"extensions",
                      {{"EXT_meshopt_compression",
                        {{"buffer", 0},
                         {"byteOffset", enc.size()},
                         {"byteLength", out.size()},
                         {"byteStride", stride},
                         {"count", n},
                         {"mode", "ATTRIBUTES"}}}}}});
    raw_offset += n * stride;
    enc.append(out.begin(), out.end());
    while (enc.size() % 4) enc += '\0';
  };
  vertices(pos, 12);
  vertices(nrm, 12);
  vertices(uv, 8);
  std::vector<unsigned char> out(meshopt_encodeIndexBufferBound(idx.size(), 4));
  out.resize(meshopt_encodeIndexBuffer(out.data(), out.size(), idx.data(), idx.size()));
  if (corrupt) out.resize(out.size() / 2);
  views.push_back({{"buffer", 1},
                   {"byteOffset", raw_offset},
                   {"byteLength", 12},
                   {"extensions",
                    {{"EXT_meshopt_compression",
                      {{"buffer", 0},
                       {"byteOffset", enc.size()},
                       {"byteLength", out.size()},
                       {"byteStride", 2},
                       {"count", 6},
                       {"mode", "TRIANGLES"}}}}}});
  enc.append(out.begin(), out.end());
  json d = quad_document();
  d["buffers"] = json::array(
      {{{"byteLength", enc.size()}, {"uri", "data:application/octet-stream;base64," + base64(enc)}},
       {{"byteLength", raw_offset + 12},
        {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}});
  d["bufferViews"] = views;
  d["extensionsUsed"] = {"EXT_meshopt_compression"};
  d["extensionsRequired"] = {"EXT_meshopt_compression"};
  return d;
}

TEST(GltfCompression, MeshoptFileLoadsAsThePlainOne) {
  test::TempDir dir;
  const Scene plain = load_doc(dir, quad_document());
  const Scene packed = load_scene(dir.write("m.gltf", meshopt_quad_document(false).dump()));
  EXPECT_EQ(packed.geometry.tri_indices, plain.geometry.tri_indices);
  EXPECT_EQ(packed.geometry.positions, plain.geometry.positions);
  EXPECT_EQ(packed.geometry.vertex_normals, plain.geometry.vertex_normals);
  EXPECT_EQ(packed.geometry.vertex_uvs, plain.geometry.vertex_uvs);
  try {
    load_scene(dir.write("c.gltf", meshopt_quad_document(true).dump()));
    ADD_FAILURE() << "a truncated meshopt stream loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/bufferViews/3/extensions/EXT_meshopt_compression"),
              std::string::npos)
        << e.what();
  }
}

TEST(GltfCompression, DracoAvocadoHasThePlainFilesTriangles) {
  const fs::path root = fs::path(WHITTED_SHARED_DIR) / "scenes" / "gltf-samples" / "Avocado";
  if (!fs::exists(root)) GTEST_SKIP() << "../shared/scenes/gltf-samples not present";
  const Scene plain = load_scene((root / "glTF" / "Avocado.gltf").string());
  const Scene draco = load_scene((root / "glTF-Draco" / "Avocado.gltf").string());
  ASSERT_EQ(draco.geometry.triangle_count(), plain.geometry.triangle_count());
  // Draco may reorder vertices: compare the shape (bounds, area) and what reaches the pixels.
  auto stats = [](const Scene& s, Aabb& box) {
    double area = 0;
    for (const glm::uvec3& t : s.geometry.tri_indices) {
      const DVec3 a = DVec3(s.geometry.positions[t.x]) + s.origin,
                  b = DVec3(s.geometry.positions[t.y]) + s.origin,
                  c = DVec3(s.geometry.positions[t.z]) + s.origin;
      area += 0.5 * glm::length(glm::cross(b - a, c - a));
      for (const DVec3& p : {a, b, c}) box.extend(Vec3(p));
    }
    return area;
  };
  Aabb pb, db;
  const double pa = stats(plain, pb), da = stats(draco, db);
  EXPECT_NEAR(da, pa, 1e-3 * pa);  // Draco quantizes positions (here to 14 bits)
  const float size = glm::length(pb.hi - pb.lo);
  EXPECT_LT(glm::length(pb.lo - db.lo), 1e-3f * size);
  EXPECT_LT(glm::length(pb.hi - db.hi), 1e-3f * size);
  EXPECT_EQ(draco.geometry.vertex_uvs.size(), draco.geometry.positions.size());
  EXPECT_EQ(draco.textures.size(), plain.textures.size());
}

TEST(GltfInfo, ListsScenesCamerasAndWhatEachMaterialUses) {
  test::TempDir dir;
  json d = lit_quad_document(0);
  d["cameras"].push_back({{"type", "perspective"},
                          {"name", "wide"},
                          {"perspective", {{"yfov", 1.0}, {"znear", 0.1}}}});
  d["nodes"].push_back({{"camera", 1}, {"name", "second"}, {"translation", {0.5, 0.5, 3}}});
  d["scenes"][0]["nodes"].push_back(3);
  d["scenes"][0]["name"] = "main";
  d["scenes"].push_back({{"name", "empty"}, {"nodes", json::array()}});
  d["materials"] = json::array({{{"alphaMode", "MASK"},
                                 {"emissiveFactor", {1, 0, 0}},
                                 {"pbrMetallicRoughness", {{"metallicFactor", 0}}}}});
  const std::string file = dir.write("i.gltf", d.dump());
  const std::string out = dir.file("info.json");
  ASSERT_EQ(test::run_whitted({"info", file, "--camera", "second", "--json", out}).exit_code, 0);
  const json info = json::parse(read_file(out));
  ASSERT_EQ(info["file_scenes"].size(), 2u);
  EXPECT_EQ(info["file_scenes"][1], "empty");
  ASSERT_EQ(info["file_cameras"].size(), 2u);
  EXPECT_EQ(info["file_cameras"][1], "second / wide (perspective)");
  const json uses = info["materials"][1]["uses"];
  EXPECT_NE(std::find(uses.begin(), uses.end(), "emission"), uses.end()) << uses.dump();
  EXPECT_NE(std::find(uses.begin(), uses.end(), "cut-out (alpha < 0.5)"), uses.end())
      << uses.dump();
  EXPECT_NE(std::find(uses.begin(), uses.end(), "one-sided"), uses.end()) << uses.dump();
}

TEST(GltfLoader, SkinsAreEvaluatedInTheStoredPose) {
  test::TempDir dir;
  json d = quad_document();
  // Vertices 0 and 1 follow joint 0 (at the origin), 2 and 3 joint 1 (moved to z = 5).
  std::string buf;
  append(buf, std::vector<uint8_t>{0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});
  append(buf, std::vector<float>{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});
  d["buffers"].push_back(
      {{"byteLength", buf.size()}, {"uri", "data:application/octet-stream;base64," + base64(buf)}});
  d["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", 16}});
  d["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 16}, {"byteLength", 64}});
  d["accessors"].push_back(
      {{"bufferView", 4}, {"componentType", 5121}, {"count", 4}, {"type", "VEC4"}});
  d["accessors"].push_back(
      {{"bufferView", 5}, {"componentType", 5126}, {"count", 4}, {"type", "VEC4"}});
  d["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = 4;
  d["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = 5;
  // The skinned node's own translation is ignored, as the spec says.
  d["nodes"] = json::array({{{"mesh", 0}, {"skin", 0}, {"translation", {100, 0, 0}}},
                            {{"children", {2}}},
                            {{"translation", {0, 0, 5}}}});
  d["skins"] = json::array({{{"joints", {1, 2}}}});
  d["scenes"][0]["nodes"] = {0, 1};
  const Scene s = load_doc(dir, d);
  ASSERT_EQ(s.geometry.positions.size(), 4u);
  EXPECT_NEAR(glm::length(world_position(s, 0) - DVec3(0, 0, 0)), 0.0, 1e-5);
  EXPECT_NEAR(glm::length(world_position(s, 1) - DVec3(1, 0, 0)), 0.0, 1e-5);
  EXPECT_NEAR(glm::length(world_position(s, 2) - DVec3(1, 1, 5)), 0.0, 1e-5);
  EXPECT_NEAR(glm::length(world_position(s, 3) - DVec3(0, 1, 5)), 0.0, 1e-5);
  // A joint index beyond the skin is the primitive's error.
  d["skins"][0]["joints"] = {1};
  try {
    load_doc(dir, d);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("JOINTS_0"), std::string::npos) << e.what();
  }
}

TEST(GltfLoader, MorphTargetsAtTheirDefaultWeights) {
  test::TempDir dir;
  json d = quad_document();
  std::string buf;
  append(buf, std::vector<float>{0, 0, 2, 0, 0, 2, 0, 0, 2, 0, 0, 2});  // lift everything by 2
  d["buffers"].push_back(
      {{"byteLength", buf.size()}, {"uri", "data:application/octet-stream;base64," + base64(buf)}});
  d["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", 48}});
  d["accessors"].push_back(
      {{"bufferView", 4}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}});
  d["meshes"][0]["primitives"][0]["targets"] = json::array({{{"POSITION", 4}}});
  d["meshes"][0]["weights"] = {0.25};
  EXPECT_NEAR(world_position(load_doc(dir, d), 0).z, 0.5, 1e-6);
  d["nodes"][0]["weights"] = {1.0};  // a node's weights win over the mesh's
  EXPECT_NEAR(world_position(load_doc(dir, d), 0).z, 2.0, 1e-6);
}

}  // namespace
}  // namespace whitted
