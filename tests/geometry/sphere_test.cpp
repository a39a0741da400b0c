#include "geometry/sphere.h"

#include <gtest/gtest.h>

#include <random>

namespace whitted {
namespace {

TEST(Sphere, HitsFrontFaceAtAnalyticDistance) {
  float t;
  ASSERT_TRUE(intersect_sphere({{0, 0, 5}, {0, 0, -1}}, {0, 0, 0}, 1.f, 0.f, kInfinity, t));
  EXPECT_FLOAT_EQ(t, 4.f);
}

TEST(Sphere, FromInsideHitsTheFarSide) {
  float t;
  ASSERT_TRUE(intersect_sphere({{0, 0.5f, 0}, {0, 1, 0}}, {0, 0, 0}, 2.f, 0.f, kInfinity, t));
  EXPECT_FLOAT_EQ(t, 1.5f);
}

TEST(Sphere, BehindTheOriginMisses) {
  float t;
  EXPECT_FALSE(intersect_sphere({{0, 0, 5}, {0, 0, 1}}, {0, 0, 0}, 1.f, 0.f, kInfinity, t));
}

TEST(Sphere, GrazingRaysAreDecidedByDistanceFromTheCentre) {
  float t;
  EXPECT_TRUE(intersect_sphere({{0.999f, 0, 5}, {0, 0, -1}}, {0, 0, 0}, 1.f, 0.f, kInfinity, t));
  EXPECT_NEAR(t, 5.f - std::sqrt(1.f - 0.999f * 0.999f), 1e-5f);
  EXPECT_FALSE(intersect_sphere({{1.001f, 0, 5}, {0, 0, -1}}, {0, 0, 0}, 1.f, 0.f, kInfinity, t));
}

TEST(Sphere, RespectsTheInterval) {
  float t;
  EXPECT_FALSE(intersect_sphere({{0, 0, 5}, {0, 0, -1}}, {0, 0, 0}, 1.f, 0.f, 3.f, t));
  ASSERT_TRUE(intersect_sphere({{0, 0, 5}, {0, 0, -1}}, {0, 0, 0}, 1.f, 4.5f, kInfinity, t));
  EXPECT_FLOAT_EQ(t, 6.f);
}

// NUMERICS.md H3: with the Hearn-Baker discriminant a unit sphere 1e5 away is
// still hit exactly where the double-precision answer says.
TEST(Sphere, FarSphereKeepsItsSilhouetteAndDistance) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (float dist : {1e2f, 1e4f, 1e5f}) {
    int flips = 0;
    double worst_ulps = 0;
    for (int i = 0; i < 20000; ++i) {
      DVec3 target(u(rng), u(rng), 0.0);
      Vec3 dir = glm::normalize(Vec3(DVec3(target.x, target.y, -double(dist))));
      float t;
      bool hit = intersect_sphere({{0, 0, 0}, dir}, {0, 0, -dist}, 1.f, 0.f, kInfinity, t);
      // Oracle in double on the same float inputs (d is not exactly unit length).
      DVec3 d(dir), c(0, 0, -dist);
      double dd = glm::dot(d, d), b = glm::dot(c, d) / dd;
      DVec3 v = c - b * d;
      double disc = 1.0 - glm::dot(v, v);
      bool ref = disc > 0;
      if (std::fabs(disc) < 1e-4) continue;  // inside the float ambiguity band
      flips += hit != ref;
      if (hit && ref) {
        double tref = b - std::sqrt(disc / dd);
        double ulp = std::nextafter(float(tref), INFINITY) - float(tref);
        worst_ulps = std::max(worst_ulps, std::fabs(t - tref) / ulp);
      }
    }
    EXPECT_EQ(flips, 0) << "distance " << dist;
    EXPECT_LE(worst_ulps, 4.0) << "distance " << dist;
  }
}

TEST(Sphere, ReprojectedPointLiesOnTheSphereWithinItsBound) {
  const Vec3 c{1000.f, -20.f, 3.f};
  const Vec3 org{1000.f, -20.f, 50.f};
  Ray r{org, glm::normalize(c + Vec3(0.5f, 0.3f, 1.5f) - org)};
  float t;
  ASSERT_TRUE(intersect_sphere(r, c, 2.f, 0.f, kInfinity, t));
  SpherePoint sp = sphere_point(r, t, c, 2.f);
  double dist = glm::length(DVec3(sp.p) - DVec3(c));
  EXPECT_NEAR(dist, 2.0, glm::length(DVec3(sp.error)));
}

}  // namespace
}  // namespace whitted
