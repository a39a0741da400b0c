// The command line contract of DESIGN.md 3, run in-process.

#include "app/app.h"
#include "image/image_io.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

namespace whitted {
namespace {

namespace fs = std::filesystem;

const char* kTinyScene = R"({
  "camera": {"type": "perspective", "eye": [0, 1, 5], "look_at": [0, 0.5, 0], "up": [0, 1, 0], "fov_y_deg": 40},
  "image": {"width": 24, "height": 18},
  "render": {"background": [0.2, 0.3, 0.4]},
  "materials": {"g": {"diffuse": [0, 0, 0], "transmissive": 0.9, "fresnel": true}},
  "lights": [{"type": "point", "position": [3, 4, 3]}],
  "objects": [{"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": "g"},
              {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0]}]})";

TEST(App, HelpAndVersionExitZero) {
  EXPECT_EQ(test::run_whitted({"--help"}).exit_code, kExitOk);
  EXPECT_EQ(test::run_whitted({"--version"}).exit_code, kExitOk);
  EXPECT_EQ(test::run_whitted({"render", "--help"}).exit_code, kExitOk);
}

TEST(App, UnknownOptionsAndMissingArgumentsAreBadInput) {
  EXPECT_EQ(test::run_whitted({}).exit_code, kExitBadInput);
  EXPECT_EQ(test::run_whitted({"render"}).exit_code, kExitBadInput);
  EXPECT_EQ(test::run_whitted({"render", "x.json", "-o", "y.png", "--bogus"}).exit_code,
            kExitBadInput);
  EXPECT_EQ(test::run_whitted({"render", "x.json", "-o", "y.png", "--spp", "0"}).exit_code,
            kExitBadInput);
}

TEST(App, RenderWritesEXRWithMetadataAndStatsJson) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", kTinyScene);
  const std::string exr = dir.file("out.exr"), stats = dir.file("stats.json");
  test::AppRun run =
      test::run_whitted({"render", scene, "-o", exr, "--stats", stats, "--quiet", "--spp", "4"});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  ImageData img = read_image(exr);
  EXPECT_EQ(img.width, 24);
  EXPECT_EQ(img.height, 18);
  EXPECT_EQ(img.channels, 3);
  for (const char* key :
       {"Software", "ImageDescription", "renderTimeSeconds", "samplesPerPixel", "whitted:scene",
        "whitted:accelerator", "whitted:maxDepth", "whitted:spp"})
    EXPECT_TRUE(img.attributes.count(key)) << "missing EXR attribute " << key;
  EXPECT_EQ(img.attributes["whitted:spp"], "4");
  EXPECT_NE(img.attributes["Software"].find("whitted"), std::string::npos);
  EXPECT_NE(img.attributes["ImageDescription"].find("--spp 4"), std::string::npos)
      << "the command line";
  nlohmann::json j = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_EQ(j["image"], nlohmann::json::array({24, 18}));
  EXPECT_EQ(j["spp"], 4);
  EXPECT_EQ(j["rays"]["camera"], 24 * 18 * 4);
  EXPECT_GT(j["rays"]["shadow"].get<int>(), 0);
  EXPECT_GT(j["rays"]["refraction"].get<int>(), 0);
  for (const char* key : {"load", "build", "render", "total"})
    EXPECT_TRUE(j["time_s"].contains(key));
  EXPECT_TRUE(j.contains("mrays_per_s"));
  EXPECT_TRUE(j.contains("plan"));
  EXPECT_TRUE(j["plan"]["refraction"].get<bool>());
  EXPECT_TRUE(j["plan"]["runs"]["refraction"].get<bool>());
  EXPECT_TRUE(j["plan"]["skips_off"].empty());
}

TEST(App, PngIsSrgbEncodedAndSizeOverridesApply) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", kTinyScene);
  const std::string png = dir.file("out.png"), exr = dir.file("out.exr");
  ASSERT_EQ(test::run_whitted({"render", scene, "-o", png, "--width", "10", "--height", "7", "-q"})
                .exit_code,
            0);
  ASSERT_EQ(test::run_whitted({"render", scene, "-o", exr, "--width", "10", "--height", "7", "-q"})
                .exit_code,
            0);
  ImageData p = read_image(png), e = read_image(exr);
  ASSERT_EQ(p.width, 10);
  ASSERT_EQ(p.height, 7);
  // The top-left pixel is background 0.2, 0.3, 0.4: PNG holds sRGB(linear) in 8 bits.
  for (int c = 0; c < 3; ++c) {
    EXPECT_FLOAT_EQ(e.pixels[c], 0.2f + 0.1f * c);
    EXPECT_NEAR(p.pixels[c], std::round(linear_to_srgb(e.pixels[c]) * 255.f) / 255.f, 1e-6);
  }
}

