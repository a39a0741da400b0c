// Media that touch and nest (render/interfaces.h): the priority rule, coincident
// faces resolved as one interface whatever the objects' order, Snell's law
// across a glass-water face in every structure, Beer-Lambert absorption, and
// shadow rays through such stacks.

#include "render/interfaces.h"

#include "accel/accelerator.h"
#include "image/image_io.h"
#include "render/optics.h"
#include "render/renderer.h"
#include "scene/builder.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>

namespace whitted {
namespace {

Material dielectric(const char* name, float ior, int priority = 0) {
  Material m = default_material();
  m.name = name;
  m.diffuse = m.ambient = m.specular = Color(0.f);
  m.transmissive = Color(1.f);
  m.fresnel = true;
  m.ior = ior;
  m.priority = priority;
  return m;
}

/// A closed mesh of convex polygons (each a fan), wound so every normal faces
/// away from `inside`.
void add_solid(SceneBuilder& b, const std::vector<DVec3>& v,
               const std::vector<std::vector<uint32_t>>& faces, DVec3 inside, uint32_t material) {
  std::vector<glm::uvec3> tris;
  for (const auto& f : faces)
    for (size_t i = 1; i + 1 < f.size(); ++i) {
      glm::uvec3 t(f[0], f[i], f[i + 1]);
      const DVec3 n = glm::cross(v[t.y] - v[t.x], v[t.z] - v[t.x]);
      if (glm::dot(n, v[t.x] - inside) < 0) std::swap(t.y, t.z);
      tris.push_back(t);
    }
  const uint32_t mats[1] = {material};
  b.add_mesh(v, tris, {}, mats);
}

/// Right prisms over the triangles (0,0)-(1,0)-(0,1) (glass) and (1,0)-(1,1)-(0,1)
/// (water), z in [-1, 1], sharing the face x + y = 1; `other_diagonal`
/// splits the water's copy of that face along the other diagonal.
void add_prism(SceneBuilder& b, bool glass, DVec3 o, uint32_t material, bool other_diagonal) {
  const DVec3 a = glass ? DVec3(0, 0, 0) : DVec3(1, 1, 0);
  const DVec3 p(1, 0, 0), q(0, 1, 0), dz(0, 0, 1);
  std::vector<DVec3> v = {o + a - dz, o + p - dz, o + q - dz, o + a + dz, o + p + dz, o + q + dz};
  std::vector<std::vector<uint32_t>> faces = {{0, 1, 2}, {3, 4, 5}, {0, 1, 4, 3}, {0, 2, 5, 3}};
  if (other_diagonal) {
    faces.push_back({1, 2, 5});
    faces.push_back({1, 5, 4});
  } else {
    faces.push_back({1, 2, 4});
    faces.push_back({2, 5, 4});
  }
  add_solid(b, v, faces, o + (a + p + q) / 3.0, material);
}

/// `side_view`: an orthographic camera looking along +x, so that camera rays
/// enter the glass through its x = 0 face and meet the shared face at 45.
Scene prisms(bool glass_first, double offset, bool other_diagonal = false, bool side_view = false) {
  SceneBuilder b("prisms");
  const uint32_t glass = b.add_material(dielectric("glass", 1.5f));
  const uint32_t water = b.add_material(dielectric("water", 1.33f));
  const DVec3 o(offset);
  for (int i = 0; i < 2; ++i) {
    const bool g = (i == 0) == glass_first;
    add_prism(b, g, o, g ? glass : water, !g && other_diagonal);
  }
  CameraSpec cam;
  cam.eye = o + DVec3(0.5, 0.5, 6);
  cam.look_at = o + DVec3(0.5, 0.5, 0);
  if (side_view) {
    cam.type = CameraType::kOrthographic;
    cam.eye = o + DVec3(-3, 0.5, 0);
    cam.look_at = o + DVec3(0, 0.5, 0);
    cam.ortho_height = 1.2;
  }
  b.set_camera(cam);
  if (side_view) {
    // Lit by ambient alone: a backdrop behind the water and a floor below,
    // so the refracted rays land on colours that tell where they went.
    Material back = default_material(), floor = default_material();
    back.diffuse = Color(0.f);
    back.ambient = Color(0.9f, 0.3f, 0.1f);
    floor.diffuse = Color(0.f);
    floor.ambient = Color(0.1f, 0.8f, 0.2f);
    b.add_plane(o + DVec3(3, 0, 0), DVec3(-1, 0, 0), b.add_material(back));
    b.add_plane(o + DVec3(0, -2, 0), DVec3(0, 1, 0), b.add_material(floor));
  }
  Scene s = b.finish();
  s.settings.ambient = Color(1.f);
  s.image = {24, 24};
  s.settings.background = Color(0.2f, 0.4f, 0.8f);
  s.settings.max_depth = 8;
  return s;
}

uint32_t object_with_material(const Scene& s, const char* name) {
  for (uint32_t p = 0; p < s.geometry.primitive_count(); ++p)
    if (s.materials[s.geometry.material_of(p)].name == name) return s.geometry.object_of(p);
  return kAir;
}

/// A ray inside the glass, along +x, meeting the shared face at 45 degrees.
struct GlassRay {
  Ray ray;
  MediumStack media;
};
GlassRay glass_ray(const Scene& s, double offset, double y, double z) {
  const DVec3 start = DVec3(offset) + DVec3(0.1, y, z);
  GlassRay r;
  r.ray = Ray{Vec3(start - s.origin), Vec3(1, 0, 0), 0.f, kInfinity};
  r.media = MediumStack{}.entered(object_with_material(s, "glass"), 1.5f, 1);
  return r;
}

TEST(Interfaces, GlassIntoWaterRefractsBySnellInEveryStructureAndOrder) {
  // sin(theta_t) = 1.5 / 1.33 sin 45: no total internal reflection (glass to
  // air would reflect totally at 45 degrees, critical angle 41.8).
  const double sin_t = 1.5 / 1.33 * std::sqrt(0.5);
  const double cos_t = std::sqrt(1 - sin_t * sin_t);
  const DVec3 n(std::sqrt(0.5), std::sqrt(0.5), 0);  // the face's normal, glass to water
  const DVec3 tangent(std::sqrt(0.5), -std::sqrt(0.5), 0);
  const DVec3 expected = glm::normalize(cos_t * n + sin_t * tangent);
  for (const std::string& accel : accelerator_names()) {
    for (double offset : {0.0, 1e6}) {
      for (bool glass_first : {true, false}) {
        for (bool other_diagonal : {false, true}) {
          const Scene s = prisms(glass_first, offset, other_diagonal);
          const SceneIntersector isect(s.geometry, build_accelerator(accel, s.geometry));
          const InterfaceResolver resolver(isect, s.materials, true);
          const uint32_t water = object_with_material(s, "water");
          double worst = 0;
          for (double y : {0.2, 0.31, 0.45}) {
            for (double z : {-0.5, 0.0, 0.37}) {
              const GlassRay g = glass_ray(s, offset, y, z);
              Hit hit{kInfinity};
              ASSERT_TRUE(isect.intersect(g.ray, hit)) << accel;
              const SurfaceInfo si = s.geometry.surface(g.ray, hit);
              const Crossing c = resolver.resolve(g.ray, hit, si, g.media);
              const std::string where = accel + " offset " + std::to_string(offset) +
                                        (glass_first ? " glass first" : " water first") +
                                        (other_diagonal ? " other diagonal" : "");
              ASSERT_TRUE(c.real) << where;
              EXPECT_TRUE(c.coincident) << where;
              EXPECT_FLOAT_EQ(c.n1, 1.5f) << where;
              EXPECT_FLOAT_EQ(c.n2, 1.33f) << where;
              EXPECT_EQ(c.after.current_object(), water) << where;
              EXPECT_EQ(c.after.size(), 1) << where;
              EXPECT_EQ(s.materials[c.surface.material].name, "glass")
                  << "the surface of the medium the ray is in stands for the interface, " << where;
              const Vec3 wo = -glm::normalize(g.ray.dir);
              const Vec3 ns = glm::dot(g.ray.dir, c.surface.n_outward) < 0.f ? c.surface.n_outward
                                                                             : -c.surface.n_outward;
              const std::optional<Vec3> t = refract(wo, ns, c.n1 / c.n2);
              ASSERT_TRUE(t.has_value()) << "total internal reflection, " << where;
              // atan2 of |cross| and dot: acos near 1 would read float's rounding of |t| as an
              // angle.
              const DVec3 td = glm::normalize(DVec3(*t));
              const double angle =
                  std::atan2(glm::length(glm::cross(td, expected)), glm::dot(td, expected));
              worst = std::max(worst, angle);
            }
          }
          EXPECT_LT(worst, 1e-5) << accel << " offset " << offset << " glass first " << glass_first;
        }
      }
    }
  }
}

TEST(Interfaces, PriorityDecidesWhichSurfaceIsAnInterface) {
  // Ice (1.31, priority 1) floating in water (1.33, priority 0): inside the
  // ice the water's surfaces are no interface, and the ice's are.
  const uint32_t water = 4, ice = 9;
  const Material w = dielectric("water", 1.33f, 0), i = dielectric("ice", 1.31f, 1);
  const MediumStack in_water = MediumStack{}.entered(water, w.ior, 1, w.priority);
  const MediumStack in_both = in_water.entered(ice, i.ior, 2, i.priority);
  EXPECT_EQ(in_both.current_object(), ice);
  EXPECT_FLOAT_EQ(in_both.current_ior(), 1.31f);
  // Entered the other way round (ice first, from above the water): the same medium.
  const MediumStack other =
      MediumStack{}.entered(ice, i.ior, 2, i.priority).entered(water, w.ior, 1, w.priority);
  EXPECT_EQ(other.current_object(), ice);
  EXPECT_EQ(other.left(water).current_object(), ice);
  EXPECT_EQ(in_both.left(ice).current_object(), water);
  // Equal priorities: the medium entered last.
  const MediumStack equal = MediumStack{}.entered(1, 1.5f).entered(2, 1.2f);
  EXPECT_EQ(equal.current_object(), 2u);
}

/// A box [lo, hi] as a closed mesh.
void add_box(SceneBuilder& b, DVec3 lo, DVec3 hi, uint32_t material) {
  std::vector<DVec3> v;
  for (int k = 0; k < 8; ++k)
    v.push_back(DVec3(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z));
  add_solid(b, v,
            {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}},
            (lo + hi) / 2.0, material);
}

TEST(Interfaces, FalseHitInsideAHigherPriorityMediumIsPassed) {
  // Water box y in [-1, 1]; an ice cube y in [0.5, 1.5] sticking out of it.
  for (bool water_first : {true, false}) {
    SceneBuilder b("ice");
    const uint32_t wm = b.add_material(dielectric("water", 1.33f, 0));
    const uint32_t im = b.add_material(dielectric("ice", 1.31f, 1));
    if (water_first) add_box(b, DVec3(-2, -1, -2), DVec3(2, 1, 2), wm);
    add_box(b, DVec3(-0.5, 0.5, -0.5), DVec3(0.5, 1.5, 0.5), im);
    if (!water_first) add_box(b, DVec3(-2, -1, -2), DVec3(2, 1, 2), wm);
    CameraSpec cam;
    cam.eye = DVec3(0, 0, 8);
    b.set_camera(cam);
    const Scene s = b.finish();
    const SceneIntersector isect(s.geometry, build_accelerator("bvh", s.geometry));
    const InterfaceResolver resolver(isect, s.materials, true);
    const uint32_t water = object_with_material(s, "water"), ice = object_with_material(s, "ice");
    // Straight up through the water, into the ice, past the water's top
    // (inside the ice: no interface), out of the ice into air.
    Ray r{Vec3(DVec3(0.1, -0.5, 0.2) - s.origin), Vec3(0, 1, 0), 0.f, kInfinity};
    MediumStack media = MediumStack{}.entered(water, 1.33f, wm, 0);
    std::vector<uint32_t> media_after;
    std::vector<bool> real;
    for (int k = 0; k < 4; ++k) {
      Hit hit{kInfinity};
      if (!isect.intersect(r, hit)) break;
      const SurfaceInfo si = s.geometry.surface(r, hit);
      const Crossing c = resolver.resolve(r, hit, si, media);
      real.push_back(c.real);
      media = c.after;
      media_after.push_back(media.current_object());
      r.tmin = c.t_far;
    }
    ASSERT_EQ(media_after.size(), 3u) << "water first " << water_first;
    EXPECT_EQ(media_after[0], ice);
    EXPECT_TRUE(real[0]) << "water into ice is an interface";
    EXPECT_EQ(media_after[1], ice);
    EXPECT_FALSE(real[1]) << "the water's top inside the ice is a false hit";
    EXPECT_EQ(media_after[2], kAir);
    EXPECT_TRUE(real[2]);
    EXPECT_EQ(media.size(), 0);
  }
}

Scene load(const std::string& json) {
  return test::load_scene_text(json);
}

Film render_scene(Scene scene, int threads = 0) {
  RenderOptions opt;
  opt.threads = threads;
  return render(scene, opt).film;
}

TEST(Interfaces, RenderIsTheSameForBothObjectOrders) {
  const Film a = render_scene(prisms(true, 0.0, false, true));
  const Film b = render_scene(prisms(false, 0.0, false, true));
  // Something was seen through both media: not every pixel is the background.
  int refracted = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) refracted += a.at(x, y) != Color(0.2f, 0.4f, 0.8f);
  EXPECT_GT(refracted, 100);
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_EQ(0, std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)));
}

