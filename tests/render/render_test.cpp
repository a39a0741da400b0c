// Pixel values of tiny analytic scenes, and thread-count determinism.

#include "render/renderer.h"

#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cstring>

namespace whitted {
namespace {

Film render_text(const std::string& json, int threads = 0) {
  Scene scene = test::load_scene_text(json);
  RenderOptions opt;
  opt.threads = threads;
  return render(scene, opt).film;
}

const char* kOrthoCamera =
    R"("camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "height": 2.5},
       "image": {"width": 40, "height": 40})";

TEST(Render, LambertSphereUnderDirectionalLightIsKdCosTheta) {
  const std::string json = std::string("{") + kOrthoCamera + R"(,
    "render": {"background": [0.1, 0.2, 0.3]},
    "materials": {"m": {"diffuse": [0.8, 0.6, 0.4]}},
    "lights": [{"type": "directional", "direction": [-1, -1, -2]}],
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}]})";
  Film film = render_text(json);
  const DVec3 l = -glm::normalize(DVec3(-1, -1, -2));
  int on_sphere = 0;
  for (int y = 0; y < film.height; ++y) {
    for (int x = 0; x < film.width; ++x) {
      // Pixel centre on the view plane (height 2.5, square image).
      double px = ((x + 0.5) / film.width * 2 - 1) * 1.25,
             py = (1 - (y + 0.5) / film.height * 2) * 1.25;
      double r2 = px * px + py * py;
      Color c = film.at(x, y);
      if (r2 > 1.0 - 1e-3 && r2 < 1.0 + 1e-3) continue;  // silhouette pixels
      if (r2 > 1.0) {
        EXPECT_EQ(c, Color(0.1f, 0.2f, 0.3f)) << x << "," << y;
        continue;
      }
      ++on_sphere;
      DVec3 n(px, py, std::sqrt(1.0 - r2));
      double cos_theta = std::max(0.0, glm::dot(n, l));
      EXPECT_NEAR(c.r, 0.8 * cos_theta, 2e-6) << x << "," << y;
      EXPECT_NEAR(c.g, 0.6 * cos_theta, 2e-6) << x << "," << y;
      EXPECT_NEAR(c.b, 0.4 * cos_theta, 2e-6) << x << "," << y;
    }
  }
  EXPECT_GT(on_sphere, 700);
}

TEST(Render, MirrorPlaneReturnsKrTimesBackground) {
  Film film = render_text(R"({
    "camera": {"type": "perspective", "eye": [0, 2, 3], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 30},
    "image": {"width": 16, "height": 12},
    "render": {"background": [0.2, 0.4, 0.6]},
    "materials": {"mirror": {"diffuse": [0, 0, 0], "reflective": [0.5, 0.25, 1.0]}},
    "lights": [],
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "mirror"}]})");
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x) {
      Color c = film.at(x, y);
      EXPECT_FLOAT_EQ(c.r, 0.5f * 0.2f);
      EXPECT_FLOAT_EQ(c.g, 0.25f * 0.4f);
      EXPECT_FLOAT_EQ(c.b, 1.0f * 0.6f);
    }
}

std::string index_matched_glass(int max_depth, float kt, float min_contribution) {
  return std::string("{") + kOrthoCamera + R"(,
    "render": {"background": [1, 0.5, 0.25], "max_depth": )" +
         std::to_string(max_depth) + R"(, "min_contribution": )" +
         std::to_string(min_contribution) + R"(},
    "materials": {"g": {"diffuse": [0, 0, 0], "transmissive": )" +
         std::to_string(kt) + R"(, "ior": 1.0}},
    "lights": [],
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "g"}]})";
}

TEST(Render, DepthLimitCountsTheCameraRayAsDepthOne) {
  // Index-matched glass: the ray crosses two surfaces, so it needs depth 3 to reach the sky.
  Color centre3 = render_text(index_matched_glass(3, 1.f, 0.f)).at(20, 20);
  EXPECT_FLOAT_EQ(centre3.r, 1.f);
  EXPECT_FLOAT_EQ(centre3.g, 0.5f);
  EXPECT_FLOAT_EQ(centre3.b, 0.25f);
  EXPECT_EQ(render_text(index_matched_glass(2, 1.f, 0.f)).at(20, 20), Color(0.f));
}

TEST(Render, ContributionCutoffSkipsRaysWhoseWeightFallsBelowIt) {
  Color full = render_text(index_matched_glass(5, 0.5f, 0.f)).at(20, 20);
  EXPECT_FLOAT_EQ(full.r, 0.25f);  // 0.5 x 0.5 x background
  EXPECT_FLOAT_EQ(render_text(index_matched_glass(5, 0.5f, 0.25f)).at(20, 20).r, 0.25f)
      << "weight 0.25 is not strictly below 0.25";
  EXPECT_EQ(render_text(index_matched_glass(5, 0.5f, 0.3f)).at(20, 20), Color(0.f));
}

