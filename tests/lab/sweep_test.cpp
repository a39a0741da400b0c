// `whitted sweep`: the knob grid, the error metrics, the Pareto frontier, and
// the command's files and exit codes.

#include "lab/sweep.h"
#include "core/error.h"
#include "image/image_io.h"
#include "image/metrics.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace whitted {
namespace {

TEST(SweepKnobs, AxesAreValidatedBeforeAnyRendering) {
  EXPECT_THROW(parse_axis("aa"), InputError);
  EXPECT_THROW(parse_axis("colour=red"), InputError);
  EXPECT_THROW(parse_axis("aa=uniform"), InputError);
  EXPECT_THROW(parse_axis("aa=adaptive:0.1:9"), InputError);
  EXPECT_THROW(parse_axis("depth=0"), InputError);
  EXPECT_THROW(parse_axis("cutoff=-1"), InputError);
  EXPECT_THROW(parse_axis("accel=octopus"), InputError);
  EXPECT_THROW(parse_axis("numerics=sloppy"), InputError);
  const SweepAxis a = parse_axis("aa=none,uniform:16,adaptive:0.1:3");
  EXPECT_EQ(a.values.size(), 3u);
}

TEST(SweepKnobs, AxesVaryOneKnobAtATimeAndProductsCombineThem) {
  const std::vector<SweepAxis> axes = {parse_axis("aa=uniform:4,uniform:16,adaptive:0.1:2"),
                                       parse_axis("depth=2,5")};
  // The default (uniform:4) appears once however many axes contain it.
  const std::vector<SweepSetting> one = sweep_settings(axes, false);
  ASSERT_EQ(one.size(), 1u + 2u + 2u);
  EXPECT_EQ(one[0].label(), "uniform:4 bvh");
  EXPECT_EQ(one[2].label(), "adaptive:0.1:2 bvh");
  EXPECT_EQ(one[3].label(), "uniform:4 depth=2 bvh");
  const std::vector<SweepSetting> all = sweep_settings(axes, true);
  EXPECT_EQ(all.size(), 3u * 2u);
  EXPECT_GT(sweep_settings({}, false).size(), 25u) << "the default sweep covers NUMERICS.md 2.3";
}

TEST(ErrorMetrics, KnownDifferences) {
  const int w = 4, h = 2;
  const std::vector<float> ref(3 * w * h, 0.5f);
  const ErrorMetrics same = error_metrics(ref, ref, w, h);
  EXPECT_EQ(same.mse, 0.0);
  EXPECT_TRUE(std::isinf(same.psnr));
  EXPECT_EQ(same.flip_mean, 0.0);

  std::vector<float> brighter(ref.size(), 0.6f);
  const ErrorMetrics e = error_metrics(ref, brighter, w, h);
  EXPECT_NEAR(e.mse, 0.01, 1e-7);
  EXPECT_NEAR(e.rmse, 0.1, 1e-6);
  EXPECT_NEAR(e.rel_mse, 0.01 / (0.51 * 0.51), 1e-6);
  const double srgb = double(linear_to_srgb(0.6f)) - linear_to_srgb(0.5f);
  EXPECT_NEAR(e.psnr, -10.0 * std::log10(srgb * srgb), 1e-4);
  EXPECT_GT(e.flip_mean, 0.0);

  brighter[4] = NAN;
  brighter[9] = INFINITY;
  const ErrorMetrics bad = error_metrics(ref, brighter, w, h);
  EXPECT_EQ(bad.nonfinite, 2u);
  EXPECT_NEAR(bad.mse, 0.01, 1e-7) << "non-finite pixels are counted, not averaged";
  EXPECT_TRUE(std::isfinite(bad.flip_mean));
}

SweepResult result(const char* aa_value, double seconds, double flip, bool robust = true) {
  SweepResult r;
  r.setting = sweep_settings({parse_axis(std::string("aa=") + aa_value)}, true).front();
  r.render_s = seconds;
  r.error.flip_mean = flip;
  r.robust = robust;
  return r;
}

TEST(SweepFrontier, KeepsOnlySettingsNothingBeatsAndNeverUnrobustOnes) {
  std::vector<SweepResult> rs = {result("none", 1.0, 0.10), result("uniform:4", 2.0, 0.05),
                                 result("uniform:16", 3.0, 0.06),  // slower and worse
                                 result("uniform:64", 4.0, 0.01),
                                 result("adaptive:0.1:2", 1.5, 0.001, false)};  // NaN pixels
  mark_frontier(rs, SweepMetric::kFlip);
  EXPECT_TRUE(rs[0].frontier);
  EXPECT_TRUE(rs[1].frontier);
  EXPECT_FALSE(rs[2].frontier);
  EXPECT_TRUE(rs[3].frontier);
  EXPECT_FALSE(rs[4].frontier) << "a setting with robustness counters never enters";
  const SweepResult* best = fastest_within(rs, SweepMetric::kFlip, 0.05);
  ASSERT_NE(best, nullptr);
  EXPECT_EQ(best->setting.aa_label(), "uniform:4");
  EXPECT_EQ(fastest_within(rs, SweepMetric::kFlip, 0.0001), nullptr);
}

constexpr const char* kScene = R"({"camera": {"type": "perspective", "eye": [0,0,6],
    "look_at": [0,0,0], "fov_y_deg": 40}, "image": {"width": 24, "height": 18},
    "materials": {"m": {"diffuse": [0.8,0.3,0.2], "reflective": 0.3}},
    "lights": [{"type": "point", "position": [3,4,5]}],
    "objects": [{"type": "sphere", "center": [0,0,0], "radius": 1.2, "material": "m"},
                {"type": "sphere", "center": [1.5,1,-1], "radius": 0.5, "material": "m"}]})";

TEST(SweepCommand, WritesTheCsvPlotAndReference) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", kScene);
  const test::AppRun r = test::run_whitted(
      {"sweep", scene, "--knobs", "aa=none,uniform:4,adaptive:0.1:2", "--knobs", "depth=1,4",
       "--repeats", "1", "--csv", dir.file("s.csv"), "--plot", dir.file("s.png"),
       "--save-reference", dir.file("ref.exr"), "--target-error", "1", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir.file("s.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("scene,config,aa,", 0), 0u) << line;
  int rows = 0, frontier = 0;
  while (std::getline(in, line)) {
    ++rows;
    frontier += line.back() == '1';
  }
  EXPECT_EQ(rows, 5);
  EXPECT_GE(frontier, 1);
  const ImageData plot = read_image(dir.file("s.png"));
  EXPECT_GT(plot.width, 100);
  // The saved reference is the one a later sweep can reuse; nothing reaches 0 error.
  const test::AppRun again =
      test::run_whitted({"sweep", scene, "--knobs", "aa=none", "--repeats", "1", "--reference",
                         dir.file("ref.exr"), "--target-error", "0", "-q"});
  EXPECT_EQ(again.exit_code, 1) << again.err;
  const test::AppRun wrong_size =
      test::run_whitted({"sweep", scene, "--knobs", "aa=none", "--width", "10", "--reference",
                         dir.file("ref.exr"), "-q"});
  EXPECT_EQ(wrong_size.exit_code, 2);
  EXPECT_NE(wrong_size.err.find("ref.exr"), std::string::npos) << wrong_size.err;
}

}  // namespace
}  // namespace whitted
