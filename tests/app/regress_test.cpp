// `whitted regress`: suites, verdicts, the explanation of changes, and the
// HTML report, which a real browser (headless Chromium) must render with the
// failing scene first and every image decoded.

#include "lab/regress.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace whitted {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

/// A small scene: a sphere on a plane, lit by one light, in colour `rgb`.
std::string scene_json(const std::string& rgb, double sphere_x = 0.0) {
  return R"({
  "camera": {"type": "perspective", "eye": [0, 1, 4], "look_at": [0, 0.5, 0], "fov_y_deg": 45},
  "image": {"width": 48, "height": 36},
  "render": {"background": [0.1, 0.1, 0.2]},
  "lights": [{"type": "point", "position": [2, 4, 3], "intensity": 1.5}],
  "materials": {"paint": {"diffuse": )" +
         rgb + R"(}, "floor": {"diffuse": [0.6, 0.6, 0.6]}},
  "objects": [
    {"type": "sphere", "center": [)" +
         std::to_string(sphere_x) + R"(, 0.5, 0], "radius": 0.5, "material": "paint"},
    {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"}
  ]
})";
}

struct RegressRun {
  int exit_code;
  std::string out, err;
};

RegressRun regress(const std::vector<std::string>& extra) {
  std::vector<std::string> args{"regress"};
  args.insert(args.end(), extra.begin(), extra.end());
  args.insert(args.end(), {"--renderer", WHITTED_BINARY});
  testing::internal::CaptureStdout();
  const test::AppRun r = test::run_whitted(args);
  return {r.exit_code, testing::internal::GetCapturedStdout(), r.err};
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class RegressSuite : public ::testing::Test {
 protected:
  void SetUp() override {
    suite = dir.file("suite");
    out = dir.file("out");
    fs::create_directories(suite);
    write("alpha.json", scene_json("[0.8, 0.2, 0.2]"));
    write("beta.json", scene_json("[0.2, 0.8, 0.2]"));
    write("suite.json", R"({"thresholds": {"fail": 0.004, "failpercent": 0.1},
                            "exact": [{"threads": 1}, {"accel": "list"}]})");
    const RegressRun update = regress({suite, "--update", "--output-dir", out});
    ASSERT_EQ(update.exit_code, 0) << update.out << update.err;
  }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(suite + "/" + name) << text;
  }
  TempDir dir;
  std::string suite, out;
};

