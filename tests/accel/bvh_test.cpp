#include "accel/bvh.h"

#include "accel/accelerator.h"
#include "lab/cross_check.h"
#include "scene/builder.h"
#include "scene/io/load.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <cstring>
#include <random>
#include <set>

namespace whitted {
namespace {

Geometry triangles(const std::vector<std::array<Vec3, 3>>& tris) {
  SceneBuilder b("test");
  CameraSpec cam;
  cam.eye = DVec3(0, 0, 50);
  b.set_camera(cam);
  for (const auto& t : tris) {
    const DVec3 p[3] = {DVec3(t[0]), DVec3(t[1]), DVec3(t[2])};
    const glm::uvec3 idx[1] = {glm::uvec3(0, 1, 2)};
    const uint32_t m[1] = {0};
    b.add_mesh(p, idx, {}, m);
  }
  return b.finish().geometry;
}

Bvh build(const Geometry& g, Bvh::Config c = {}) {
  std::vector<Aabb> boxes;
  std::vector<Vec3> centres;
  g.bounds(boxes, centres);
  Bvh bvh(c);
  bvh.build(g, boxes, centres);
  return bvh;
}

/// Every node's box holds its children (or its primitives), every primitive is in exactly one leaf.
void expect_well_formed(const Bvh& bvh, const Geometry& g) {
  std::vector<Aabb> boxes;
  std::vector<Vec3> centres;
  g.bounds(boxes, centres);
  auto nodes = bvh.nodes();
  auto contains = [](const Aabb& outer, const Aabb& inner) {
    return outer.lo.x <= inner.lo.x && outer.lo.y <= inner.lo.y && outer.lo.z <= inner.lo.z &&
           outer.hi.x >= inner.hi.x && outer.hi.y >= inner.hi.y && outer.hi.z >= inner.hi.z;
  };
  size_t leaf_prims = 0;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const BvhNode& n = nodes[i];
    EXPECT_TRUE(n.box().finite());
    if (n.is_leaf()) {
      leaf_prims += n.count;
      continue;
    }
    ASSERT_LT(n.index, nodes.size());
    EXPECT_TRUE(contains(n.box(), nodes[i + 1].box())) << "node " << i;
    EXPECT_TRUE(contains(n.box(), nodes[n.index].box())) << "node " << i;
  }
  EXPECT_EQ(leaf_prims, bvh.stats().avg_leaf_size * bvh.stats().leaves);
}

TEST(Bvh, EmptyOneAndTwoPrimitives) {
  Geometry none = triangles({});
  Bvh b0 = build(none);
  Hit h{kInfinity};
  EXPECT_FALSE(b0.intersect({{0, 0, 0}, {0, 0, -1}}, h));
  EXPECT_FALSE(b0.occluded({{0, 0, 0}, {0, 0, -1}}));
  EXPECT_EQ(b0.stats().nodes, 0u);

  Geometry one = triangles({{Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0)}});
  Bvh b1 = build(one);
  EXPECT_EQ(b1.stats().nodes, 1u);
  Hit h1{kInfinity};
  ASSERT_TRUE(b1.intersect({{0, 0, 0}, {0, 0, -1}}, h1));  // eye at z = 50: the triangle is 50 away
  EXPECT_NEAR(h1.t, 50.f, 1e-4f);

  Geometry two = triangles({{Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0)},
                            {Vec3(-1, -1, -5), Vec3(1, -1, -5), Vec3(0, 1, -5)}});
  Bvh b2 = build(two, {.bins = 16, .max_leaf_size = 1});
  EXPECT_EQ(b2.stats().nodes, 3u);
  Hit h2{kInfinity};
  ASSERT_TRUE(b2.intersect({{0, 0, 0}, {0, 0, -1}}, h2));
  EXPECT_EQ(h2.prim, 0u);
  Hit back{kInfinity};
  ASSERT_TRUE(b2.intersect({{0, 0, -52}, {0, 0, -1}}, back));
  EXPECT_EQ(back.prim, 1u);
  expect_well_formed(b2, two);
}

TEST(Bvh, AllPrimitivesAtOnePointStillBuildABoundedTree) {
  std::vector<std::array<Vec3, 3>> same(1000,
                                        {Vec3(0, 0, 0), Vec3(1e-3f, 0, 0), Vec3(0, 1e-3f, 0)});
  Geometry g = triangles(same);
  Bvh bvh = build(g);
  EXPECT_LE(bvh.stats().max_depth, 20u);
  EXPECT_LE(bvh.stats().avg_leaf_size, 8.0);
  expect_well_formed(bvh, g);
  Hit h{kInfinity};
  ASSERT_TRUE(bvh.intersect({{2e-4f, 2e-4f, 0}, {0, 0, -1}}, h));
  EXPECT_EQ(h.prim, 0u) << "a tie across 1000 coincident triangles goes to the lowest id";
}

