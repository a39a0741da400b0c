// `whitted check`, `whitted bench` and the render-side accelerator options, run in-process.

#include "accel/accelerator.h"
#include "app/app.h"
#include "image/image_io.h"
#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <set>

namespace whitted {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const std::string& path) {
  return nlohmann::json::parse(std::ifstream(path));
}

TEST(CheckCommand, PassesOnTheShippedScenesAndWritesTheSchema) {
  test::TempDir dir;
  for (const char* scene : {"showcase", "cornell", "whitted1980"}) {
    const std::string json = dir.file(std::string(scene) + ".json");
    test::AppRun run =
        test::run_whitted({"check", test::source_path(std::string("scenes/") + scene + ".json"),
                           "--rays", "20000", "--json", json});
    EXPECT_EQ(run.exit_code, kExitOk) << scene << run.err;
    nlohmann::json j = read_json(json);
    EXPECT_GT(j["rays"].get<int>(), 10000);
    ASSERT_GE(j["results"].size(), 2u);
    for (const auto& r : j["results"]) {
      for (const char* key : {"accel", "versus", "agree", "disagree", "classified"})
        EXPECT_TRUE(r.contains(key)) << key;
      if (r["versus"] == "list") {
        EXPECT_EQ(r["disagree"], 0);
      }
    }
  }
}

TEST(CheckCommand, SharedBunnyPasses) {
  const std::string bunny = std::string(WHITTED_SHARED_DIR) + "/scenes/meshes/stanford-bunny.obj";
  if (!fs::exists(bunny)) GTEST_SKIP() << "../shared/scenes/meshes not present";
  EXPECT_EQ(test::run_whitted({"check", bunny, "--rays", "20000"}).exit_code, kExitOk);
}

TEST(CheckCommand, BadInputIsExitTwo) {
  EXPECT_EQ(test::run_whitted({"check", "/nonexistent.json"}).exit_code, kExitBadInput);
  EXPECT_EQ(
      test::run_whitted({"check", test::source_path("scenes/cornell.json"), "--accel", "octopus"})
          .exit_code,
      kExitBadInput);
}

TEST(StressCommand, RunsTheChosenTestsAndWritesEveryRow) {
  test::TempDir dir;
  const std::string json = dir.file("stress.json");
  const std::string images = dir.file("images");
  test::AppRun run = test::run_whitted({"stress", "N11", "N3", "--json", json, "--images", images});
  EXPECT_EQ(run.exit_code, kExitOk) << run.err;
  const nlohmann::json j = read_json(json);
  ASSERT_EQ(j["tests"].size(), 2u);
  EXPECT_EQ(j["tests"][0]["id"], "N3");  // suite order, not command-line order
  std::set<std::string> ids;
  bool textbook_failed = false;
  for (const auto& r : j["rows"]) {
    ids.insert(r["test"].get<std::string>());
    if (r["required"].get<bool>()) {
      EXPECT_TRUE(r["pass"].get<bool>()) << r.dump();
    }
    if (r["variant"] == "textbook" && !r["pass"].get<bool>()) textbook_failed = true;
  }
  EXPECT_EQ(ids, (std::set<std::string>{"N3", "N11"}));
  EXPECT_TRUE(textbook_failed);
  // N3 writes its reference picture (O = 0) for every variant, acne marked.
  EXPECT_TRUE(fs::exists(fs::path(images) / "N3-acne-robust-S_1_O_0.png"));
  EXPECT_EQ(test::run_whitted({"stress", "N20"}).exit_code, kExitBadInput);
  EXPECT_EQ(test::run_whitted({"stress", "--size", "huge"}).exit_code, kExitBadInput);
}