TEST_F(RegressSuite, UnchangedScenesPassAndVariantsAreIdentical) {
  EXPECT_TRUE(fs::exists(suite + "/refs/alpha.exr"));
  EXPECT_TRUE(fs::exists(suite + "/refs/beta.stats.json"));
  const RegressRun r = regress({suite, "--output-dir", out, "--jobs", "2"});
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("[       OK ] alpha"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[       OK ] beta"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("exact variant (--threads 1): identical"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("exact variant (--accel list): identical"), std::string::npos) << r.out;
}

TEST_F(RegressSuite, ChangedMaterialFailsExactlyThatSceneAndSaysWhy) {
  write("beta.json", scene_json("[0.2, 0.2, 0.8]"));
  const RegressRun r = regress({suite, "--output-dir", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("[       OK ] alpha"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[  FAILED  ] beta"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("same ray and hit counts"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[  FAILED  ] 1 scene, listed below:"), std::string::npos) << r.out;
  // The report lists the failing scene first.
  const std::string html = read_text(out + "/report.html");
  const size_t first_row = html.find("<tr class=");
  ASSERT_NE(first_row, std::string::npos);
  EXPECT_EQ(html.compare(first_row, 33, "<tr class=\"failed\" id=\"case-beta\""), 0)
      << html.substr(first_row, 80);
}

TEST_F(RegressSuite, MovedGeometryIsExplainedByRayCounts) {
  write("alpha.json", scene_json("[0.8, 0.2, 0.2]", 0.6));
  const RegressRun r = regress({suite, "--output-dir", out, "--filter", "alpha"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out.find("beta"), std::string::npos) << "filtered out";
  const bool explained = r.out.find("shadow rays ") != std::string::npos ||
                         r.out.find("camera hits ") != std::string::npos;
  EXPECT_TRUE(explained && r.out.find(" -> ") != std::string::npos) << r.out;
}

TEST_F(RegressSuite, BrokenSceneIsNoOutputWithItsError) {
  write("gamma.json", R"({"camera": {"type": "perspective", "eye": [0, 0, 1], "look_at": [0, 0, 0]},
                            "objects": [{"type": "teapot"}]})");
  const RegressRun r = regress({suite, "--output-dir", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("[  FAILED  ] gamma"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gamma (NO OUTPUT)"), std::string::npos) << r.out;
  EXPECT_NE(read_text(out + "/report.html").find("teapot"), std::string::npos)
      << "the render's error is in the report";
}

TEST_F(RegressSuite, ARendererKilledByASignalIsACrash) {
  // A stand-in renderer that dies the way a segfaulting render would.
  const std::string crasher = dir.file("crasher.sh");
  std::ofstream(crasher) << "#!/bin/sh\nkill -SEGV $$\n";
  fs::permissions(crasher, fs::perms::owner_all);
  testing::internal::CaptureStdout();
  const test::AppRun r = test::run_whitted(
      {"regress", suite, "--output-dir", out, "--filter", "alpha", "--renderer", crasher});
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(printed.find("alpha (CRASH)"), std::string::npos) << printed << r.err;
  EXPECT_NE(printed.find("killed by signal"), std::string::npos) << printed;
}

TEST_F(RegressSuite, MissingReferenceFailsUntilUpdated) {
  write("delta.json", scene_json("[0.5, 0.5, 0.5]"));
  const RegressRun r = regress({suite, "--output-dir", out});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("delta (NO REFERENCE)"), std::string::npos) << r.out;
}

TEST_F(RegressSuite, SidecarErrorsNameFileAndPointer) {
  write("alpha.regress.json", R"({"render": {"widht": 10}})");
  const RegressRun r = regress({suite, "--output-dir", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("alpha.regress.json: /render/widht: unknown render option"),
            std::string::npos)
      << r.err;
  write("alpha.regress.json", R"({"thresholds": {"fail": "big"}})");
  const RegressRun t = regress({suite, "--output-dir", out});
  EXPECT_NE(t.err.find("/thresholds/fail: expected a non-negative number"), std::string::npos)
      << t.err;
}

/// Headless Chromium, when installed (scripts/install-deps.sh installs it;
/// WHITTED_REQUIRE_BROWSER=1, set by scripts/test.sh, makes its absence a failure).
std::string chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
    if (std::system((std::string("command -v ") + name + " > /dev/null 2>&1").c_str()) == 0)
      return name;
  return "";
}

TEST_F(RegressSuite, ReportRendersInARealBrowser) {
  const std::string browser = chromium();
  if (browser.empty()) {
    if (std::getenv("WHITTED_REQUIRE_BROWSER"))
      FAIL() << "no chromium; run scripts/install-deps.sh";
    GTEST_SKIP() << "no chromium (scripts/install-deps.sh installs it)";
  }
  write("beta.json", scene_json("[0.2, 0.2, 0.8]"));
  const RegressRun run = regress({suite, "--output-dir", out});
  ASSERT_EQ(run.exit_code, 1) << run.out << run.err;
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --user-data-dir=" + dir.file("profile") +
      " --window-size=1400,900 ";
  const std::string url = "file://" + fs::absolute(out + "/report.html").string();
  const std::string dom = dir.file("dom.html"), shot = dir.file("shot.png");
  ASSERT_EQ(
      std::system((browser + flags + "--dump-dom " + url + " > " + dom + " 2>/dev/null").c_str()),
      0);
  const std::string after_load = read_text(dom);
  // The page's own load handler counted the images the browser decoded.
  const std::string key = "data-images-loaded=\"";
  const size_t at = after_load.find(key);
  ASSERT_NE(at, std::string::npos) << after_load.substr(0, 400);
  const size_t slash = after_load.find('/', at);
  const int loaded = std::atoi(after_load.c_str() + at + key.size());
  const int total = std::atoi(after_load.c_str() + slash + 1);
  EXPECT_EQ(loaded, total) << "images that failed to load";
  EXPECT_GE(total, 7) << "beta: new, ref, diff, FLIP; alpha: new, ref, diff, FLIP";
  const size_t first_row = after_load.find("<tr class=");
  ASSERT_NE(first_row, std::string::npos);
  EXPECT_EQ(after_load.compare(first_row, 33, "<tr class=\"failed\" id=\"case-beta\""), 0);
  ASSERT_EQ(
      std::system(
          (browser + flags + "--screenshot=" + shot + " " + url + " > /dev/null 2>&1").c_str()),
      0);
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::file_size(shot), 20000u) << "a screenshot with images in it";
}

TEST(RegressFilter, GlobsAndExclusions) {
  EXPECT_TRUE(filter_selects("", "cornell"));
  EXPECT_TRUE(filter_selects("corn*", "cornell"));
  EXPECT_FALSE(filter_selects("corn*", "showcase"));
  EXPECT_TRUE(filter_selects("x,show*", "showcase"));
  EXPECT_FALSE(filter_selects("-corn*", "cornell"));
  EXPECT_TRUE(filter_selects("-corn*", "showcase"));
}

TEST(RegressStats, ExplainsRayAndHitChanges) {
  const nlohmann::json a = {{"rays", {{"camera", 100}, {"shadow", 80}, {"total", 180}}},
                            {"hits", {{"camera", 60}}}};
  const nlohmann::json b = {{"rays", {{"camera", 100}, {"shadow", 40}, {"total", 140}}},
                            {"hits", {{"camera", 60}}}};
  const std::vector<std::string> why = explain_stats(a, b);
  ASSERT_EQ(why.size(), 1u);
  EXPECT_EQ(why[0], "shadow rays 80 -> 40 (-50.0%)");
  EXPECT_TRUE(explain_stats(a, a).empty());
  nlohmann::json deeper = a, shallower = a;
  deeper["deepest_depth"] = 5;
  shallower["deepest_depth"] = 3;
  EXPECT_EQ(explain_stats(deeper, shallower),
            std::vector<std::string>{"deepest ray depth reached 5 -> 3"});
}

}  // namespace
}  // namespace whitted