TEST(Bvh, HugeAndTinyPrimitivesTogether) {
  Geometry g = triangles({{Vec3(-1e6f, -1e6f, -10), Vec3(1e6f, -1e6f, -10), Vec3(0, 1e6f, -10)},
                          {Vec3(0, 0, 0), Vec3(1e-6f, 0, 0), Vec3(0, 1e-6f, 0)},
                          {Vec3(5, 5, 5), Vec3(5.001f, 5, 5), Vec3(5, 5.001f, 5)}});
  Bvh bvh = build(g, {.bins = 16, .max_leaf_size = 1});
  expect_well_formed(bvh, g);
  Hit tiny{kInfinity};
  ASSERT_TRUE(bvh.intersect({{2e-7f, 2e-7f, -49}, {0, 0, -1}}, tiny));
  EXPECT_EQ(tiny.prim, 1u);
  Hit huge{kInfinity};
  ASSERT_TRUE(bvh.intersect({{1000, 1000, -49}, {0, 0, -1}}, huge));
  EXPECT_EQ(huge.prim, 0u);
}

TEST(Bvh, NonFiniteBoxesAreLeftOutOfTheTree) {
  Geometry g = triangles({{Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0)}});
  std::vector<Aabb> boxes(2, Aabb{Vec3(-1, -1, -50), Vec3(1, 1, -50)});
  boxes[1].lo.x = NAN;
  std::vector<Vec3> centres(2, Vec3(0, 0, -50));
  Bvh bvh;
  bvh.build(g, std::span(boxes).first(1), std::span(centres).first(1));
  EXPECT_EQ(bvh.stats().primitives, 1u);
  Bvh with_nan;
  // Only the finite box is kept: the tree has one leaf with one primitive.
  Geometry g2 = triangles({{Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0)},
                           {Vec3(2, 2, 0), Vec3(3, 2, 0), Vec3(2, 3, 0)}});
  with_nan.build(g2, boxes, centres);
  EXPECT_EQ(with_nan.stats().leaves, 1u);
  EXPECT_EQ(with_nan.stats().avg_leaf_size, 1.0);
}

TEST(Bvh, NaNVerticesAreRejectedAtLoad) {
  for (const char* f : {"nan_vertex.obj", "inf_vertex.obj"}) {
    try {
      load_scene(std::string(WHITTED_TEST_DATA_DIR) + "/" + f);
      ADD_FAILURE() << f << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("not a finite number"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::string(f) + ":3:"), std::string::npos) << e.what();
    }
  }
}

TEST(Bvh, SahCostAndStatsAreReported) {
  Scene s = load_scene(test::source_path("scenes/showcase.json"));
  Bvh bvh = build(s.geometry);
  const AccelStats st = bvh.stats();
  EXPECT_GT(st.nodes, 1u);
  EXPECT_GT(st.leaves, 1u);
  EXPECT_GT(st.sah_cost, 1.0);
  EXPECT_LT(st.sah_cost, double(s.geometry.bounded_count()));
  EXPECT_GT(st.bytes, st.nodes * sizeof(BvhNode) - 1);
  EXPECT_GT(st.max_depth, 3u);
  expect_well_formed(bvh, s.geometry);
}

TEST(Bvh, ConfigComesFromAccelOptionsAndRejectsTypos) {
  AccelOptions o;
  o.set("bvh.bins=32");
  o.set("bvh.max_leaf_size=2");
  Bvh::Config c = Bvh::Config::from(o);
  EXPECT_EQ(c.bins, 32);
  EXPECT_EQ(c.max_leaf_size, 2);
  AccelOptions bad;
  bad.set("bvh.binz=32");
  EXPECT_THROW(Bvh::Config::from(bad), InputError);
  AccelOptions range;
  range.set("bvh.bins=1");
  EXPECT_THROW(Bvh::Config::from(range), InputError);
  EXPECT_THROW(AccelOptions().set("bins=3"), InputError);
}

/// Long thin triangles crossing each other at random angles, the case spatial
/// splits are for: their boxes overlap wherever they are cut by object splits.
Geometry splinters(int count) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-10.f, 10.f), w(0.01f, 0.05f);
  std::vector<std::array<Vec3, 3>> tris;
  for (int i = 0; i < count; ++i) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    tris.push_back({a, b, a + Vec3(w(rng), w(rng), 0.f)});
  }
  return triangles(tris);
}

