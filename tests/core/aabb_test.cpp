#include "core/aabb.h"

#include <gtest/gtest.h>

namespace whitted {
namespace {

const Aabb kUnit{{0, 0, 0}, {1, 1, 1}};

float slab(const Ray& r, const Aabb& b = kUnit) {
  return intersect_box(b, PreparedRay(r), r.tmin, r.tmax);
}

TEST(Aabb, SlabTestEntryDistance) {
  EXPECT_FLOAT_EQ(slab({{0.5f, 0.5f, 3}, {0, 0, -1}}), 2.f);
  EXPECT_FLOAT_EQ(slab({{0.5f, 0.5f, 0.5f}, {0, 0, -1}}), 0.f) << "inside: entry at tmin";
  EXPECT_EQ(slab({{0.5f, 0.5f, 3}, {0, 0, 1}}), kInfinity) << "box behind";
  EXPECT_EQ(slab({{2, 0.5f, 3}, {0, 0, -1}}), kInfinity) << "beside";
  EXPECT_EQ(slab({{0.5f, 0.5f, 3}, {0, 0, -1}, 0.f, 1.f}), kInfinity) << "beyond tmax";
}

TEST(Aabb, AxisParallelRaysWithSignedZerosAndOriginsOnSlabPlanes) {
  for (float zero : {0.f, -0.f}) {
    EXPECT_FLOAT_EQ(slab({{0.5f, zero, 3}, {zero, zero, -1}}), 2.f);
    // Origin exactly on the y = 0 and x = 1 planes with d = 0 there: 0 * inf is NaN,
    // which must leave the interval alone (conservative), not reject.
    EXPECT_FLOAT_EQ(slab({{1.f, 0.f, 3}, {zero, zero, -1}}), 2.f);
  }
}

TEST(Aabb, ZeroThicknessBoxesAreHit) {
  Aabb flat{{0, 0, 1}, {1, 1, 1}};
  EXPECT_FLOAT_EQ(slab({{0.5f, 0.5f, 3}, {0, 0, -1}}, flat), 2.f);
  EXPECT_FLOAT_EQ(slab({{0.5f, 0.5f, 3}, glm::normalize(Vec3(0.01f, 0, -1))}, flat),
                  2.f * std::sqrt(1 + 1e-4f));
}

TEST(Aabb, GrazingRaysAreKeptByTheConservativeFactor) {
  // Rays that touch the box only along its x = 1, z = 1 edge: the exact entry and
  // exit distances are equal, so rounding alone would reject some of them; the
  // conservative far bound (1 + 2 gamma(3)) must keep every one.
  int misses = 0;
  for (int i = 1; i < 1000; ++i) {
    Vec3 org{2.f + 0.0037f * i, 0.001f * i, 0.f - 0.0037f * i};
    Vec3 target{1.f, 0.001f * i, 1.f};
    Ray r{org, glm::normalize(target - org)};
    misses += slab(r) == kInfinity;
  }
  EXPECT_EQ(misses, 0);
}

TEST(Aabb, UnionAndHalfArea) {
  Aabb b;
  EXPECT_TRUE(b.empty());
  b.extend(Vec3(0));
  b.extend(Vec3(1, 2, 3));
  EXPECT_FLOAT_EQ(b.half_area(), 1 * 2 + 2 * 3 + 3 * 1);
  EXPECT_EQ(b.centre(), Vec3(0.5f, 1.f, 1.5f));
}

}  // namespace
}  // namespace whitted
