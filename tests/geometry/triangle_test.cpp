#include "geometry/triangle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace whitted {
namespace {

const Vec3 kP0{0, 0, 0}, kP1{1, 0, 0}, kP2{0, 1, 0};

TEST(Triangle, HitsInteriorWithAnalyticDistanceAndBarycentrics) {
  Ray r{{0.25f, 0.25f, 2.f}, {0, 0, -1}};
  TriangleHit h;
  ASSERT_TRUE(intersect_triangle(r, kP0, kP1, kP2, kInfinity, h));
  EXPECT_FLOAT_EQ(h.t, 2.f);
  EXPECT_FLOAT_EQ(h.b1, 0.25f);
  EXPECT_FLOAT_EQ(h.b2, 0.25f);
  EXPECT_FLOAT_EQ(h.b0, 0.5f);
}

TEST(Triangle, IsTwoSided) {
  Ray r{{0.25f, 0.25f, -3.f}, {0, 0, 1}};
  TriangleHit h;
  ASSERT_TRUE(intersect_triangle(r, kP0, kP1, kP2, kInfinity, h));
  EXPECT_FLOAT_EQ(h.t, 3.f);
}

TEST(Triangle, MissesOutsideBehindAndBeyondTmax) {
  TriangleHit h;
  EXPECT_FALSE(intersect_triangle({{0.6f, 0.6f, 1.f}, {0, 0, -1}}, kP0, kP1, kP2, kInfinity, h));
  EXPECT_FALSE(intersect_triangle({{0.2f, 0.2f, 1.f}, {0, 0, 1}}, kP0, kP1, kP2, kInfinity, h))
      << "triangle behind the origin";
  EXPECT_FALSE(intersect_triangle({{0.2f, 0.2f, 1.f}, {0, 0, -1}}, kP0, kP1, kP2, 0.5f, h))
      << "hit beyond tmax";
}

TEST(Triangle, GrazingRayInThePlaneMisses) {
  TriangleHit h;
  EXPECT_FALSE(intersect_triangle({{-1.f, 0.2f, 0.f}, {1, 0, 0}}, kP0, kP1, kP2, kInfinity, h));
}

TEST(Triangle, OriginOnTheTriangleDoesNotHitItself) {
  TriangleHit h;
  EXPECT_FALSE(intersect_triangle({{0.2f, 0.2f, 0.f}, {0, 0, 1}}, kP0, kP1, kP2, kInfinity, h));
  EXPECT_FALSE(
      intersect_triangle({{0.2f, 0.2f, 0.f}, {0.3f, 0.1f, -1}}, kP0, kP1, kP2, kInfinity, h));
}

TEST(Triangle, HugeTriangleHitNearTheOriginIsKeptWithAnAccurateDistance) {
  // A ray leaving a point 5 mm above a 2 km ground triangle (found by whitted
  // check on teapot-stadium: the float error bound on t, which grows with the
  // triangle, rejected this hit and had t off by 0.3 %).
  const Vec3 a{-1000.f, -6.f, -1014.f}, b{1000.f, -6.f, 986.f}, c{1000.f, -6.f, -1014.f};
  const Ray r{{701.1729125976562f, -5.9948649406433105f, 530.1258544921875f},
              {-0.7065466642379761f, -0.5876960754394531f, 0.3942146599292755f}};
  TriangleHit h;
  ASSERT_TRUE(intersect_triangle(r, a, b, c, kInfinity, h));
  const double exact = (double(r.org.y) + 6.0) / -double(r.dir.y);
  EXPECT_NEAR(h.t, exact, 1e-6 * exact);
}

TEST(Triangle, HugeTriangleStillRejectsHitsWithinTheOriginsRounding) {
  // Leaving the same triangle from a point on it (to float precision): the
  // plane is crossed within an ulp of the origin, which is a self-hit.
  const Vec3 a{-1000.f, -6.f, -1014.f}, b{1000.f, -6.f, 986.f}, c{1000.f, -6.f, -1014.f};
  const Ray r{{701.17291f, std::nextafter(-6.f, 0.f), 530.12585f}, {-0.7f, -0.6f, 0.39f}};
  TriangleHit h;
  EXPECT_FALSE(intersect_triangle(r, a, b, c, kInfinity, h));
}

TEST(Triangle, DegenerateTrianglesNeverHit) {
  TriangleHit h;
  EXPECT_FALSE(intersect_triangle({{0.f, 0.f, 1.f}, {0, 0, -1}}, kP0, kP0, kP0, kInfinity, h));
  EXPECT_FALSE(
      intersect_triangle({{0.5f, 0.f, 1.f}, {0, 0, -1}}, kP0, kP1, {2, 0, 0}, kInfinity, h));
  const Vec3 nan(NAN);
  EXPECT_FALSE(intersect_triangle({{0.2f, 0.2f, 1.f}, {0, 0, -1}}, kP0, kP1, nan, kInfinity, h));
}

// Watertightness (NUMERICS.md H2): a closed fan of triangles around a shared
// vertex; rays aimed exactly at the centre vertex and at points of the shared
// spokes must hit at least one triangle, at any distance from the origin.
TEST(Triangle, SharedEdgesAndVerticesOfAFanDoNotLeak) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  constexpr int kSides = 7;
  for (float offset : {0.f, 1e3f, 1e5f}) {
    const Vec3 centre = Vec3(offset) + Vec3(0.013f, -0.021f, 0.2f);
    std::vector<Vec3> rim;
    for (int k = 0; k < kSides; ++k) {
      float a = 6.2831853f * k / kSides;
      rim.push_back(Vec3(offset) + Vec3(std::cos(a), std::sin(a), 0.1f * std::sin(3.f * a)));
    }
    int leaks = 0;
    for (int i = 0; i < 20000; ++i) {
      const int spoke = i % kSides;
      const Vec3 target = i % 3 == 0 ? centre : centre + 0.9f * u(rng) * (rim[spoke] - centre);
      const Vec3 org = Vec3(offset) + Vec3(2.f * u(rng) - 1.f, 2.f * u(rng) - 1.f, 3.f + u(rng));
      const Ray r{org, target - org};  // unnormalised: the direction is exact up to one rounding
      bool hit = false;
      for (int k = 0; k < kSides && !hit; ++k) {
        TriangleHit h;
        hit = intersect_triangle(r, centre, rim[k], rim[(k + 1) % kSides], kInfinity, h);
      }
      leaks += hit ? 0 : 1;
    }
    EXPECT_EQ(leaks, 0) << "offset " << offset;
  }
}

TEST(Triangle, PointErrorBoundCoversTheComputedPoint) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int i = 0; i < 1000; ++i) {
    Vec3 p0 = 1000.f * Vec3(u(rng), u(rng), u(rng)), p1 = p0 + Vec3(u(rng), u(rng), 1),
         p2 = p0 + Vec3(1, u(rng), u(rng));
    Vec3 target = 0.3f * p0 + 0.3f * p1 + 0.4f * p2;
    Ray r{target + Vec3(5, 7, 11), glm::normalize(-Vec3(5, 7, 11))};
    TriangleHit h;
    if (!intersect_triangle(r, p0, p1, p2, kInfinity, h)) continue;
    Vec3 p = h.b0 * p0 + h.b1 * p1 + h.b2 * p2;
    Vec3 err = triangle_point_error(h, p0, p1, p2);
    // The double-precision point with the same barycentrics lies within the bound.
    DVec3 exact = double(h.b0) * DVec3(p0) + double(h.b1) * DVec3(p1) + double(h.b2) * DVec3(p2);
    for (int k = 0; k < 3; ++k) EXPECT_LE(std::fabs(double(p[k]) - exact[k]), double(err[k]));
  }
}

}  // namespace
}  // namespace whitted
