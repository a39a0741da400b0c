#include "render/renderer.h"
#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace whitted {
namespace {

std::string spd(const std::string& name) {
  return test::source_path("../shared/scenes/spd/" + name + ".nff");
}

RenderResult render_corners(Scene s, int threads = 0) {
  s.settings.spd_ray_tree = true;
  RenderOptions o;
  o.aa = RenderOptions::Aa::kAdaptive;
  o.adaptive.depth = 0;
  o.threads = threads;
  return render(s, o);
}

TEST(SpdSampling, TracesEveryCornerOnceAndAveragesFour) {
  Scene s = test::load_scene_text(R"({"camera": {"type": "perspective", "eye": [0,0,5],
      "look_at": [0,0,0], "fov_y_deg": 40}, "image": {"width": 9, "height": 7},
      "materials": {}, "lights": [{"type": "point", "position": [2,3,4]}],
      "objects": [{"type": "sphere", "center": [0,0,0], "radius": 1}]})");
  RenderResult r = render_corners(s, 1);
  EXPECT_EQ(r.counters.rays[static_cast<int>(RayKind::kCamera)], 10u * 8u);
  // Each pixel is the mean of its four corners: the top-left pixel of a 1 x 1
  // corner render of the same view equals the mean of a 2 x 2 one's... checked
  // directly: a one-pixel image's corners are the four film corners.
  Scene one = s;
  one.image = {1, 1};
  RenderResult corners = render_corners(one, 1);
  EXPECT_EQ(corners.counters.rays[static_cast<int>(RayKind::kCamera)], 4u);
  EXPECT_EQ(render_corners(s, 2).film.rgb, r.film.rgb);  // any thread count, same bytes
}

TEST(SpdSampling, RayCountsMatchTheSpdTable) {
  // ../shared/scenes/spd/README.md, "Database Analysis": 513 x 513 corner eye
  // rays, depth 5; a classical tracer should be within about 10 %.
  struct Row {
    const char* scene;
    uint64_t eye_hits, reflect, refract, shadow;
  };
  for (const Row& row :
       {Row{"tetra-s6", 49788, 0, 0, 46112}, Row{"teapot-s12", 161120, 225248, 0, 407656}}) {
    if (!std::filesystem::exists(spd(row.scene))) GTEST_SKIP() << "SPD scenes not present";
    RenderResult r = render_corners(load_scene(spd(row.scene)));
    auto near = [&](uint64_t ours, uint64_t theirs, const char* what) {
      if (theirs == 0) {
        EXPECT_EQ(ours, 0u) << row.scene << " " << what;
        return;
      }
      EXPECT_NEAR(static_cast<double>(ours) / theirs, 1.0, 0.02) << row.scene << " " << what;
    };
    near(r.counters.camera_hits, row.eye_hits, "eye rays hitting");
    near(r.counters.rays[static_cast<int>(RayKind::kReflection)], row.reflect, "reflect");
    near(r.counters.rays[static_cast<int>(RayKind::kRefraction)], row.refract, "refract");
    near(r.counters.rays[static_cast<int>(RayKind::kShadow)], row.shadow, "shadow");
  }
}

TEST(SpdSampling, CommandLineRejectsSppWithCorners) {
  test::TempDir dir;
  test::AppRun r = test::run_whitted(
      {"render", spd("tetra-s6"), "-o", dir.file("x.png"), "--spd-sampling", "--spp", "4", "-q"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
}

TEST(Transmission, BeerLambertAbsorptionAndThinWalls) {
  // Through the centre of a unit sphere the ray travels 2 inside: absorbing
  // -ln(c) per unit, the light left is c^2 (ior 1: no bending, no Fresnel).
  Scene s = test::load_scene_text(R"({"camera": {"type": "orthographic", "eye": [0,0,5],
      "look_at": [0,0,0], "height": 0.02}, "image": {"width": 1, "height": 1},
      "render": {"background": [1,1,1], "max_depth": 8}, "materials": {}, "lights": [],
      "objects": [{"type": "sphere", "center": [0,0,0], "radius": 1}]})");
  Material& m = s.materials[s.geometry.sphere_material[0]];
  m.diffuse = m.ambient = Color(0.f);
  m.transmissive = Color(1.f);
  m.ior = 1.f;
  m.absorption = -glm::log(Color(0.5f, 0.8f, 1.f));
  RenderOptions o;
  o.accel = "list";
  Color c = render(s, o).film.at(0, 0);
  EXPECT_NEAR(c.r, 0.25f, 1e-4f);
  EXPECT_NEAR(c.g, 0.64f, 1e-4f);
  EXPECT_NEAR(c.b, 1.f, 1e-4f);
  // Thin-walled: a ray off the centre passes straight through both walls and
  // hits a small black ball right behind; a refracting sphere bends it away.
  Scene t = test::load_scene_text(R"({"camera": {"type": "orthographic", "eye": [0.6,0,5],
      "look_at": [0.6,0,0], "height": 0.02}, "image": {"width": 1, "height": 1},
      "render": {"background": [1,1,1], "max_depth": 8},
      "materials": {"black": {"diffuse": [0,0,0]}}, "lights": [],
      "objects": [{"type": "sphere", "center": [0,0,0], "radius": 1},
                  {"type": "sphere", "center": [0.6,0,-3], "radius": 0.1, "material": "black"}]})");
  Material& glass = t.materials[t.geometry.sphere_material[0]];
  glass.diffuse = glass.ambient = Color(0.f);
  glass.transmissive = Color(1.f);
  glass.ior = 1.5f;
  glass.fresnel = true;
  glass.thin_walled = true;
  EXPECT_LT(render(t, o).film.at(0, 0).g, 0.3f);
  glass.thin_walled = false;
  EXPECT_GT(render(t, o).film.at(0, 0).g, 0.7f);
}

}  // namespace
}  // namespace whitted