/// A JSON mesh object: the box [-w, w]^2 x [z0, z1] in `material`.
std::string slab_json(const char* material, double w, double z0, double z1) {
  char buf[640];
  std::snprintf(
      buf, sizeof buf,
      R"({"type": "mesh", "material": "%s", "positions": [%g,%g,%g, %g,%g,%g, %g,%g,%g, %g,%g,%g, %g,%g,%g, %g,%g,%g, %g,%g,%g, %g,%g,%g],
          "indices": [0,2,1, 1,2,3, 4,5,6, 5,7,6, 0,1,5, 0,5,4, 2,6,7, 2,7,3, 0,4,6, 0,6,2, 1,3,7, 1,7,5]})",
      material, -w, -w, z0, w, -w, z0, -w, w, z0, w, w, z0, -w, -w, z1, w, -w, z1, -w, w, z1, w, w,
      z1);
  return std::string(buf);
}

TEST(Interfaces, BeerLambertMatchesTheAnalyticValueNestedMediaIncluded) {
  // An orthographic camera looks along -z through slabs of index 1 (no
  // refraction, no Fresnel), kt = 1, at a white background: each pixel is
  // exp(-sum sigma_i d_i) exactly.
  auto scene = [](const std::string& materials, const std::string& objects) {
    return load(
        R"({"camera": {"type": "orthographic", "eye": [0, 0, 10], "look_at": [0, 0, 0], "height": 1},
      "image": {"width": 4, "height": 4}, "render": {"background": [1, 1, 1], "max_depth": 10},
      "materials": {)" +
        materials + R"(}, "objects": [)" + objects + "]}");
  };
  auto box = [](const char* m, double z0, double z1) { return slab_json(m, 2, z0, z1); };
  {
    const Film f = render_scene(scene(
        R"("tinted": {"diffuse": [0,0,0], "transmissive": 1, "ior": 1, "absorption": [0.5, 1, 2]})",
        box("tinted", -0.75, 0.75)));
    const Color c = f.at(1, 2);
    EXPECT_NEAR(c.r, std::exp(-0.75), 2e-6);
    EXPECT_NEAR(c.g, std::exp(-1.5), 2e-6);
    EXPECT_NEAR(c.b, std::exp(-3.0), 2e-6);
  }
  {
    // glTF's form: half the light left after 2 units, through 1.5 units.
    const Film f = render_scene(scene(
        R"("tinted": {"diffuse": [0,0,0], "transmissive": 1, "ior": 1, "attenuation_color": [0.5, 0.25, 1], "attenuation_distance": 2})",
        box("tinted", -0.75, 0.75)));
    const Color c = f.at(2, 1);
    EXPECT_NEAR(c.r, std::pow(0.5, 0.75), 2e-6);
    EXPECT_NEAR(c.g, std::pow(0.25, 0.75), 2e-6);
    EXPECT_NEAR(c.b, 1.0, 2e-6);
  }
  {
    // Nested: an inner slab (sigma 2, 1 unit thick) inside an outer one (sigma
    // 0.5, 3 units) is the medium where they overlap, whichever is listed first.
    for (bool outer_first : {true, false}) {
      const std::string outer = box("outer", -1.5, 1.5), inner = box("inner", -0.5, 0.5);
      const Film f = render_scene(
          scene(R"("outer": {"diffuse": [0,0,0], "transmissive": 1, "ior": 1, "absorption": 0.5},
                 "inner": {"diffuse": [0,0,0], "transmissive": 1, "ior": 1, "absorption": 2, "priority": 1})",
                outer_first ? outer + "," + inner : inner + "," + outer));
      EXPECT_NEAR(f.at(1, 1).g, std::exp(-(0.5 * 2 + 2 * 1)), 2e-6) << outer_first;
    }
  }
}