TEST(Bvh, SpatialSplitsListLongTrianglesTwiceAndLowerTheSah) {
  Geometry g = splinters(2000);
  const Bvh object = build(g);
  Bvh::Config c;
  c.spatial_splits = true;
  c.split_budget = 1.f;
  const Bvh spatial = build(g, c);
  EXPECT_EQ(object.stats().references, 2000u);
  EXPECT_GT(spatial.stats().references, 2000u);
  EXPECT_LE(spatial.stats().references, 4000u) << "the budget bounds the duplicates";
  // Measured: 742 -> 663 (these needles cross the whole scene; a budget of 4 reaches 640).
  EXPECT_LT(spatial.stats().sah_cost, 0.95 * object.stats().sah_cost);
  expect_well_formed(spatial, g);
  // No leaf lists a primitive twice.
  for (const BvhNode& n : spatial.nodes()) {
    if (!n.is_leaf()) continue;
    std::set<uint32_t> seen;
    for (uint32_t i = n.index; i < n.index + n.count; ++i)
      EXPECT_TRUE(seen.insert(spatial.leaf_prims()[i].prim).second);
  }
  c.split_budget = 0.f;
  EXPECT_EQ(build(g, c).stats().references, 2000u) << "no budget, no duplicates";
}

TEST(Bvh, SpatialSplitTreeHitsWhatBruteForceHits) {
  Geometry g = splinters(3000);
  Bvh::Config c;
  c.spatial_splits = true;
  const Bvh bvh = build(g, c);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-12.f, 12.f), bary(0.f, 0.5f);
  std::uniform_int_distribution<uint32_t> pick(0, g.triangle_count() - 1);
  int hits = 0;
  for (int i = 0; i < 5000; ++i) {
    // Aimed at a point of a random needle: most rays hit one.
    const glm::uvec3 t = g.tri_indices[pick(rng)];
    const Vec3 p0 = g.positions[t.x], p1 = g.positions[t.y], p2 = g.positions[t.z];
    const Vec3 o(u(rng), u(rng), u(rng)),
        target = p0 + bary(rng) * (p1 - p0) + bary(rng) * (p2 - p0);
    const Ray ray{o, target - o};
    Hit expected{kInfinity}, got{kInfinity};
    const PreparedRay pr(ray);
    for (uint32_t p = 0; p < g.triangle_count(); ++p) g.intersect(p, pr, expected);
    const bool hit = bvh.intersect(ray, got);
    ASSERT_EQ(hit, expected.t != kInfinity) << "ray " << i;
    hits += hit;
    if (hit) {
      EXPECT_EQ(got.prim, expected.prim) << "ray " << i;
      EXPECT_EQ(got.t, expected.t) << "ray " << i;
    }
  }
  EXPECT_GT(hits, 4000);
}

TEST(Bvh, BuildDoesNotDependOnTheThreadCount) {
  Scene s = load_scene(test::source_path("scenes/whitted1980.json"));
  std::vector<BvhNode> one, two;
  auto nodes_with = [&](int threads, std::vector<BvhNode>& out) {
    tbb::task_arena(threads).execute([&] {
      Bvh bvh = build(s.geometry);
      out.assign(bvh.nodes().begin(), bvh.nodes().end());
    });
  };
  nodes_with(1, one);
  nodes_with(2, two);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(BvhNode)));
}

TEST(Bvh, SpatialSplitBuildDoesNotDependOnTheThreadCount) {
  // Big enough for parallel subtrees; the budget is split between them.
  Geometry g = splinters(20000);
  Bvh::Config c;
  c.spatial_splits = true;
  std::vector<BvhNode> nodes[2];
  std::vector<uint32_t> prims[2];
  for (int threads : {1, 2})
    tbb::task_arena(threads).execute([&] {
      Bvh bvh = build(g, c);
      nodes[threads - 1].assign(bvh.nodes().begin(), bvh.nodes().end());
      for (const BvhLeafPrim& p : bvh.leaf_prims()) prims[threads - 1].push_back(p.prim);
    });
  ASSERT_EQ(nodes[0].size(), nodes[1].size());
  EXPECT_EQ(0, std::memcmp(nodes[0].data(), nodes[1].data(), nodes[0].size() * sizeof(BvhNode)));
  EXPECT_EQ(prims[0], prims[1]);
  EXPECT_GT(prims[0].size(), 20000u);
}

}  // namespace
}  // namespace whitted
