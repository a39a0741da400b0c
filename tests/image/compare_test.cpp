// `whitted diff` against OpenImageIO's idiff: the same numbers, verdicts and
// exit codes on the same pairs. idiff runs as a separate process when it is
// installed (openimageio-tools); the shared FLIP pairs carry its printed values.

#include "image/compare.h"
#include "image/image_io.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace whitted {
namespace {

using test::run_whitted;
using test::TempDir;

struct IdiffRun {
  int exit_code = -1;
  std::string out;
};

bool have_idiff() {
  return std::system("command -v idiff > /dev/null 2>&1") == 0;
}

IdiffRun run_idiff(const std::string& args) {
  IdiffRun r;
  FILE* p = popen(("idiff " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// The number after "LABEL ... =" in idiff's output (NaN when absent).
double number_after(const std::string& text, const std::string& label) {
  const size_t at = text.find(label);
  if (at == std::string::npos) return std::nan("");
  const size_t eq = text.find('=', at);
  if (eq == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + eq + 1, nullptr);
}

/// A 40x30 RGB image: a smooth gradient, plus `delta(x, y, c)`.
template <class F>
std::vector<float> gradient(F delta, int w = 40, int h = 30) {
  std::vector<float> px(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        px[(static_cast<size_t>(y) * w + x) * 3 + c] = 0.1f + 0.6f * float(x) / float(w) +
                                                       0.2f * float(y) / float(h) +
                                                       0.05f * float(c) + delta(x, y, c);
  return px;
}

class DiffPairs : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::vector<std::string> rgb{"R", "G", "B"};
    write_raw_image(ref = dir.file("ref.exr"), 40, 30, 3,
                    gradient([](int, int, int) { return 0.f; }), rgb);
    write_raw_image(same = dir.file("same.exr"), 40, 30, 3,
                    gradient([](int, int, int) { return 0.f; }), rgb);
    write_raw_image(noise = dir.file("noise.exr"), 40, 30, 3, gradient([](int x, int y, int c) {
                      return 1e-4f * float(((x * 7 + y * 13 + c * 5) % 11) - 5);
                    }),
                    rgb);
    write_raw_image(hot = dir.file("hot.exr"), 40, 30, 3,
                    gradient([](int x, int y, int) { return x == 17 && y == 9 ? 0.9f : 0.f; }),
                    rgb);
    write_raw_image(small = dir.file("small.exr"), 20, 30, 3,
                    gradient([](int, int, int) { return 0.f; }, 20, 30), rgb);
  }
  TempDir dir;
  std::string ref, same, noise, hot, small;
};

TEST(Diff, ANanPixelFailsWhateverTheThresholds) {
  // OpenImageIO 2.4's idiff passes an all-NaN image against anything; we fail it.
  ImageData a;
  a.width = a.height = 2;
  a.channels = 3;
  a.channel_names = {"R", "G", "B"};
  a.pixels.assign(12, 0.5f);
  ImageData b = a;
  b.pixels.assign(12, std::nanf(""));
  DiffThresholds loose;
  loose.fail = 1e9;
  loose.warn = 1e9;
  loose.allow_failures = 1000;
  const DiffReport r = diff_images(a, b, loose);
  EXPECT_EQ(r.status, DiffStatus::kFail);
  EXPECT_EQ(r.nan_b, 12u);
  EXPECT_EQ(diff_images(a, a, loose).status, DiffStatus::kPass);
}

TEST_F(DiffPairs, ExitCodesFollowIdiff) {
  struct Case {
    std::vector<std::string> args;
    int expected;
  };
  const std::vector<Case> cases = {
      {{ref, same}, 0},
      {{ref, noise}, 2},  // default fail threshold 1e-6
      {{"--fail", "0.001", ref, noise}, 0},
      {{"--fail", "0.0003", "--failpercent", "90", ref, noise}, 1},  // within percent: a warning
      {{ref, hot}, 2},
      {{"--fail", "0.01", "--allowfailures", "1", ref, hot}, 0},
      {{"--fail", "0.01", "--failpercent", "1", ref, hot}, 1},
      {{"--fail", "0.01", "--failpercent", "1", "--hardfail", "0.5", ref, hot}, 2},
      {{ref, small}, 3},
      {{ref, dir.file("missing.exr")}, 4},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"diff", "-q"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    testing::internal::CaptureStdout();
    const test::AppRun run = run_whitted(args);
    testing::internal::GetCapturedStdout();
    std::string joined;
    for (const std::string& a : c.args) joined += " " + a;
    EXPECT_EQ(run.exit_code, c.expected) << "whitted diff" << joined;
    if (!have_idiff()) continue;
    const IdiffRun idiff = run_idiff(joined);
    if (c.expected == 3) {
      // OpenImageIO 2.4.7 compares different sizes over their union and
      // fails (2); 3 came with OIIO PR #4976, which we follow.
      EXPECT_TRUE(idiff.exit_code == 3 || idiff.exit_code == 2) << idiff.out;
    } else {
      EXPECT_EQ(idiff.exit_code, c.expected) << "idiff" << joined << "\n" << idiff.out;
    }
  }
}

TEST_F(DiffPairs, NumbersMatchIdiff) {
  if (!have_idiff()) GTEST_SKIP() << "idiff (openimageio-tools) is not installed";
  for (const std::string& other : {noise, hot}) {
    const DiffReport r = diff_images(read_image(ref), read_image(other), DiffThresholds{});
    const IdiffRun idiff = run_idiff(ref + " " + other);
    EXPECT_NEAR(r.mean_error, number_after(idiff.out, "Mean error"), 1e-5 * r.mean_error);
    EXPECT_NEAR(r.rms_error, number_after(idiff.out, "RMS error"), 1e-5 * r.rms_error);
    EXPECT_NEAR(r.psnr, number_after(idiff.out, "Peak SNR"), 1e-3);
    EXPECT_NEAR(r.max_error, number_after(idiff.out, "Max error "), 1e-5 * r.max_error);
    // The whole report, line by line, as idiff prints it (ours adds three lines).
    const std::string ours = format_report(r, DiffThresholds{}, {"R", "G", "B"});
    std::istringstream lines(idiff.out);
    std::string line;
    std::getline(lines, line);  // "Comparing ..." (ours prints it in run_diff)
    while (std::getline(lines, line)) EXPECT_NE(ours.find(line), std::string::npos) << line;
  }
}

TEST_F(DiffPairs, HotPixelIsFoundWithBothValues) {
  const DiffReport r = diff_images(read_image(ref), read_image(hot), DiffThresholds{});
  EXPECT_EQ(r.max_x, 17);
  EXPECT_EQ(r.max_y, 9);
  EXPECT_EQ(r.nfail, 1u);
  ASSERT_EQ(r.a_at_max.size(), 3u);
  EXPECT_NEAR(r.b_at_max[0] - r.a_at_max[0], 0.9f, 1e-6f);
  EXPECT_GT(r.flip.max, 0.1);  // FLIP sees it too
  EXPECT_EQ(r.flip.error[9 * 40 + 17], static_cast<float>(r.flip.max));
}

TEST_F(DiffPairs, WritesDifferenceImageAndHeatmap) {
  const std::string d = dir.file("d.exr"), heat = dir.file("heat.png");
  testing::internal::CaptureStdout();
  const test::AppRun run =
      run_whitted({"diff", ref, hot, "-o", d, "--abs", "--scale", "2", "--heatmap", heat});
  testing::internal::GetCapturedStdout();
  EXPECT_EQ(run.exit_code, 2);
  const ImageData img = read_image(d);
  ASSERT_EQ(img.width, 40);
  EXPECT_NEAR(img.pixels[(9 * 40 + 17) * 3], 1.8f, 1e-5f);
  EXPECT_EQ(img.pixels[0], 0.f);
  EXPECT_TRUE(std::filesystem::exists(heat));
}

TEST(Diff, SharedPairsMatchIdiffsPrintedValues) {
  const std::string dir = std::string(WHITTED_SHARED_DIR) + "/flip/";
  if (!std::filesystem::exists(dir + "reference.json")) GTEST_SKIP() << "no " << dir;
  std::ifstream in(dir + "reference.json");
  const nlohmann::json ref = nlohmann::json::parse(in);
  for (const nlohmann::json& p : ref["pairs"]) {
    const DiffReport r =
        diff_images(read_image(dir + p["reference"].get<std::string>()),
                    read_image(dir + p["test"].get<std::string>()), DiffThresholds{});
    const nlohmann::json& want = p["idiff"];
    const std::string id = p["id"].get<std::string>();
    // idiff prints 6 significant digits.
    EXPECT_NEAR(r.mean_error, want["mean_error"].get<double>(), 1e-5 * r.mean_error + 1e-12) << id;
    EXPECT_NEAR(r.rms_error, want["rms_error"].get<double>(), 1e-5 * r.rms_error + 1e-12) << id;
    EXPECT_NEAR(r.max_error, want["max_error"].get<double>(), 1e-5 * r.max_error + 1e-12) << id;
    if (!want["peak_snr_db"].is_null()) {
      EXPECT_NEAR(r.psnr, want["peak_snr_db"].get<double>(), 1e-3) << id;
    }
  }
}

TEST(Diff, RelMseUsesTheReferenceInTheDenominator) {
  ImageData a, b;
  a.width = b.width = 1;
  a.height = b.height = 1;
  a.channels = b.channels = 3;
  a.pixels = {0.f, 0.49f, 1.f};
  b.pixels = {0.01f, 0.49f, 1.01f};
  const DiffReport r = diff_images(a, b, DiffThresholds{});
  // (0.01 / 0.01)^2 + 0 + (0.01 / 1.01)^2, over 3 values.
  EXPECT_NEAR(r.rel_mse, (1.0 + std::pow(0.01 / 1.01, 2)) / 3.0, 1e-5);
}

}  // namespace
}  // namespace whitted