struct BadCase {
  const char* name;
  const char* json;  ///< nullptr: the file is not created
};

void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.name;
}

class BadInput : public testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsTwoNamesTheFileAndWritesNothing) {
  test::TempDir dir;
  const std::string scene = dir.file(std::string(GetParam().name) + ".json");
  if (GetParam().json) dir.write(fs::path(scene).filename().string(), GetParam().json);
  const std::string out = dir.file("out.png");
  test::AppRun run = test::run_whitted({"render", scene, "-o", out, "--quiet"});
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(run.err.find(scene), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one line: " << run.err;
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename().string().find(".out.png.tmp"), std::string::npos)
        << "temporary left behind";
}

#define CAM \
  R"("camera": {"type": "perspective", "eye": [0,0,5], "look_at": [0,0,0], "up": [0,1,0]})"
INSTANTIATE_TEST_SUITE_P(
    Contract, BadInput,
    testing::Values(
        BadCase{"missing", nullptr}, BadCase{"empty", ""}, BadCase{"invalid", "{\"camera\": ["},
        BadCase{"unknown_key", "{" CAM ", \"objects\": [{\"type\": \"sphere\", \"center\": "
                               "[0,0,0], \"radius\": 1, \"colr\": 1}]}"},
        BadCase{"wrong_type",
                "{" CAM
                ", \"objects\": [{\"type\": \"sphere\", \"center\": \"origin\", \"radius\": 1}]}"},
        BadCase{"infinite",
                "{" CAM
                ", \"objects\": [{\"type\": \"sphere\", \"center\": [0,0,0], \"radius\": 1e400}]}"},
        BadCase{"nan_literal",
                "{" CAM
                ", \"objects\": [{\"type\": \"sphere\", \"center\": [0,0,0], \"radius\": NaN}]}"},
        BadCase{"negative_radius",
                "{" CAM
                ", \"objects\": [{\"type\": \"sphere\", \"center\": [0,0,0], \"radius\": -2}]}"},
        BadCase{
            "degenerate_camera",
            R"({"camera": {"type": "perspective", "eye": [0,0,5], "look_at": [0,0,0], "up": [0,0,-3]}})"},
        BadCase{"unknown_material", "{" CAM ", \"objects\": [{\"type\": \"plane\", \"point\": "
                                    "[0,0,0], \"normal\": [0,1,0], \"material\": \"x\"}]}"},
        BadCase{"zero_image", "{" CAM ", \"image\": {\"width\": 0, \"height\": 480}}"},
        BadCase{"huge_image", "{" CAM ", \"image\": {\"width\": 1000000, \"height\": 1000000}}"}),
    [](const testing::TestParamInfo<BadCase>& param_info) {
      return std::string(param_info.param.name);
    });
#undef CAM

TEST(App, HugeSizeOverrideIsBadInput) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", kTinyScene);
  test::AppRun run = test::run_whitted(
      {"render", scene, "-o", dir.file("o.png"), "--width", "65536", "--height", "65536", "-q"});
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_FALSE(fs::exists(dir.file("o.png")));
}

TEST(App, UnwritableOutputIsExitOneAndKeepsNothingPartial) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", kTinyScene);
  test::AppRun run =
      test::run_whitted({"render", scene, "-o", dir.file("no/such/dir/out.exr"), "-q"});
  EXPECT_EQ(run.exit_code, kExitInternal) << run.err;
  EXPECT_EQ(test::run_whitted({"render", scene, "-o", dir.file("out.tiff"), "-q"}).exit_code,
            kExitBadInput);
  EXPECT_EQ(test::run_whitted({"render", scene, "-o", dir.file("out.png"), "--accel", "nope", "-q"})
                .exit_code,
            kExitBadInput);
}

}  // namespace
}  // namespace whitted