TEST(BenchCommand, ReportsEveryStructureWithEqualHitCounts) {
  test::TempDir dir;
  const std::string json = dir.file("b.json"), csv = dir.file("b.csv");
  test::AppRun run =
      test::run_whitted({"bench", std::string(WHITTED_TEST_DATA_DIR) + "/quad_with_normals.obj",
                         test::source_path("scenes/meshes/icosahedron.obj"), "--size", "64",
                         "--reps", "1", "--json", json, "--csv", csv});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  nlohmann::json all = read_json(json);
  ASSERT_EQ(all.size(), 2u);
  for (const auto& scene : all) {
    EXPECT_EQ(scene["rays"], "standard");
    ASSERT_EQ(scene["results"].size(), accelerator_names().size()) << "--accel all";
    const auto& first = scene["results"][0];
    for (const auto& r : scene["results"]) {
      for (const char* key :
           {"build_ms", "bytes_per_prim", "mrays_per_s", "hits", "nodes_per_ray", "tests_per_ray"})
        EXPECT_TRUE(r.contains(key)) << key;
      for (const char* kind : {"camera", "shadow", "secondary", "random"}) {
        EXPECT_TRUE(r["mrays_per_s"].contains(kind));
        EXPECT_EQ(r["hits"][kind], first["hits"][kind]) << r["accel"] << " " << kind;
      }
    }
    EXPECT_GT(first["hits"]["camera"].get<int>(), 0);
  }
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("commit,scene,rays,accel", 0), 0u);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 2 * static_cast<int>(accelerator_names().size()));
}

const char* kSpheresOnly = R"({
  "camera": {"type": "perspective", "eye": [0, 1, 6], "look_at": [0, 0.5, 0], "fov_y_deg": 40},
  "image": {"width": 48, "height": 36},
  "render": {"background": [0.2, 0.3, 0.4], "max_depth": 6},
  "materials": {"m": {"diffuse": [0.7, 0.2, 0.2], "specular": [0.5, 0.5, 0.5], "reflective": 0.3},
                "g": {"diffuse": [0, 0, 0], "transmissive": 0.9, "fresnel": true}},
  "lights": [{"type": "point", "position": [3, 4, 3]}],
  "objects": [{"type": "sphere", "center": [-1, 0.5, 0], "radius": 0.5, "material": "m"},
              {"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": "g"},
              {"type": "sphere", "center": [1, 0.5, -1], "radius": 0.5, "material": "m"},
              {"type": "sphere", "center": [0, 1.5, -2], "radius": 0.5, "material": "m"},
              {"type": "cylinder", "base": [1.5, 0, 1], "axis": [0, 1, 0], "radius": 0.3, "capped": true},
              {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "m"}]})";

TEST(RenderAccel, ListBvhAndEmbreeUserSpheresGiveIdenticalImagesWithoutTriangles) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", kSpheresOnly);
  std::vector<ImageData> images;
  for (std::vector<std::string> extra : {std::vector<std::string>{"--accel", "list"},
                                         {"--accel", "bvh"},
                                         {"--accel", "embree", "--embree-spheres", "user"}}) {
    const std::string out = dir.file(extra[1] + ".exr");
    std::vector<std::string> args{"render", scene, "-o", out, "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    ASSERT_EQ(test::run_whitted(args).exit_code, kExitOk);
    images.push_back(read_image(out));
  }
  EXPECT_EQ(images[0].pixels, images[1].pixels);
  EXPECT_EQ(images[0].pixels, images[2].pixels);
}

TEST(RenderAccel, NativeEmbreeTrianglesAgreeToFloatTolerance) {
  test::TempDir dir;
  std::vector<ImageData> images;
  for (const char* accel : {"bvh", "embree"}) {
    const std::string out = dir.file(std::string(accel) + ".exr");
    ASSERT_EQ(test::run_whitted({"render", test::source_path("scenes/cornell.json"), "-o", out,
                                 "--accel", accel, "--width", "128", "--height", "128", "-q"})
                  .exit_code,
              kExitOk);
    images.push_back(read_image(out));
  }
  // Rays through the seams where two walls meet hit both at the same t: we take
  // the lower primitive id, Embree either one. Nothing else may differ.
  size_t differing = 0;
  double sum = 0;
  for (size_t i = 0; i < images[0].pixels.size(); ++i) {
    const float d = std::fabs(images[0].pixels[i] - images[1].pixels[i]);
    differing += d > 1e-4f;
    sum += d;
  }
  EXPECT_LE(differing, images[0].pixels.size() / 100);
  EXPECT_LT(sum / images[0].pixels.size(), 2e-3);
}

