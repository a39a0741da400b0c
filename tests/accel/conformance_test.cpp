// Every in-house structure returns exactly what brute force returns (same hit,
// primitive and t bit for bit) over fixed-seed camera, shadow, reflection,
// refraction and random rays; Embree agrees on nearly all of them.

#include "accel/accelerator.h"
#include "accel/default_accelerator.h"
#include "lab/cross_check.h"
#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <random>
#include <sstream>

namespace whitted {
namespace {

/// A soup of triangles, spheres and clipped quadrics, with a floor plane.
std::string soup_scene() {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(-4.f, 4.f), s(0.05f, 0.6f);
  std::ostringstream o;
  auto v = [&](float a, float b, float c) { o << '[' << a << ',' << b << ',' << c << ']'; };
  o << R"({"camera": {"type": "perspective", "eye": [3, 4, 12], "look_at": [0, 0, 0], "fov_y_deg": 50},
    "image": {"width": 160, "height": 120},
    "lights": [{"type": "point", "position": [5, 9, 5]}], "objects": [)";
  for (int i = 0; i < 300; ++i) {
    const float x = u(rng), y = u(rng), z = u(rng), r = s(rng);
    if (i % 3 == 0) {
      o << R"({"type": "triangle", "vertices": [)";
      v(x, y, z);
      o << ',';
      v(x + r, y + u(rng) * 0.1f, z);
      o << ',';
      v(x, y + r, z + u(rng) * 0.1f);
      o << "]},";
    } else if (i % 3 == 1) {
      o << R"({"type": "sphere", "center": )";
      v(x, y, z);
      o << R"(, "radius": )" << r << "},";
    } else {
      o << R"({"type": "cylinder", "base": )";
      v(x, y, z);
      o << R"(, "axis": )";
      v(r, 2 * r, -r);
      o << R"(, "radius": )" << r / 2 << R"(, "capped": true},)";
    }
  }
  o << R"({"type": "plane", "point": [0, -5, 0], "normal": [0, 1, 0]}]})";
  return o.str();
}

class Conformance : public testing::TestWithParam<std::string> {
 protected:
  Scene load() {
    if (GetParam() == "soup") return test::load_scene_text(soup_scene());
    return load_scene(test::source_path("scenes/" + GetParam() + ".json"));
  }
};

TEST_P(Conformance, EveryInHouseStructureIsIdenticalToList) {
  Scene scene = load();
  CheckOptions opt;
  opt.rays = 30000;
  const SceneIntersector reference(scene.geometry, build_accelerator("list", scene.geometry));
  const std::vector<RaySet> sets = check_ray_sets(scene, reference, opt);
  for (const std::string& name : accelerator_names()) {
    if (!is_in_house(name) || name == "list") continue;
    CheckResult r = cross_check(scene, sets, name, "list", opt);
    EXPECT_EQ(r.stride, 1u);
    EXPECT_GT(r.rays, 20000u);
    EXPECT_EQ(r.disagree, 0u) << name << ": first at "
                              << (r.examples.empty() ? "" : r.examples[0].kind);
  }
}

/// Options that make every binary and wide BVH build with spatial splits.
AccelOptions spatial_splits() {
  AccelOptions o;
  for (const char* name : {"bvh", "bvh4", "bvh8"})
    o.set(std::string(name) + ".spatial_splits=true");
  return o;
}

TEST_P(Conformance, SpatialSplitTreesAreIdenticalToList) {
  Scene scene = load();
  CheckOptions opt;
  opt.rays = 30000;
  opt.accel_options = spatial_splits();
  const SceneIntersector reference(scene.geometry, build_accelerator("list", scene.geometry));
  const std::vector<RaySet> sets = check_ray_sets(scene, reference, opt);
  for (const std::string& name : accelerator_names()) {
    if (name != "bvh" && name != "bvh4" && name != "bvh8") continue;
    CheckResult r = cross_check(scene, sets, name, "list", opt);
    EXPECT_GT(r.rays, 20000u);
    EXPECT_EQ(r.disagree, 0u) << name << ": first at "
                              << (r.examples.empty() ? "" : r.examples[0].kind);
  }
}

TEST_P(Conformance, EmbreeAgreesOnNearlyEveryRay) {
  Scene scene = load();
  CheckOptions opt;
  opt.rays = 30000;
  const SceneIntersector reference(scene.geometry, build_accelerator("bvh", scene.geometry));
  const std::vector<RaySet> sets = check_ray_sets(scene, reference, opt);
  for (const char* spheres : {"native", "user"}) {
    opt.accel_options.set("embree", "spheres", spheres);
    CheckResult r = cross_check(scene, sets, "bvh", "embree", opt);
    EXPECT_GE(double(r.agree) / double(r.rays), 0.9999) << spheres << " spheres";
    EXPECT_EQ(r.in_house_wrong, 0u) << spheres << " spheres";
    EXPECT_TRUE(r.passed);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Conformance,
                         testing::Values("showcase", "cornell", "whitted1980", "soup"));

class SharedMeshConformance : public testing::TestWithParam<std::string> {};

TEST_P(SharedMeshConformance, AgainstListAndEmbree) {
  const std::string path = std::string(WHITTED_SHARED_DIR) + "/scenes/meshes/" + GetParam();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "../shared/scenes/meshes not present";
  Scene scene = load_scene(path);
  CheckOptions opt;
  opt.rays = 20000;
  const SceneIntersector reference(scene.geometry, build_accelerator("bvh", scene.geometry));
  const std::vector<RaySet> sets = check_ray_sets(scene, reference, opt);
  CheckResult vs_list = cross_check(scene, sets, "bvh", "list", opt);
  EXPECT_EQ(vs_list.disagree, 0u);
  EXPECT_GT(vs_list.rays, 500u);
  CheckOptions split = opt;
  split.accel_options = spatial_splits();
  CheckResult split_vs_list = cross_check(scene, sets, default_accelerator(), "list", split);
  EXPECT_EQ(split_vs_list.disagree, 0u) << "spatial splits";
  CheckResult vs_embree = cross_check(scene, sets, "bvh", "embree", opt);
  EXPECT_GE(double(vs_embree.agree) / double(vs_embree.rays), 0.9999);
}

// An OBJ and a binary glTF (node transform, KHR material extensions) from other tools.
INSTANTIATE_TEST_SUITE_P(Meshes, SharedMeshConformance,
                         testing::Values("stanford-bunny.obj", "dragon-attenuation.glb"),
                         [](const testing::TestParamInfo<std::string>& param) {
                           std::string n = param.param.substr(0, param.param.find('.'));
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace whitted

namespace whitted {
namespace {

class SpdConformance : public testing::TestWithParam<std::string> {};

/// The SPD scene of the parameter and check's ray sets over it (10,000 rays).
struct SpdCase {
  Scene scene;
  CheckOptions options;
  std::vector<RaySet> sets;
};

std::optional<SpdCase> load_spd(const std::string& name) {
  const std::string path = std::string(WHITTED_SHARED_DIR) + "/scenes/spd/" + name + ".nff";
  if (!std::filesystem::exists(path)) return std::nullopt;
  SpdCase c{load_scene(path), {}, {}};
  c.options.rays = 10000;
  const SceneIntersector reference(c.scene.geometry, build_accelerator("bvh", c.scene.geometry));
  c.sets = check_ray_sets(c.scene, reference, c.options);
  return c;
}

TEST_P(SpdConformance, EveryInHouseStructureIsIdenticalToList) {
  const std::optional<SpdCase> spd = load_spd(GetParam());
  if (!spd) GTEST_SKIP() << "../shared/scenes/spd not present";
  const Scene& scene = spd->scene;
  const CheckOptions& opt = spd->options;
  const std::vector<RaySet>& sets = spd->sets;
  for (const std::string& name : accelerator_names()) {
    if (!is_in_house(name) || name == "list") continue;
    CheckResult r = cross_check(scene, sets, name, "list", opt);
    EXPECT_EQ(r.disagree, 0u) << name << " on " << GetParam();
  }
  CheckOptions split = opt;
  split.accel_options = spatial_splits();
  CheckResult r = cross_check(scene, sets, default_accelerator(), "list", split);
  EXPECT_EQ(r.disagree, 0u) << "spatial splits on " << GetParam();
}

TEST_P(SpdConformance, EmbreeDisagreementsAreAllExplainedByTheOracle) {
  const std::optional<SpdCase> spd = load_spd(GetParam());
  if (!spd) GTEST_SKIP() << "../shared/scenes/spd not present";
  const CheckResult r = cross_check(spd->scene, spd->sets, "bvh", "embree", spd->options);
  // Every disagreement went to the oracle; none refutes our answer (on shells,
  // touching spheres make hundreds of contacts within rounding: AMBIGUOUS).
  EXPECT_EQ(r.oracle_rays, r.disagree);
  EXPECT_EQ(r.in_house_wrong, 0u) << GetParam();
  EXPECT_TRUE(r.passed) << GetParam() << ": " << r.agree << " + " << r.excused << " of " << r.rays;
}

INSTANTIATE_TEST_SUITE_P(Spd, SpdConformance,
                         testing::Values("balls-s4", "rings-s7", "tetra-s6", "gears-s4",
                                         "teapot-s12", "tree-s11", "mount-s6", "lattice-s12",
                                         "shells-s5", "jacks-s1", "sombrero-s1"));

}  // namespace
}  // namespace whitted
