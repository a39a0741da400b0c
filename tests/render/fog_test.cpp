// Fog (render.fog): each mode against its formula, in fog_keep and in renders
// at three distances, the height fog's closed form against quadrature, and the
// plan that leaves fog code out of scenes without fog.

#include "render/fog.h"

#include "render/plan.h"
#include "render/renderer.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace whitted {
namespace {

using Mode = RenderSettings::Fog::Mode;

/// An orthographic camera looking along -z at an emissive wall (emission E,
/// no lights, no ambient) `distance` away, in fog `fog_json`.
Color wall_through_fog(const std::string& fog_json, double distance) {
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      R"({"camera": {"type": "orthographic", "eye": [0, 0, %g], "look_at": [0, 0, 0], "height": 1},
      "image": {"width": 2, "height": 2}, "render": {"fog": %s},
      "materials": {"wall": {"diffuse": [0, 0, 0], "emission": [0.9, 0.6, 0.3]}},
      "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "wall"}]})",
      distance, fog_json.c_str());
  Scene scene = test::load_scene_text(buf);
  return render(scene, RenderOptions{}).film.at(0, 0);
}

Color expected(float f, Color fog) {
  return f * Color(0.9f, 0.6f, 0.3f) + (1.f - f) * fog;
}

TEST(Fog, EachModeMatchesItsFormulaAtThreeDistances) {
  const Color c(0.5f, 0.55f, 0.6f);
  for (double z : {2.0, 5.0, 9.0}) {
    const float lin = static_cast<float>(std::clamp((8.0 - z) / (8.0 - 3.0), 0.0, 1.0));
    const float ex = static_cast<float>(std::exp(-0.2 * z));
    const float ex2 = static_cast<float>(std::exp(-(0.2 * z) * (0.2 * z)));
    const Color a = wall_through_fog(
        R"({"mode": "linear", "start": 3, "end": 8, "color": [0.5, 0.55, 0.6]})", z);
    const Color b =
        wall_through_fog(R"({"mode": "exp", "density": 0.2, "color": [0.5, 0.55, 0.6]})", z);
    const Color d =
        wall_through_fog(R"({"mode": "exp2", "density": 0.2, "color": [0.5, 0.55, 0.6]})", z);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a[k], expected(lin, c)[k], 2e-6) << "linear z " << z;
      EXPECT_NEAR(b[k], expected(ex, c)[k], 2e-6) << "exp z " << z;
      EXPECT_NEAR(d[k], expected(ex2, c)[k], 2e-6) << "exp2 z " << z;
    }
  }
}

TEST(Fog, RaysThatLeaveTheSceneSeeTheFogColour) {
  RenderSettings::Fog fog;
  fog.mode = Mode::kExp;
  fog.density = 0.01f;
  EXPECT_EQ(fog_keep(fog, 0.f, Vec3(0.f), Vec3(0, 0, -1), kInfinity), 0.f);
  fog.mode = Mode::kLinear;
  fog.start = 1.f;
  fog.end = 1e6f;
  EXPECT_EQ(fog_keep(fog, 0.f, Vec3(0.f), Vec3(0, 0, -1), kInfinity), 0.f);
  EXPECT_EQ(fog_keep(fog, 0.f, Vec3(0.f), Vec3(0, 0, -1), 0.5f), 1.f) << "before start";
  // No density, no fog, even to infinity (0 x inf is not NaN here).
  fog.mode = Mode::kExp;
  fog.density = 0.f;
  EXPECT_EQ(fog_keep(fog, 0.f, Vec3(0.f), Vec3(0, 0, -1), kInfinity), 1.f);
  fog.mode = Mode::kExp2;
  EXPECT_EQ(fog_keep(fog, 0.f, Vec3(0.f), Vec3(0, 0, -1), kInfinity), 1.f);
}

/// The height fog's optical depth by Simpson's rule on a long finite segment.
double quadrature(double d, double base, double falloff, double y0, double dy, double z) {
  const int n = 200000;
  const double h = z / n;
  auto density = [&](double s) {
    const double y = y0 + s * dy;
    return y <= base ? d : d * std::exp(-(y - base) / falloff);
  };
  double sum = density(0) + density(z);
  for (int i = 1; i < n; ++i) sum += density(i * h) * (i % 2 ? 4 : 2);
  return sum * h / 3;
}

TEST(Fog, HeightFogDepthIsTheIntegralOfItsDensity) {
  struct Case {
    double y0, dy, z;
  };
  // Below the base going up through it, above it going down through it, level
  // above it, level below it, and steep.
  const Case cases[] = {{-2, 0.6, 10}, {3, -0.5, 12},  {1.5, 0, 7},
                        {-1, 0, 4},    {0.5, 0.99, 3}, {4, -0.1, 5}};
  for (const Case& c : cases) {
    const double got = height_fog_depth(0.3, 0.0, 0.8, c.y0, c.dy, c.z);
    const double want = quadrature(0.3, 0.0, 0.8, c.y0, c.dy, c.z);
    EXPECT_NEAR(got, want, 1e-6 * std::max(1.0, want)) << c.y0 << " " << c.dy << " " << c.z;
  }
  // Upward to infinity from above the base: d falloff e^(-(y0 - base)/falloff) / dy.
  EXPECT_NEAR(height_fog_depth(0.3, 0.0, 0.8, 1.0, 0.5, INFINITY),
              0.3 * 0.8 * std::exp(-1.0 / 0.8) / 0.5, 1e-12);
  EXPECT_EQ(height_fog_depth(0.3, 0.0, 0.8, 1.0, -0.5, INFINITY), INFINITY)
      << "down into the constant layer forever";
  // Down through a thousand falloffs to the base, then 2 units below it: d (falloff + 2),
  // with no 0 x inf on the way (the density grows by e^1000 along the segment).
  EXPECT_NEAR(height_fog_depth(0.3, 0.0, 0.01, 10.0, -1.0, 12.0), 0.3 * (0.01 + 2.0), 1e-12);
}

TEST(Fog, PlanLeavesTheFogCodeOutOfScenesWithoutFog) {
  Scene plain = test::load_scene_text(
      R"({"camera": {"type": "perspective", "eye": [0, 0, 5], "look_at": [0, 0, 0]},
      "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}]})");
  EXPECT_FALSE(make_plan(plain, "bvh").segment_walk);
  plain.settings.fog.mode = Mode::kExp2;
  EXPECT_TRUE(make_plan(plain, "bvh").segment_walk);
  EXPECT_FALSE(make_plan(plain, "bvh").interfaces);
}

TEST(Fog, BadFogIsAJsonPointerError) {
  const std::string head =
      R"({"camera": {"type": "perspective", "eye": [0, 0, 5], "look_at": [0, 0, 0]}, "render": {"fog": )";
  auto error_of = [&](const std::string& fog) {
    try {
      test::load_scene_text(head + fog + "}}");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(R"({"mode": "fast"})").find("/render/fog/mode"), std::string::npos);
  EXPECT_NE(error_of(R"({"mode": "linear", "start": 5, "end": 2})").find("/render/fog/end"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"mode": "exp"})").find("missing required key 'density'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"mode": "exp", "density": 1, "start": 2})").find("start"),
            std::string::npos);
}

}  // namespace
}  // namespace whitted