TEST(RenderAccel, CostAovWritesAChannelAHeatmapAndADifference) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", kSpheresOnly);
  const std::string out = dir.file("c.exr");
  test::AppRun run =
      test::run_whitted({"render", scene, "-o", out, "--aov", "cost", "--versus", "list", "-q"});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  ImageData img = read_image(out);
  ASSERT_EQ(img.channels, 6);
  auto channel = [&](const std::string& name) {
    auto it = std::find(img.channel_names.begin(), img.channel_names.end(), name);
    EXPECT_NE(it, img.channel_names.end()) << name;
    return static_cast<size_t>(it - img.channel_names.begin());
  };
  const size_t c_bvh = channel("cost"), c_list = channel("cost.list"),
               c_diff = channel("cost_diff");
  double bvh = 0, list = 0;
  for (size_t i = 0; i < img.pixels.size(); i += 6) {
    bvh += img.pixels[i + c_bvh];
    list += img.pixels[i + c_list];
    EXPECT_FLOAT_EQ(img.pixels[i + c_diff], img.pixels[i + c_bvh] - img.pixels[i + c_list]);
  }
  EXPECT_LT(bvh, list) << "the BVH does less work than brute force";
  EXPECT_GT(bvh, 0);
  EXPECT_GT(list, 0);
  EXPECT_TRUE(fs::exists(dir.file("c.cost.png")));
  EXPECT_TRUE(fs::exists(dir.file("c.cost-vs-list.png")));
  ImageData heat = read_image(dir.file("c.cost.png"));
  EXPECT_EQ(heat.width, 48);
  EXPECT_EQ(test::run_whitted({"render", scene, "-o", out, "--aov", "depthz", "-q"}).exit_code,
            kExitBadInput);
  EXPECT_EQ(test::run_whitted(
                {"render", scene, "-o", out, "--accel", "bvh4", "--accel-opt", "bvh4.binz=3", "-q"})
                .exit_code,
            kExitBadInput);
  // An option for a structure the render does not build would do nothing: an error.
  EXPECT_EQ(test::run_whitted(
                {"render", scene, "-o", out, "--accel", "grid", "--accel-opt", "bvh.bins=8", "-q"})
                .exit_code,
            kExitBadInput);
  EXPECT_EQ(test::run_whitted(
                {"render", scene, "-o", out, "--accel", "bvh", "--embree-spheres", "user", "-q"})
                .exit_code,
            kExitBadInput);
}

}  // namespace
}  // namespace whitted

namespace whitted {
namespace {

TEST(InfoCommand, SummarisesWhatWasLoaded) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", R"({"camera": {"type": "perspective",
      "eye": [0,0,5], "look_at": [0,0,0]},
    "materials": {"glass": {"transmissive": 0.9, "ior": 1.5},
                  "floor": {"diffuse_checker": {"size": 1}}},
    "lights": [{"type": "point", "position": [1,2,3]}, {"type": "directional", "direction": [0,-1,0]}],
    "objects": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": "glass"},
                {"type": "plane", "point": [0,-1,0], "normal": [0,1,0], "material": "floor"},
                {"type": "mesh", "positions": [0,0,0, 1,0,0, 0,1,0], "indices": [0,1,2]}]})");
  const std::string out = dir.file("info.json");
  test::AppRun r = test::run_whitted({"info", scene, "--json", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_file(out));
  EXPECT_EQ(j["primitives"]["triangles"], 1);
  EXPECT_EQ(j["primitives"]["spheres"], 1);
  EXPECT_EQ(j["primitives"]["planes"], 1);
  EXPECT_EQ(j["lights"].size(), 2u);
  EXPECT_EQ(j["materials"].size(), 3u);
  for (const auto& m : j["materials"]) {
    if (m["name"] == "glass") {
      EXPECT_EQ(m["role"], "refractive");
    }
    if (m["name"] == "floor") {
      EXPECT_EQ(m["role"], "diffuse");
      EXPECT_EQ(m["uses"], nlohmann::json::array({"diffuse texture"}));
    }
  }
  EXPECT_EQ(j["textures"].size(), 1u);
  EXPECT_NEAR(j["bounds"]["hi"][1].get<double>(), 1.0, 1e-5);
  EXPECT_NEAR(j["camera"]["eye"][2].get<double>(), 5.0, 1e-9);
  // Bad input: exit 2 and nothing written.
  test::AppRun bad =
      test::run_whitted({"info", dir.file("missing.json"), "--json", dir.file("x.json")});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.json")));
}

}  // namespace
}  // namespace whitted
