#include "image/tonemap.h"

#include "image/image_io.h"
#include "test_util.h"

#include <gtest/gtest.h>

namespace whitted {
namespace {

TEST(Tonemap, EveryOperatorMapsIntoTheUnitRangeAndIsMonotonicOnGrey) {
  for (const char* name : {"clamp", "reinhard", "aces", "agx", "pbr-neutral"}) {
    SCOPED_TRACE(name);
    const std::optional<Tonemap> op = parse_tonemap(name);
    ASSERT_TRUE(op);
    EXPECT_STREQ(tonemap_name(*op), name);
    float previous = -1.f;
    for (float x = 0.f; x < 1e4f; x = x * 1.5f + 1e-3f) {
      const Color c = tonemap(Color(x), *op);
      EXPECT_GE(c.r, 0.f);
      EXPECT_LE(c.r, 1.f);
      EXPECT_GE(c.r, previous - 1e-6f) << x;
      previous = c.r;
    }
    const Color nan_safe = tonemap(Color(-1.f), *op);
    EXPECT_GE(nan_safe.r, 0.f);
  }
  EXPECT_FALSE(parse_tonemap("filmic"));
}

TEST(Tonemap, KnownValues) {
  EXPECT_EQ(tonemap(Color(0.25f, 2.f, 0.5f), Tonemap::kClamp), Color(0.25f, 1.f, 0.5f));
  EXPECT_FLOAT_EQ(tonemap(Color(1.f), Tonemap::kReinhard).r, 0.5f);
  // PBR Neutral: below the compression start only the offset 0.04 is taken off
  // (for a minimum of at least 0.08), so mid tones keep their hue and ratios.
  const Color mid = tonemap(Color(0.5f, 0.3f, 0.1f), Tonemap::kPbrNeutral);
  EXPECT_NEAR(mid.r, 0.46f, 1e-6f);
  EXPECT_NEAR(mid.g, 0.26f, 1e-6f);
  EXPECT_NEAR(mid.b, 0.06f, 1e-6f);
  // ... and bright values compress towards 1 without clipping.
  EXPECT_LT(tonemap(Color(10.f), Tonemap::kPbrNeutral).r, 1.f);
  EXPECT_GT(tonemap(Color(10.f), Tonemap::kPbrNeutral).r, 0.95f);
  // ACES (Narkowicz): 0.18 grey maps near 0.27; AgX keeps grey grey.
  EXPECT_NEAR(tonemap(Color(0.18f), Tonemap::kAces).r, 0.2669f, 1e-3f);
  const Color agx = tonemap(Color(0.18f), Tonemap::kAgx);
  EXPECT_NEAR(agx.r, agx.g, 1e-3f);
  EXPECT_NEAR(agx.g, agx.b, 1e-3f);
}

TEST(Exposure, ScalesTheExrAndTheTonemapShapesOnlyThePng) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", R"({
    "camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "height": 1},
    "image": {"width": 4, "height": 4},
    "materials": {"e": {"diffuse": [0, 0, 0], "emission": [0.75, 0.5, 0.25]}},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 2, "material": "e"}]})");
  const std::string plain = dir.file("p.exr"), bright = dir.file("b.exr");
  ASSERT_EQ(test::run_whitted({"render", scene, "-o", plain, "-q"}).exit_code, 0);
  ASSERT_EQ(test::run_whitted({"render", scene, "-o", bright, "-q", "--exposure", "2"}).exit_code,
            0);
  const ImageData p = read_image(plain), b = read_image(bright);
  ASSERT_EQ(p.pixels.size(), b.pixels.size());
  for (size_t i = 0; i < p.pixels.size(); ++i) EXPECT_FLOAT_EQ(b.pixels[i], 4.f * p.pixels[i]);
  EXPECT_FLOAT_EQ(p.pixels[0], 0.75f);  // the emission, exactly
  // PNG: clamp clips the exposed 3.0 red, Reinhard keeps it below white.
  const std::string clamp = dir.file("c.png"), reinhard = dir.file("r.png");
  ASSERT_EQ(test::run_whitted({"render", scene, "-o", clamp, "-q", "--exposure", "2"}).exit_code,
            0);
  ASSERT_EQ(test::run_whitted(
                {"render", scene, "-o", reinhard, "-q", "--exposure", "2", "--tonemap", "reinhard"})
                .exit_code,
            0);
  EXPECT_FLOAT_EQ(read_image(clamp).pixels[0], 1.f);
  const ImageData r = read_image(reinhard);
  EXPECT_NEAR(r.pixels[0], linear_to_srgb(3.f / 4.f), 1.f / 255.f);
  EXPECT_EQ(
      test::run_whitted({"render", scene, "-o", clamp, "-q", "--tonemap", "filmic"}).exit_code, 2);
}

}  // namespace
}  // namespace whitted
