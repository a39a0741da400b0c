// RenderPlan: each skip leaves every pixel as it was (bit for bit) while
// changing the work, on scenes that do not need the skipped feature, and
// switching skips off changes no pixel on a scene that needs them all.

#include "render/plan.h"
#include "core/error.h"
#include "render/renderer.h"
#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>

namespace whitted {
namespace {

constexpr const char* kDiffuseSpheres = R"({"camera": {"type": "perspective", "eye": [0,1,7],
    "look_at": [0,0,0], "fov_y_deg": 40}, "image": {"width": 40, "height": 30},
    "render": {"max_depth": 5},
    "materials": {"a": {"diffuse": [0.8,0.2,0.2]}, "b": {"diffuse": [0.2,0.7,0.3],
      "specular": [0.5,0.5,0.5], "shininess": 30}},
    "lights": [{"type": "point", "position": [4,5,3]}, {"type": "directional",
      "direction": [0.3,-1,-0.2]}],
    "objects": [%s]})";

std::string diffuse_spheres(int count) {
  std::string objects;
  for (int i = 0; i < count; ++i)
    objects += std::string(i ? "," : "") + R"({"type": "sphere", "center": [)" +
               std::to_string(-2.5 + 1.25 * i) + R"(, 0, 0], "radius": 0.6, "material": ")" +
               (i % 2 ? "b" : "a") + "\"}";
  std::string text = kDiffuseSpheres;
  text.replace(text.find("%s"), 2, objects);
  return text;
}

RenderResult render_with(const Scene& s, const std::string& off) {
  RenderOptions o;
  o.plan = PlanSwitches::parse_off(off);
  o.threads = 1;
  return render(s, o);
}

uint64_t rays(const RenderResult& r, RayKind k) {
  return r.counters.of(k);
}

TEST(RenderPlan, EachSkipChangesTheWorkButNoPixel) {
  const Scene s = test::load_scene_text(diffuse_spheres(5));
  const RenderResult on = render_with(s, "");
  EXPECT_FALSE(on.plan.reflection);
  EXPECT_FALSE(on.plan.refraction);
  EXPECT_EQ(rays(on, RayKind::kReflection), 0u);
  EXPECT_EQ(rays(on, RayKind::kRefraction), 0u);

  const RenderResult back = render_with(s, "back-lights");
  EXPECT_EQ(back.film.rgb, on.film.rgb);
  EXPECT_GT(rays(back, RayKind::kShadow), rays(on, RayKind::kShadow));

  const RenderResult reflection = render_with(s, "reflection");
  EXPECT_EQ(reflection.film.rgb, on.film.rgb);
  EXPECT_GT(rays(reflection, RayKind::kReflection), 0u);
  EXPECT_EQ(rays(reflection, RayKind::kRefraction), 0u);

  const RenderResult refraction = render_with(s, "refraction");
  EXPECT_EQ(refraction.film.rgb, on.film.rgb);
  EXPECT_GT(rays(refraction, RayKind::kRefraction), 0u);

  const RenderResult all = render_with(s, "all");
  EXPECT_EQ(all.film.rgb, on.film.rgb);
  EXPECT_GT(all.counters.total(), reflection.counters.total());
}

TEST(RenderPlan, NoStructureWithoutBoundedPrimitivesAndNoShadowRaysWithoutLights) {
  // Measured: a structure beats brute force from one small primitive up, so
  // only a scene of planes goes without one.
  const Scene few = test::load_scene_text(diffuse_spheres(3));
  EXPECT_EQ(render_with(test::load_scene_text(diffuse_spheres(1)), "").plan.accel,
            default_accelerator());
  std::string planes = kDiffuseSpheres;
  planes.replace(planes.find("%s"), 2,
                 R"({"type": "plane", "point": [0,-1,0], "normal": [0,1,0], "material": "a"})");
  const Scene flat = test::load_scene_text(planes);
  const RenderResult on = render_with(flat, "");
  EXPECT_EQ(on.plan.accel, "list");
  EXPECT_FALSE(on.plan.accel_reason.empty());
  const RenderResult off = render_with(flat, "brute-force");
  EXPECT_EQ(off.plan.accel, default_accelerator());
  EXPECT_EQ(off.film.rgb, on.film.rgb);

  Scene dark = few;
  dark.lights.clear();
  const RenderResult unlit = render_with(dark, "");
  EXPECT_FALSE(unlit.plan.shadow_rays);
  EXPECT_EQ(rays(unlit, RayKind::kShadow), 0u);
  const RenderResult unlit_off = render_with(dark, "shadow-rays");
  EXPECT_TRUE(unlit_off.plan.shadow_rays);
  EXPECT_EQ(unlit_off.film.rgb, unlit.film.rgb);
}

