// The renderer's side of interruption: a stop request leaves whole tiles (rows
// when adaptive) done and the rest untouched, and resuming from any such state
// gives the film of an uninterrupted render, bit for bit.

#include "render/fingerprint.h"
#include "render/renderer.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>

namespace whitted {
namespace {

constexpr const char* kScene = R"({"camera": {"type": "perspective", "eye": [0,1,5],
    "look_at": [0,0,0], "fov_y_deg": 40}, "image": {"width": 70, "height": 45},
    "render": {"background": [0.2, 0.3, 0.4], "spp": 2},
    "materials": {"glass": {"diffuse": [0,0,0], "transmissive": 0.9, "fresnel": true},
                  "mirror": {"reflective": 0.8}},
    "lights": [{"type": "point", "position": [2,3,4]}],
    "objects": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "glass"},
                {"type": "sphere", "center": [1.5,0,-1], "radius": 0.6, "material": "mirror"},
                {"type": "plane", "point": [0,-1,0], "normal": [0,1,0]}]})";

class StopAndResume : public testing::TestWithParam<RenderOptions::Aa> {};

TEST_P(StopAndResume, GivesTheUninterruptedFilm) {
  const Scene s = test::load_scene_text(kScene);
  RenderOptions o;
  o.aa = GetParam();
  o.threads = 2;
  const RenderResult whole = render(s, o);
  EXPECT_FALSE(whole.stopped);
  EXPECT_TRUE(std::all_of(whole.done.begin(), whole.done.end(), [](uint8_t d) { return d; }));

  for (int stop_after : {0, 1, 3, 7}) {
    std::atomic<bool> stop{stop_after == 0};
    RenderOptions first = o;
    first.stop = &stop;
    first.progress = [&](int done, int) {
      if (done >= stop_after) stop = true;
    };
    const RenderResult part = render(s, first);
    const auto finished = std::count(part.done.begin(), part.done.end(), uint8_t{1});
    ASSERT_TRUE(part.stopped) << "stop after " << stop_after;
    EXPECT_LT(finished, static_cast<long>(part.done.size()));
    if (stop_after == 0) {
      EXPECT_EQ(finished, 0);
    }
    for (size_t i = 0; i < part.done.size(); ++i)
      if (part.done[i]) {
        ASSERT_EQ(part.film.rgb[3 * i], whole.film.rgb[3 * i]) << i;
        ASSERT_EQ(part.film.rgb[3 * i + 2], whole.film.rgb[3 * i + 2]) << i;
      }

    RenderOptions second = o;
    second.threads = 1;  // any thread count
    second.resume_film = &part.film;
    second.resume_done = &part.done;
    const RenderResult resumed = render(s, second);
    EXPECT_FALSE(resumed.stopped);
    EXPECT_EQ(resumed.resumed_pixels, static_cast<uint64_t>(finished));
    EXPECT_EQ(resumed.film.rgb, whole.film.rgb) << "stop after " << stop_after;
    // Interrupted again at once, a resumed render keeps everything it was given.
    std::atomic<bool> at_once{true};
    RenderOptions again = second;
    again.stop = &at_once;
    const RenderResult kept = render(s, again);
    EXPECT_EQ(kept.done, part.done);
    // Only what was missing is traced again.
    if (finished > 0) {
      EXPECT_LT(resumed.counters.total(), whole.counters.total());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Samplers, StopAndResume,
                         testing::Values(RenderOptions::Aa::kUniform, RenderOptions::Aa::kAdaptive),
                         [](const auto& p) {
                           return p.param == RenderOptions::Aa::kUniform ? "uniform" : "adaptive";
                         });

TEST(Fingerprint, FollowsWhatChangesPixelsOnly) {
  const Scene s = test::load_scene_text(kScene);
  RenderOptions o;
  const uint64_t base = render_fingerprint(s, o);
  EXPECT_EQ(render_fingerprint(test::load_scene_text(kScene), o), base);  // stable
  RenderOptions threads = o;
  threads.threads = 7;
  EXPECT_EQ(render_fingerprint(s, threads), base);
  RenderOptions seed = o;
  seed.seed = 1;
  EXPECT_NE(render_fingerprint(s, seed), base);
  RenderOptions aa = o;
  aa.aa = RenderOptions::Aa::kAdaptive;
  EXPECT_NE(render_fingerprint(s, aa), base);
  Scene moved = s;
  moved.geometry.sphere_radius[0] = std::nextafter(moved.geometry.sphere_radius[0], 2.f);
  EXPECT_NE(render_fingerprint(moved, o), base);
  Scene lit = s;
  lit.lights[0].radiance *= 2.f;
  EXPECT_NE(render_fingerprint(lit, o), base);
  Scene bigger = s;
  bigger.image.width += 1;
  EXPECT_NE(render_fingerprint(bigger, o), base);
  Scene shinier = s;
  shinier.materials.back().shininess += 1;
  EXPECT_NE(render_fingerprint(shinier, o), base);
}

}  // namespace
}  // namespace whitted
