// Our LDR-FLIP against the official tool's numbers on the 13 pairs of
// ../shared/flip (tolerances from its README).

#include "image/flip.h"
#include "image/heatmap.h"
#include "image/image_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace whitted {
namespace {

const std::string kFlipDir = std::string(WHITTED_SHARED_DIR) + "/flip/";

/// The tool's loading path: 8-bit sRGB RGB, decoded with the IEC curve.
std::vector<float> load_linear_rgb(const std::string& path, int& w, int& h) {
  const ImageData img = read_image(path);
  w = img.width;
  h = img.height;
  std::vector<float> rgb(static_cast<size_t>(w) * h * 3);
  for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i)
    for (int c = 0; c < 3; ++c) {
      const int src = std::min(c, img.channels - 1);  // grey expands to RGB
      rgb[3 * i + c] = srgb_to_linear(img.pixels[i * img.channels + src]);
    }
  return rgb;
}

nlohmann::json reference_pairs() {
  std::ifstream in(kFlipDir + "reference.json");
  return nlohmann::json::parse(in);
}

class FlipReference : public ::testing::TestWithParam<int> {};

TEST_P(FlipReference, MatchesTheOfficialTool) {
  if (!std::filesystem::exists(kFlipDir + "reference.json"))
    GTEST_SKIP() << "no " << kFlipDir << " (the shared FLIP reference data)";
  const nlohmann::json pair = reference_pairs()["pairs"][GetParam()];
  int w = 0, h = 0, tw = 0, th = 0;
  const std::vector<float> ref =
      load_linear_rgb(kFlipDir + pair["reference"].get<std::string>(), w, h);
  const std::vector<float> test =
      load_linear_rgb(kFlipDir + pair["test"].get<std::string>(), tw, th);
  ASSERT_EQ(w, tw);
  ASSERT_EQ(h, th);
  const FlipResult r = ldr_flip(ref, test, w, h, pair["ppd"].get<double>());
  const nlohmann::json& want = pair["flip"];
  double q1_tolerance = 5e-3;
  if (pair.contains("tolerance_override") &&
      pair["tolerance_override"].contains("weighted_quartile_1"))
    q1_tolerance = pair["tolerance_override"]["weighted_quartile_1"].get<double>();
  const std::string id = pair["id"].get<std::string>();
  EXPECT_NEAR(r.mean, want["mean"].get<double>(), 1e-3) << id;
  EXPECT_NEAR(r.weighted_median, want["weighted_median"].get<double>(), 5e-3) << id;
  EXPECT_NEAR(r.weighted_q1, want["weighted_quartile_1"].get<double>(), q1_tolerance) << id;
  EXPECT_NEAR(r.weighted_q3, want["weighted_quartile_3"].get<double>(), 5e-3) << id;
  EXPECT_NEAR(r.max, want["max"].get<double>(), 5e-3) << id;
  const double mean_double = pair["flip_mean_double_sum"].get<double>();
  if (mean_double > 0.0 && mean_double < 0.01) {  // small means: 1% relative (README step 4)
    EXPECT_NEAR(r.mean, mean_double, 0.01 * mean_double) << id;
  }
  if (want["mean"].get<double>() == 0.0) {  // identical images: exactly 0 everywhere
    EXPECT_EQ(r.max, 0.0) << id;
  }
}

INSTANTIATE_TEST_SUITE_P(Pairs, FlipReference, ::testing::Range(0, 13));

TEST(Flip, PerPixelMapsMatchTheTool) {
  if (!std::filesystem::exists(kFlipDir + "reference.json")) GTEST_SKIP() << "no " << kFlipDir;
  for (const char* id : {"pair04", "pair10", "pair12"}) {
    int w = 0, h = 0;
    const std::vector<float> ref = load_linear_rgb(kFlipDir + id + "-ref.png", w, h);
    const std::vector<float> test = load_linear_rgb(kFlipDir + id + "-test.png", w, h);
    const FlipResult r = ldr_flip(ref, test, w, h);
    const ImageData map = read_image(kFlipDir + id + "-flip.exr");
    ASSERT_EQ(map.width, w);
    ASSERT_EQ(map.height, h);
    size_t close = 0;
    double worst = 0.0;
    for (size_t i = 0; i < r.error.size(); ++i) {
      const double d = std::abs(double(r.error[i]) - map.pixels[i * map.channels]);
      worst = std::max(worst, d);
      close += d <= 2e-3;
    }
    EXPECT_LE(worst, 1e-2) << id;
    EXPECT_GE(double(close), 0.999 * double(r.error.size())) << id;
  }
}

TEST(Flip, WeightedPercentileWeighsByValue) {
  // Values 1, 1, 2 (sum 4): the running sum passes 2 (p = 0.5) only at the 2.
  EXPECT_EQ(flip_weighted_percentile({2.f, 1.f, 1.f}, 0.5), 2.0);
  EXPECT_EQ(flip_weighted_percentile({1.f, 1.f, 2.f}, 0.25), 1.0);
  EXPECT_EQ(flip_weighted_percentile({0.f, 0.f}, 0.5), 0.0);
}

TEST(Flip, RejectsMismatchedSizes) {
  EXPECT_THROW(ldr_flip(std::vector<float>(12), std::vector<float>(9), 2, 2),
               std::invalid_argument);
}

}  // namespace
}  // namespace whitted