TEST(Interfaces, ACameraInsideNestedMediaStartsInThem) {
  // The eye sits inside an inner slab (sigma 2, z in [-0.5, 0.5]) inside an
  // outer one (sigma 0.5, z in [-1.5, 1.5]), both of index 1: the centre ray
  // along -z crosses 0.5 of the inner and 1 of the outer before the white
  // background. Both orders of the objects in the file.
  auto box = [](const char* m, double z0, double z1) { return slab_json(m, 3, z0, z1); };
  for (bool outer_first : {true, false}) {
    const std::string outer = box("outer", -1.5, 1.5), inner = box("inner", -0.5, 0.5);
    const Film f = render_scene(load(
        R"({"camera": {"type": "perspective", "eye": [0, 0, 0], "look_at": [0, 0, -1], "fov_y_deg": 10},
      "image": {"width": 3, "height": 3}, "render": {"background": [1, 1, 1], "max_depth": 10},
      "materials": {"outer": {"diffuse": [0,0,0], "transmissive": 1, "ior": 1, "absorption": 0.5},
                    "inner": {"diffuse": [0,0,0], "transmissive": 1, "ior": 1, "absorption": 2}},
      "objects": [)" +
        (outer_first ? outer + "," + inner : inner + "," + outer) + "]}"));
    EXPECT_NEAR(f.at(1, 1).g, std::exp(-(2 * 0.5 + 0.5 * 1)), 2e-6) << outer_first;
  }
}

