// The four-triangle vector pass of the wide BVHs may only drop lanes the
// scalar watertight test rejects: checked lane by lane on random, grazing,
// near-origin, far-from-origin and tiny triangles, with and without the
// distance pass, and shown to drop a real share of them.

#include "accel/tri4.h"
#include "geometry/triangle.h"

#include <gtest/gtest.h>

#include <random>

namespace whitted {
namespace {

struct Case {
  Vec3 v[4][3];
};

Tri4Block block_of(const Case& c) {
  Tri4Block b{};
  for (int lane = 0; lane < 4; ++lane) {
    for (int k = 0; k < 3; ++k)
      for (int axis = 0; axis < 3; ++axis) b.v[k][axis][lane] = c.v[lane][k][axis];
    b.prim[lane] = static_cast<uint32_t>(lane);
  }
  return b;
}

struct Tally {
  uint64_t lanes = 0, scalar_hits = 0, dropped = 0, wrongly_dropped = 0;
};

/// Every lane the filter drops must be one the scalar test misses within tmax.
template <bool kDistance>
void expect_conservative(const Case& c, const Ray& ray, float tmax, Tally& tally) {
  const PreparedRay pr(ray);
  if (!std::isfinite(pr.sz)) return;
  const unsigned kept = tri4_candidates<kDistance>(block_of(c), pr, tmax);
  for (int lane = 0; lane < 4; ++lane) {
    TriangleHit th;
    const bool hit =
        intersect_triangle(pr, c.v[lane][0], c.v[lane][1], c.v[lane][2], next_float_up(tmax), th) &&
        th.t > ray.tmin;
    ++tally.lanes;
    tally.scalar_hits += hit;
    if (!(kept >> lane & 1u)) {
      ++tally.dropped;
      if (hit) {
        ++tally.wrongly_dropped;
        ADD_FAILURE() << "lane " << lane << " dropped, scalar t = " << th.t << ", tmax " << tmax;
      }
    }
  }
}

class Tri4Filter : public testing::Test {
 protected:
  std::mt19937 rng{11};
  float uniform(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
  Vec3 point(float scale, Vec3 centre) {
    return centre + scale * Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
  }
  Case random_case(float scale, Vec3 centre) {
    Case c;
    for (auto& tri : c.v)
      for (Vec3& p : tri) p = point(scale, centre);
    return c;
  }

  /// Rays of four kinds over triangles of size `scale` around `centre`.
  template <bool kDistance>
  Tally run(float scale, Vec3 centre) {
    Tally t;
    for (int i = 0; i < 4000; ++i) {
      Case c = random_case(scale, centre);
      // Share edges and vertices between lanes, as a mesh does.
      c.v[1][0] = c.v[0][1];
      c.v[1][1] = c.v[0][0];
      c.v[2][0] = c.v[0][2];
      const int kind = i % 4;
      const Vec3 o = point(2 * scale, centre);
      Vec3 target;
      const Vec3* tri = c.v[i % 3];
      const float a = uniform(0, 1), b = uniform(0, 1 - a);
      if (kind == 0) {  // anywhere
        target = point(scale, centre);
      } else if (kind == 1) {  // through a vertex or an edge of lane i % 3
        target = i % 2 ? tri[0] : 0.5f * (tri[1] + tri[2]);
      } else if (kind == 2) {  // leaving a point of the triangle (a shadow ray)
        const Vec3 on = tri[0] + a * (tri[1] - tri[0]) + b * (tri[2] - tri[0]);
        const Vec3 n = glm::normalize(glm::cross(tri[1] - tri[0], tri[2] - tri[0]));
        // Offsets down to the rounding of the point itself, on both sides.
        const float offsets[] = {1e-4f, 1e-7f, 3e-8f, 0.f, -3e-8f, -1e-7f};
        const Vec3 from = on + offsets[(i / 4) % 6] * scale * n;
        expect_conservative<kDistance>(c, Ray{from, o - from}, 1.f, t);
        continue;
      } else {  // ending within ulps of the triangle it aims at: tmax decides
        target = tri[0] + a * (tri[1] - tri[0]) + b * (tri[2] - tri[0]);
        const Ray ray{o, target - o};
        const PreparedRay pr(ray);
        TriangleHit th;
        if (std::isfinite(pr.sz) && intersect_triangle(pr, tri[0], tri[1], tri[2], kInfinity, th))
          for (float end : {th.t, next_float_down(th.t), next_float_down(next_float_down(th.t)),
                            next_float_up(th.t)})
            expect_conservative<kDistance>(c, ray, end, t);
        continue;
      }
      expect_conservative<kDistance>(c, Ray{o, target - o}, kInfinity, t);
    }
    return t;
  }
};

TEST_F(Tri4Filter, DropsOnlyLanesTheScalarTestRejects) {
  for (const auto& [scale, centre] : {std::pair{1.f, Vec3(0.f)},
                                      {1e-5f, Vec3(0.f)},
                                      {1.f, Vec3(3e5f, -2e5f, 1e5f)},
                                      {1e4f, Vec3(0.f)},
                                      {1e-30f, Vec3(1e-30f)}}) {
    const Tally edges = run<false>(scale, centre);
    const Tally distances = run<true>(scale, centre);
    EXPECT_EQ(edges.wrongly_dropped, 0u) << scale;
    EXPECT_EQ(distances.wrongly_dropped, 0u) << scale;
    EXPECT_GT(edges.scalar_hits, edges.lanes / 20) << "the cases must include hits";
    if (scale < 1e-20f) {
      // Edge functions of 1e-60 are zero in float: nothing is certain, all is kept.
      EXPECT_EQ(distances.dropped, 0u);
      continue;
    }
    // The edge pass drops most misses; the distance pass drops more.
    EXPECT_GT(edges.dropped, edges.lanes / 3) << scale;
    EXPECT_GT(distances.dropped, edges.dropped) << scale;
  }
}

TEST_F(Tri4Filter, DistancePassDropsTheSurfaceAShadowRayLeaves) {
  // A ray leaving the middle of lane 0's triangle away from it: the line
  // crosses that triangle (so the edge pass keeps it) behind the origin.
  Case c = random_case(1.f, Vec3(0.f));
  c.v[0][0] = Vec3(-1, -1, 0);
  c.v[0][1] = Vec3(1, -1, 0);
  c.v[0][2] = Vec3(0, 1, 0);
  const PreparedRay pr(Ray{Vec3(0.f, 0.f, 1e-4f), Vec3(0.2f, 0.1f, 1.f)});
  EXPECT_TRUE(tri4_candidates<false>(block_of(c), pr, kInfinity) & 1u);
  EXPECT_FALSE(tri4_candidates<true>(block_of(c), pr, kInfinity) & 1u);
  // Towards it, it is kept; a tmax short of it drops it again.
  const PreparedRay towards(Ray{Vec3(0.f, 0.f, 1.f), Vec3(0.f, 0.f, -1.f)});
  EXPECT_TRUE(tri4_candidates<true>(block_of(c), towards, 2.f) & 1u);
  EXPECT_FALSE(tri4_candidates<true>(block_of(c), towards, 0.5f) & 1u);
}

TEST_F(Tri4Filter, NonFiniteVerticesAreLeftToTheScalarTest) {
  Case c = random_case(1.f, Vec3(0.f));
  c.v[0][0] = Vec3(NAN, 0.f, 0.f);
  c.v[1][1] = Vec3(kInfinity, 0.f, 0.f);
  c.v[2][2] = Vec3(3e38f, -3e38f, 3e38f);
  Tally t;
  for (int i = 0; i < 500; ++i) {
    const Vec3 o = point(2.f, Vec3(0.f));
    expect_conservative<true>(c, Ray{o, point(1.f, Vec3(0.f)) - o}, uniform(0.5f, 3.f), t);
    expect_conservative<false>(c, Ray{o, point(1.f, Vec3(0.f)) - o}, kInfinity, t);
  }
  EXPECT_EQ(t.wrongly_dropped, 0u);
}

}  // namespace
}  // namespace whitted