TEST(RenderPlan, SwitchingSkipsOffChangesNoPixelWhereTheSceneNeedsThem) {
  // The showcase has mirrors, Fresnel glass, spheres, quadrics and triangles.
  Scene s = load_scene(test::source_path("scenes/showcase.json"));
  s.image = {64, 48};
  s.settings.spp = 1;
  const RenderResult on = render_with(s, "");
  EXPECT_TRUE(on.plan.reflection);
  EXPECT_TRUE(on.plan.refraction);
  EXPECT_TRUE(on.plan.has_fresnel);
  for (const char* off : {"back-lights", "reflection", "refraction", "all"}) {
    const RenderResult r = render_with(s, off);
    EXPECT_EQ(r.film.rgb, on.film.rgb) << off;
    EXPECT_GT(r.counters.total(), on.counters.total()) << off;
  }
}

TEST(RenderPlan, UnknownSkipsAreAnError) {
  EXPECT_THROW(PlanSwitches::parse_off("reflections"), InputError);
  const PlanSwitches s = PlanSwitches::parse_off("reflection,brute-force");
  EXPECT_FALSE(s.on(Skip::kReflection));
  EXPECT_FALSE(s.on(Skip::kBruteForce));
  EXPECT_TRUE(s.on(Skip::kBackLights));
  const PlanSwitches all = PlanSwitches::parse_off("all");
  for (bool e : all.enabled) EXPECT_FALSE(e);
  const std::string text = RenderPlan{}.describe();
  for (const char* name : kSkipNames) EXPECT_NE(text.find(name), std::string::npos) << name;
}

}  // namespace
}  // namespace whitted

namespace whitted {
namespace {

// The shadow cache answers a shadow ray from its light's last occluder when that
// primitive occludes it; the answer must be the traversal's, for every structure,
// with either sampler and any thread count, and the cache must actually answer.
TEST(ShadowCache, AnswersShadowRaysWithoutChangingAPixel) {
  // A row of spheres behind one another as seen from the point light: most
  // shadow rays from the back ones are blocked by the same front sphere.
  std::string objects;
  for (int i = 0; i < 8; ++i)
    objects += std::string(i ? "," : "") + R"({"type": "sphere", "center": [)" +
               std::to_string(-2.0 + 0.6 * i) + R"(, 0, )" + std::to_string(-0.5 * i) +
               R"(], "radius": 0.45, "material": "a"})";
  // A floor they cast their shadows on.
  objects += R"(, {"type": "triangle", "vertices": [[-9,-0.5,-9],[9,-0.5,-9],[9,-0.5,9]],
      "material": "b"}, {"type": "triangle", "vertices": [[-9,-0.5,-9],[9,-0.5,9],[-9,-0.5,9]],
      "material": "b"})";
  std::string text = kDiffuseSpheres;
  text.replace(text.find("%s"), 2, objects);
  Scene s = test::load_scene_text(text);
  // Lights from above, so the floor is largely in the spheres' shadows.
  s.lights[0].position = Vec3(0.2f, 3.f, -1.f);
  s.lights[1].direction = glm::normalize(Vec3(0.1f, -1.f, 0.05f));
  s.image = {64, 48};
  for (const char* accel : {"bvh", "bvh4", "kdtree", "octree", "grid", "list", "embree"}) {
    for (const RenderOptions::Aa aa : {RenderOptions::Aa::kUniform, RenderOptions::Aa::kAdaptive}) {
      RenderOptions o;
      o.accel = accel;
      o.aa = aa;
      o.threads = 1;
      const RenderResult on = render(s, o);
      o.threads = 2;
      const RenderResult on2 = render(s, o);
      o.plan = PlanSwitches::parse_off("shadow-cache");
      const RenderResult off = render(s, o);
      const std::string what =
          std::string(accel) + (aa == RenderOptions::Aa::kUniform ? " uniform" : " adaptive");
      EXPECT_EQ(on.film.rgb, off.film.rgb) << what;
      EXPECT_EQ(on2.film.rgb, off.film.rgb) << what;
      EXPECT_EQ(on.counters.of(RayKind::kShadow), off.counters.of(RayKind::kShadow)) << what;
      EXPECT_EQ(off.counters.shadow_cache_hits, 0u) << what;
      // Tiles (rows) own their caches, so the count does not depend on threads.
      EXPECT_EQ(on.counters.shadow_cache_hits, on2.counters.shadow_cache_hits) << what;
      // Embree cannot name its occluder, and brute force has no traversal to save.
      if (std::string(accel) == "embree" || std::string(accel) == "list")
        EXPECT_EQ(on.counters.shadow_cache_hits, 0u) << what;
      else
        EXPECT_GE(on.counters.shadow_cache_hits, 20u) << what;  // 56-57 measured
    }
  }
}

}  // namespace
}  // namespace whitted