TEST(Interfaces, ShadowRaysThroughNestedMediaFollowThePriorityRule) {
  // A floor lit from straight above through a water slab (y 1..3) that holds
  // the lower half of a higher-priority ice slab (y 2..4).
  // The camera sits between the floor and the slabs, looking down.
  const std::string json =
      R"({"camera": {"type": "orthographic", "eye": [0, 0.5, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "height": 1},
    "image": {"width": 4, "height": 4},
    "render": {"transmissive_shadows": true, "max_depth": 1},
    "materials": {"floor": {"diffuse": [1, 1, 1], "ambient": [0, 0, 0]},
                  "water": {"diffuse": [0,0,0], "transmissive": 0.5, "ior": 1.33, "priority": 0},
                  "ice": {"diffuse": [0,0,0], "transmissive": 0.8, "ior": 1.31, "priority": 1}},
    "lights": [{"type": "directional", "direction": [0, -1, 0]}],
    "objects": [
      {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"},
      {"type": "mesh", "material": "water", "positions": [-3,1,-3, 3,1,-3, -3,3,-3, 3,3,-3, -3,1,3, 3,1,3, -3,3,3, 3,3,3],
       "indices": [0,2,1, 1,2,3, 4,5,6, 5,7,6, 0,1,5, 0,5,4, 2,6,7, 2,7,3, 0,4,6, 0,6,2, 1,3,7, 1,7,5]},
      {"type": "mesh", "material": "ice", "positions": [-2,2,-2, 2,2,-2, -2,4,-2, 2,4,-2, -2,2,2, 2,2,2, -2,4,2, 2,4,2],
       "indices": [0,2,1, 1,2,3, 4,5,6, 5,7,6, 0,1,5, 0,5,4, 2,6,7, 2,7,3, 0,4,6, 0,6,2, 1,3,7, 1,7,5]}]})";
  const Film f = render_scene(load(json));
  // Shadow ray from the floor up: enters water (kt 0.5), enters ice (the ice
  // is the medium now: an interface, kt 0.8), leaves water inside the ice (no
  // interface), leaves ice into air (kt 0.8).
  EXPECT_NEAR(f.at(1, 1).r, 0.5 * 0.8 * 0.8, 1e-6);
}

