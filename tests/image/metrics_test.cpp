// The sweep's error metrics on the 13 image pairs of ../shared/flip: PSNR on
// the sRGB-encoded values against idiff's (through diff_images, which
// tests/image/compare_test.cpp holds to idiff's printed numbers), and FLIP
// against the official tool's mean.

#include "image/metrics.h"
#include "image/compare.h"
#include "image/image_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace whitted {
namespace {

const std::string kFlipDir = std::string(WHITTED_SHARED_DIR) + "/flip/";

TEST(ErrorMetrics, PsnrAndFlipOnTheSharedPairs) {
  if (!std::filesystem::exists(kFlipDir + "reference.json"))
    GTEST_SKIP() << "no " << kFlipDir << " (the shared FLIP reference data)";
  std::ifstream in(kFlipDir + "reference.json");
  const nlohmann::json pairs = nlohmann::json::parse(in)["pairs"];
  int checked = 0;
  for (const nlohmann::json& pair : pairs) {
    if (std::abs(pair["ppd"].get<double>() - kFlipDefaultPpd) > 1e-3)
      continue;  // the sweep measures at the default viewing distance only
    const ImageData ref = read_image(kFlipDir + pair["reference"].get<std::string>());
    const ImageData test = read_image(kFlipDir + pair["test"].get<std::string>());
    if (ref.channels != 3 || test.channels != 3) continue;  // idiff would count alpha or grey
    const ErrorMetrics m = error_metrics(linear_rgb(ref), linear_rgb(test), ref.width, ref.height);
    const DiffReport idiff = diff_images(ref, test, DiffThresholds{});
    if (std::isinf(idiff.psnr)) {
      EXPECT_TRUE(std::isinf(m.psnr)) << pair["reference"] << ": identical images";
    } else {
      EXPECT_NEAR(m.psnr, idiff.psnr, 1e-3) << pair["reference"];
    }
    EXPECT_NEAR(m.flip_mean, pair["flip"]["mean"].get<double>(), 1e-3) << pair["reference"];
    EXPECT_EQ(m.nonfinite, 0u);
    ++checked;
  }
  EXPECT_GE(checked, 1) << "no RGB pair at the default viewing distance";
}

}  // namespace
}  // namespace whitted