TEST(Render, TheRayBudgetCutsASamplesTreeLikeASmallContribution) {
  // Index-matched glass at depth 5: each camera sample spawns two refraction
  // rays (in and out). A budget of one ray cuts the second, as a contribution
  // cut-off would, and counts the sample.
  Scene scene = test::load_scene_text(index_matched_glass(5, 1.f, 0.f));
  const RenderResult full = render(scene, RenderOptions{});
  EXPECT_EQ(full.counters.samples_cut, 0u);
  EXPECT_FLOAT_EQ(full.film.at(20, 20).r, 1.f);
  scene.settings.max_rays_per_sample = 1;
  const RenderResult cut = render(scene, RenderOptions{});
  EXPECT_GT(cut.counters.samples_cut, 0u);
  EXPECT_EQ(cut.film.at(20, 20), Color(0.f));
  EXPECT_LT(cut.counters.of(RayKind::kRefraction), full.counters.of(RayKind::kRefraction));
}

TEST(Render, PointLightAttenuationAndSpotCone) {
  const std::string base = R"({
    "camera": {"type": "orthographic", "eye": [0, 5, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "height": 4},
    "image": {"width": 41, "height": 41},
    "materials": {"m": {"diffuse": [0.5, 0.5, 0.5]}},
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "m"}],
    "lights": [)";
  Film point = render_text(
      base +
      R"({"type": "point", "position": [0, 2, 0], "intensity": 3, "attenuation": [0, 0, 1]}]})");
  EXPECT_NEAR(point.at(20, 20).r, 0.5 * 3 / 4.0, 1e-6) << "kd I / d^2 straight below";
  Film spot = render_text(
      base +
      R"({"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0], "inner_deg": 20, "outer_deg": 30}]})");
  EXPECT_NEAR(spot.at(20, 20).r, 0.5, 1e-6) << "inside the inner cone";
  EXPECT_EQ(spot.at(0, 20).r, 0.f) << "2 units off axis at height 2 is 45 degrees: outside";
  // At 25 degrees the smoothstep is halfway: 0.5.
  const float x25 = 2 * std::tan(25 * 3.14159265f / 180);
  const int px = 20 + static_cast<int>(std::lround(x25 / 4 * 41));
  const double xc = ((px + 0.5) / 41 * 2 - 1) * 2;
  const double cos_t = 2 / std::sqrt(4 + xc * xc);
  const double s = std::clamp(
      (cos_t - std::cos(30 * kPi / 180)) / (std::cos(20 * kPi / 180) - std::cos(30 * kPi / 180)),
      0.0, 1.0);
  EXPECT_NEAR(spot.at(px, 20).r, 0.5 * s * s * (3 - 2 * s) * cos_t, 1e-5);
}

TEST(Render, ShadowRaysAreBlockedByEveryObjectUnlessTransmissiveShadowsAreOn) {
  const std::string scene = R"({
    "camera": {"type": "orthographic", "eye": [0, 5, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "height": 4},
    "image": {"width": 9, "height": 9},
    "render": {"transmissive_shadows": TS},
    "materials": {"m": {"diffuse": [1, 1, 1]}, "glass": {"diffuse": [0, 0, 0], "transmissive": 0.5}},
    "lights": [{"type": "directional", "direction": [0, -1, 0]}],
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "m"},
                {"type": "triangle", "vertices": [[-10, 1, 10], [10, 1, 10], [0, 1, -10]], "material": "glass"}]})";
  auto with = [&](const char* ts) {
    std::string s = scene;
    s.replace(s.find("TS"), 2, ts);
    return s;
  };
  // The camera sees the glass triangle first; its refracted ray reaches the lit floor.
  Color blocked = render_text(with("false")).at(4, 4);
  Color attenuated = render_text(with("true")).at(4, 4);
  EXPECT_FLOAT_EQ(blocked.r, 0.f);
  EXPECT_FLOAT_EQ(attenuated.r, 0.5f * 0.5f) << "kt (view) x kt (shadow) x kd";
}

TEST(Render, ThreadCountDoesNotChangeASingleBit) {
  Scene scene = load_scene(test::source_path("scenes/showcase.json"));
  scene.image = {96, 72};
  scene.settings.spp = 4;
  RenderOptions one, two;
  one.threads = 1;
  two.threads = 2;
  two.tile_size = 8;
  Film a = render(scene, one).film, b = render(scene, two).film;
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_EQ(0, std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)));
}

}  // namespace
}  // namespace whitted
