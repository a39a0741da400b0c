// The double-precision oracle: definite answers away from edges, silhouettes
// and the ray's ends, AMBIGUOUS within float rounding of them.

#include "lab/oracle.h"
#include "scene/builder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace whitted {
namespace {

Geometry one_triangle_and_sphere() {
  Geometry g;
  g.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  g.tri_indices = {{0, 1, 2}};
  g.tri_material = {0};
  g.tri_object = {0};
  g.sphere_centre = {{5, 0, 0}};
  g.sphere_radius = {1.f};
  g.sphere_material = {0};
  g.sphere_object = {1};
  return g;
}

TEST(Oracle, TriangleInteriorHitsAndOutsideMisses) {
  const Geometry g = one_triangle_and_sphere();
  OracleAnswer a = oracle_primitive(g, 0, Ray{{0.25f, 0.25f, 2.f}, {0, 0, -1}});
  EXPECT_EQ(a.verdict, OracleVerdict::kHit);
  EXPECT_DOUBLE_EQ(a.t, 2.0);
  a = oracle_primitive(g, 0, Ray{{0.75f, 0.75f, 2.f}, {0, 0, -1}});
  EXPECT_EQ(a.verdict, OracleVerdict::kMiss);
}

TEST(Oracle, TriangleEdgeWithinRoundingIsAmbiguous) {
  const Geometry g = one_triangle_and_sphere();
  // On the hypotenuse x + y = 1, to within a float ulp.
  const OracleAnswer a =
      oracle_primitive(g, 0, Ray{{0.5f, std::nextafter(0.5f, 1.f), 2.f}, {0, 0, -1}});
  EXPECT_EQ(a.verdict, OracleVerdict::kAmbiguous);
  EXPECT_EQ(a.why, "edge");
  // A thousand ulps inside is definite.
  const OracleAnswer b = oracle_primitive(g, 0, Ray{{0.5f, 0.4999f, 2.f}, {0, 0, -1}});
  EXPECT_EQ(b.verdict, OracleVerdict::kHit);
}

TEST(Oracle, SphereSilhouetteIsAmbiguousAndCentreHits) {
  const Geometry g = one_triangle_and_sphere();
  const OracleAnswer centre = oracle_primitive(g, 1, Ray{{5, 0, 10}, {0, 0, -1}});
  EXPECT_EQ(centre.verdict, OracleVerdict::kHit);
  EXPECT_NEAR(centre.t, 9.0, 1e-12);
  const OracleAnswer graze = oracle_primitive(g, 1, Ray{{6, 0, 10}, {0, 0, -1}});
  EXPECT_EQ(graze.verdict, OracleVerdict::kAmbiguous);
  EXPECT_EQ(graze.why, "silhouette");
  EXPECT_EQ(oracle_primitive(g, 1, Ray{{6.01f, 0, 10}, {0, 0, -1}}).verdict, OracleVerdict::kMiss);
}

TEST(Oracle, HitAtTheRaysStartIsAmbiguous) {
  const Geometry g = one_triangle_and_sphere();
  // Leaving the triangle's plane from a point on it.
  const OracleAnswer a = oracle_primitive(g, 0, Ray{{0.25f, 0.25f, 1e-9f}, {0, 0, -1}});
  EXPECT_EQ(a.verdict, OracleVerdict::kAmbiguous);
  EXPECT_EQ(a.why, "tmin");
}

TEST(Oracle, ClosestAndOccludedOverEveryPrimitive) {
  const Geometry g = one_triangle_and_sphere();
  // Along -x at z = 0.5: parallel to the triangle's plane, into the sphere.
  const Ray r{{10, 0, 0.5f}, {-1, 0, 0}};
  const OracleAnswer c = oracle_closest(g, r);
  EXPECT_EQ(c.verdict, OracleVerdict::kHit);
  EXPECT_EQ(c.prim, g.sphere_begin());
  EXPECT_NEAR(c.t, 5.0 - std::sqrt(0.75), 1e-9);
  Ray shadow = r;
  shadow.tmax = 4.f;  // stops before the sphere
  EXPECT_EQ(oracle_occluded(g, shadow).verdict, OracleVerdict::kMiss);
  shadow.tmax = 4.5f;
  EXPECT_EQ(oracle_occluded(g, shadow).verdict, OracleVerdict::kHit);
}

}  // namespace
}  // namespace whitted
