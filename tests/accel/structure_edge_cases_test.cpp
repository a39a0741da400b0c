// Build and traversal edge cases for every in-house structure: each must give
// exactly list's answers on degenerate inputs (NUMERICS.md H6, H9, H10).

#include "accel/accelerator.h"
#include "lab/cross_check.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <sstream>

namespace whitted {
namespace {

std::string scene(const std::string& objects) {
  return R"({"camera": {"type": "perspective", "eye": [0.3, 0.4, 9], "look_at": [0, 0, 0], "fov_y_deg": 50},
    "image": {"width": 64, "height": 48}, "lights": [{"type": "point", "position": [3, 5, 4]}],
    "objects": [)" +
         objects + "]}";
}

std::string triangle(float x, float y, float z, float s) {
  std::ostringstream o;
  o << R"({"type": "triangle", "vertices": [[)" << x << ',' << y << ',' << z << "],[" << x + s
    << ',' << y << ',' << z << "],[" << x << ',' << y + s << ',' << z << "]]}";
  return o.str();
}

/// Appends `item` to a comma-separated list.
void append(std::string& list, const std::string& item) {
  if (!list.empty()) list += ',';
  list += item;
}

std::vector<std::string> structures() {
  std::vector<std::string> out;
  for (const std::string& n : accelerator_names())
    if (is_in_house(n) && n != "list") out.push_back(n);
  return out;
}

class EdgeCases : public testing::TestWithParam<std::string> {
 protected:
  /// Every ray kind plus axis-aligned rays with +-0 components from lattice points.
  void expect_identical_to_list(const std::string& json) {
    Scene s = test::load_scene_text(json);
    CheckOptions opt;
    opt.rays = 6000;
    const SceneIntersector reference(s.geometry, build_accelerator("list", s.geometry));
    std::vector<RaySet> sets = check_ray_sets(s, reference, opt);
    RaySet axis{"axis-aligned", false, {}};
    for (int x = -3; x <= 3; ++x)
      for (int y = -3; y <= 3; ++y)
        for (float zero : {0.f, -0.f})
          for (int k = 0; k < 6; ++k) {
            Vec3 d(zero);
            d[k / 2] = k % 2 ? -1.f : 1.f;
            const Vec3 o =
                Vec3(float(x) * 0.5f, float(y) * 0.5f, k < 4 ? 0.f : 5.f) - Vec3(s.origin);
            axis.rays.push_back({o, d, 0.f, kInfinity});
          }
    sets.push_back(axis);
    CheckResult r = cross_check(s, sets, GetParam(), "list", opt);
    EXPECT_GT(r.rays, 0u);
    EXPECT_EQ(r.disagree, 0u) << (r.examples.empty() ? ""
                                                     : r.examples[0].kind + " ray " +
                                                           std::to_string(r.examples[0].index));
  }
};

TEST_P(EdgeCases, EmptyScene) {
  Scene s = test::load_scene_text(scene(""));
  SceneIntersector is(s.geometry, build_accelerator(GetParam(), s.geometry));
  Hit h{kInfinity};
  EXPECT_FALSE(is.intersect({{0, 0, 0}, {0, 0, -1}}, h));
  EXPECT_FALSE(is.occluded({{0, 0, 0}, {0, 0, -1}}));
  EXPECT_EQ(is.stats().primitives, 0u);
}

TEST_P(EdgeCases, OneAndTwoPrimitives) {
  expect_identical_to_list(scene(triangle(-1, -1, 0, 2)));
  expect_identical_to_list(scene(R"({"type": "sphere", "center": [0,0,0], "radius": 1},
                                    {"type": "sphere", "center": [1.5,0,-1], "radius": 0.7})"));
}

TEST_P(EdgeCases, AllPrimitivesAtOnePoint) {
  std::string objects;
  for (int i = 0; i < 200; ++i) append(objects, triangle(0, 0, 0, 1e-3f));
  expect_identical_to_list(scene(objects));
}

TEST_P(EdgeCases, OneHugePrimitiveSpanningTheScene) {
  std::string objects = triangle(-1e4f, -1e4f, -2, 3e4f);
  for (int i = 0; i < 100; ++i) {
    std::ostringstream o;
    o << R"(,{"type": "sphere", "center": [)" << (i % 10) * 0.5 - 2.5 << ',' << (i / 10) * 0.5 - 2.5
      << R"(, 0], "radius": 0.2})";
    objects += o.str();
  }
  expect_identical_to_list(scene(objects));
}

TEST_P(EdgeCases, AxisAlignedFlatSceneAndPrimitivesOnSplitPlanes) {
  // A flat tiling of the plane z = 0 (a zero-thickness scene box) with vertices on
  // half-integers, and upright quads exactly on the planes x = k: where grids,
  // octrees and kd-trees put their splits.
  std::string objects;
  for (int x = -4; x < 4; ++x)
    for (int y = -4; y < 4; ++y) append(objects, triangle(x * 0.5f, y * 0.5f, 0, 0.5f));
  for (int x = -2; x <= 2; ++x) {
    std::ostringstream o;
    o << R"(,{"type": "mesh", "positions": [)" << x << ",-2,0, " << x << ",2,0, " << x << ",2,1, "
      << x << R"(,-2,1], "indices": [0,1,2, 0,2,3]})";
    objects += o.str();
  }
  expect_identical_to_list(scene(objects));
  expect_identical_to_list(scene(objects.substr(0, objects.find(",{\"type\": \"mesh\""))));
}

TEST_P(EdgeCases, InvalidRaysVisitNothing) {
  Scene s = test::load_scene_text(scene(triangle(-1, -1, 0, 2)));
  SceneIntersector is(s.geometry, build_accelerator(GetParam(), s.geometry));
  for (Vec3 d : {Vec3(0.f), Vec3(NAN, 0.f, -1.f)}) {
    TraversalStats st;
    Hit h{kInfinity};
    EXPECT_FALSE(is.intersect({{0, 0, 0}, d}, h, st));
    EXPECT_LE(st.nodes, 3u) << "a zero or NaN direction is not walked";
  }
}

INSTANTIATE_TEST_SUITE_P(Structures, EdgeCases, testing::ValuesIn(structures()),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(Grid, ResolutionFollowsTheLambdaRuleAndStepsAreBounded) {
  std::string objects;
  for (int i = 0; i < 512; ++i) {
    std::ostringstream o;
    o << (i ? "," : "") << R"({"type": "sphere", "center": [)" << i % 8 << ',' << (i / 8) % 8 << ','
      << i / 64 << R"(], "radius": 0.3})";
    objects += o.str();
  }
  Scene s = test::load_scene_text(scene(objects));
  AccelOptions o;
  o.set("grid.lambda=1");
  Grid grid(Grid::Config::from(o));
  std::vector<Aabb> boxes;
  std::vector<Vec3> centres;
  s.geometry.bounds(boxes, centres);
  grid.build(s.geometry, boxes, centres);
  // 512 primitives in a 7.6^3 box, lambda 1: 8 cells per axis.
  EXPECT_EQ(grid.resolution(), glm::ivec3(8));
  EXPECT_EQ(grid.max_steps(), 27);
  TraversalStats st;
  Hit h{kInfinity};
  const Vec3 corner = Vec3(-0.3f) - Vec3(s.origin);
  grid.intersect({corner - Vec3(1.f), glm::normalize(Vec3(1.f, 1.f, 1.f))}, h, st);
  EXPECT_LE(st.nodes, 27u);
}

}  // namespace
}  // namespace whitted

namespace whitted {
namespace {

// NUMERICS.md H9: min/max drop a NaN operand, so a triangle with one NaN vertex
// got the finite box of its other two and entered every structure (N17 found it).
TEST(DegenerateTriangles, AreLeftOutOfEveryStructure) {
  Geometry g;
  g.positions = {Vec3(0, 0, 0),        Vec3(1, 0, 0),     Vec3(0, 1, 0),   Vec3(NAN, 0, 0),
                 Vec3(0, INFINITY, 0), Vec3(2e18f, 0, 0), Vec3(0.5f, 0, 0)};
  g.tri_indices = {{0, 1, 2}, {0, 1, 3}, {3, 1, 2}, {0, 4, 2}, {0, 5, 2}, {0, 6, 1}, {0, 0, 2}};
  g.tri_material.assign(g.tri_indices.size(), 0);
  g.tri_object.assign(g.tri_indices.size(), 0);
  std::vector<Aabb> boxes;
  std::vector<Vec3> centres;
  g.bounds(boxes, centres);
  ASSERT_EQ(boxes.size(), 7u);
  EXPECT_FALSE(boxes[0].empty());
  for (size_t i = 1; i < boxes.size(); ++i)
    EXPECT_TRUE(boxes[i].empty()) << "triangle " << i << " (NaN, Inf, huge or zero area) kept";
}

}  // namespace
}  // namespace whitted