/// A glTF file: a white floor quad (y = 0, 4 x 4) under an orange glass quad
/// (y = 1, 2 x 2, KHR_materials_transmission), lit straight down by a
/// directional light, seen from above by an orthographic camera.
std::string glass_over_floor_gltf() {
  using nlohmann::json;
  std::string buf;
  auto floats = [&](std::initializer_list<float> v) {
    for (float f : v) buf.append(reinterpret_cast<const char*>(&f), sizeof f);
  };
  floats({-2, 0, -2, 2, 0, -2, 2, 0, 2, -2, 0, 2});  // floor, up
  floats({-1, 1, -1, 1, 1, -1, 1, 1, 1, -1, 1, 1});  // glass, up
  for (uint16_t i : {0, 2, 1, 0, 3, 2}) buf.append(reinterpret_cast<const char*>(&i), sizeof i);
  json d;
  d["asset"] = {{"version", "2.0"}};
  d["extensionsUsed"] = {"KHR_materials_transmission", "KHR_lights_punctual"};
  d["buffers"] =
      json::array({{{"byteLength", buf.size()},
                    {"uri", "data:application/octet-stream;base64," + test::base64(buf)}}});
  d["bufferViews"] = json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                                  {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 48}},
                                  {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 12}}});
  d["accessors"] =
      json::array({{{"bufferView", 0},
                    {"componentType", 5126},
                    {"count", 4},
                    {"type", "VEC3"},
                    {"min", {-2, 0, -2}},
                    {"max", {2, 0, 2}}},
                   {{"bufferView", 1},
                    {"componentType", 5126},
                    {"count", 4},
                    {"type", "VEC3"},
                    {"min", {-1, 1, -1}},
                    {"max", {1, 1, 1}}},
                   {{"bufferView", 2}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}});
  d["materials"] = json::array(
      {{{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 0}}}},
       {{"pbrMetallicRoughness",
         {{"baseColorFactor", {1, 0.5, 0.25, 1}}, {"metallicFactor", 0}, {"roughnessFactor", 0}}},
        {"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 1}}}}}}});
  d["meshes"] = json::array(
      {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 2}, {"material", 0}}}}},
       {{"primitives", {{{"attributes", {{"POSITION", 1}}}, {"indices", 2}, {"material", 1}}}}}});
  d["extensions"] = {
      {"KHR_lights_punctual", {{"lights", {{{"type", "directional"}, {"intensity", 2}}}}}}};
  // The light node points its -z down; the camera node looks down too.
  const double q = std::sqrt(0.5);
  d["cameras"] = json::array(
      {{{"type", "orthographic"},
        {"orthographic", {{"xmag", 2.5}, {"ymag", 2.5}, {"znear", 0.1}, {"zfar", 100}}}}});
  d["nodes"] = json::array(
      {{{"mesh", 0}},
       {{"mesh", 1}},
       {{"rotation", {-q, 0, 0, q}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
       {{"rotation", {-q, 0, 0, q}}, {"translation", {0, 5, 0}}, {"camera", 0}}});
  d["scenes"] = json::array({{{"nodes", {0, 1, 2, 3}}}});
  d["scene"] = 0;
  return d.dump();
}

TEST(Interfaces, TransmissiveShadowsFromTheCommandLineOnAGltfFile) {
  test::TempDir dir;
  const std::string scene = dir.write("glass.gltf", glass_over_floor_gltf());
  // The floor under the glass, seen past the glass quad's edge: the camera
  // sees the floor at x in (1, 2) directly, where the glass's shadow does not
  // fall, and under the glass through it.
  auto render_with = [&](std::vector<std::string> extra) {
    const std::string out = dir.file("out" + std::to_string(extra.size()) + ".exr");
    std::vector<std::string> args = {"render", scene,       "-o",   out,           "--width",
                                     "20",     "--height",  "20",   "--max-depth", "4",
                                     "-q",     "--tonemap", "clamp"};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::AppRun run = test::run_whitted(args);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return read_image(out);
  };
  const ImageData off = render_with({});
  const ImageData on = render_with({"--transmissive-shadows"});
  ASSERT_EQ(off.pixels.size(), on.pixels.size());
  // The centre pixel looks through the glass at the floor in its shadow: black
  // without, lit through the orange glass with (red > green > blue).
  const size_t centre = (10 * 20 + 10) * static_cast<size_t>(on.channels);
  EXPECT_LT(off.pixels[centre], 0.05f);
  EXPECT_GT(on.pixels[centre], 0.2f);
  EXPECT_GT(on.pixels[centre], on.pixels[centre + 1]);
  EXPECT_GT(on.pixels[centre + 1], on.pixels[centre + 2]);
}

}  // namespace
}  // namespace whitted
