// A NaN or infinite radiance never reaches the film silently: counted, the
// first pixel reported, the pixel written as the scene's error colour.

#include "render/renderer.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace whitted {
namespace {

constexpr const char* kScene = R"({"camera": {"type": "perspective", "eye": [0,0,5],
    "look_at": [0,0,0], "fov_y_deg": 40}, "image": {"width": 16, "height": 12},
    "render": {"error_color": [0, 1, 0]},
    "materials": {}, "lights": [{"type": "point", "position": [2,3,4]}],
    "objects": [{"type": "sphere", "center": [0,0,0], "radius": 1}]})";

TEST(NonFiniteRadiance, IsCountedReportedAndReplaced) {
  Scene s = test::load_scene_text(kScene);
  s.lights[0].radiance = Color(INFINITY);  // what no loader accepts, but arithmetic can reach
  for (RenderOptions::Aa aa : {RenderOptions::Aa::kUniform, RenderOptions::Aa::kAdaptive}) {
    RenderOptions o;
    o.aa = aa;
    o.threads = 1;
    const RenderResult one = render(s, o);
    o.threads = 2;
    const RenderResult two = render(s, o);
    ASSERT_GT(one.nonfinite_pixels, 0u);
    EXPECT_EQ(two.nonfinite_pixels, one.nonfinite_pixels);
    EXPECT_EQ(two.film.rgb, one.film.rgb);
    EXPECT_EQ(two.first_nonfinite_x, one.first_nonfinite_x);
    EXPECT_EQ(two.first_nonfinite_y, one.first_nonfinite_y);
    uint64_t green = 0, first = UINT64_MAX;
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 16; ++x) {
        const Color c = one.film.at(x, y);
        ASSERT_TRUE(is_finite(c)) << x << ", " << y;
        if (c == Color(0, 1, 0)) {
          ++green;
          first = std::min(first, uint64_t(y) * 16 + uint64_t(x));
        }
      }
    EXPECT_EQ(green, one.nonfinite_pixels);
    EXPECT_EQ(first, uint64_t(one.first_nonfinite_y) * 16 + uint64_t(one.first_nonfinite_x));
  }
  // A finite scene reports none.
  const RenderResult fine = render(test::load_scene_text(kScene), RenderOptions{});
  EXPECT_EQ(fine.nonfinite_pixels, 0u);
  EXPECT_EQ(fine.first_nonfinite_x, -1);
}

TEST(NonFiniteRadiance, ErrorColourOptionIsChecked) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", kScene);
  EXPECT_EQ(
      test::run_whitted({"render", scene, "-o", dir.file("x.png"), "-q", "--error-color", "1,0"})
          .exit_code,
      2);
  EXPECT_EQ(test::run_whitted(
                {"render", scene, "-o", dir.file("x.png"), "-q", "--error-color", "1,nan,0"})
                .exit_code,
            2);
  const test::AppRun ok =
      test::run_whitted({"render", scene, "-o", dir.file("x.png"), "-q", "--error-color", "1,1,0",
                         "--stats", dir.file("x.stats")});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  std::ifstream in(dir.file("x.stats"));
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("\"nonfinite\""), std::string::npos);
  EXPECT_NE(text.str().find("\"pixels\": 0"), std::string::npos) << text.str();
}

}  // namespace
}  // namespace whitted
