#include "geometry/quadric.h"

#include "scene/builder.h"
#include "scene/shapes.h"

#include <gtest/gtest.h>

#include <random>

namespace whitted {
namespace {

TEST(SolveQuadratic, OrdersRootsAndAvoidsCancellation) {
  double r[2];
  ASSERT_EQ(solve_quadratic(1, -3, 2, 0, r), 2);
  EXPECT_DOUBLE_EQ(r[0], 1);
  EXPECT_DOUBLE_EQ(r[1], 2);
  // x^2 - 1e8 x + 1: the small root 1e-8 is lost by the textbook formula.
  ASSERT_EQ(solve_quadratic(1, -1e8, 1, 0, r), 2);
  EXPECT_NEAR(r[0], 1e-8, 1e-22);
  EXPECT_NEAR(r[1], 1e8, 1e-6);
}

TEST(SolveQuadratic, DegenerateLeadingCoefficientIsLinearNeverNaN) {
  double r[2];
  ASSERT_EQ(solve_quadratic(0, 2, -4, 0, r), 1);
  EXPECT_DOUBLE_EQ(r[0], 2);
  EXPECT_EQ(solve_quadratic(0, 0, 1, 0, r), 0) << "a = b = 0: no root, not inf or NaN";
  EXPECT_EQ(solve_quadratic(1e-30, 0, 1, 1e-20, r), 0);
  EXPECT_EQ(solve_quadratic(1, 0, 1, 0, r), 0) << "negative discriminant";
}

/// A scene holding one shape, with the camera at the origin so no rebase happens.
Geometry one_shape(const std::function<void(SceneBuilder&)>& add) {
  SceneBuilder b("test");
  CameraSpec cam;
  cam.eye = DVec3(0.0);
  cam.look_at = DVec3(0, 0, -1);
  b.set_camera(cam);
  add(b);
  return b.finish().geometry;
}

struct Probe {
  bool hit;
  float t;
  Vec3 n;
};

Probe trace(const Geometry& g, Ray r) {
  Hit h{r.tmax};
  bool found = false;
  for (uint32_t p = 0; p < g.bounded_count(); ++p) found |= g.intersect(p, r, h);
  found |= g.intersect_unbounded(r, h);
  if (!found) return {false, 0, Vec3(0)};
  return {true, h.t, g.surface(r, h).n_outward};
}

TEST(Quadric, CylinderSideHasAnalyticHitAndRadialNormal) {
  Geometry g = one_shape([](SceneBuilder& b) {
    add_cone(b, DMat4(1.0), {0, 0, 0}, {0, 2, 0}, 1, 1, false, 0);
  });
  Probe p = trace(g, {{0, 1, 5}, {0, 0, -1}});
  ASSERT_TRUE(p.hit);
  EXPECT_NEAR(p.t, 4.f, 1e-6f);
  EXPECT_NEAR(p.n.z, 1.f, 1e-6f);
  EXPECT_FALSE(trace(g, {{0, 2.5f, 5}, {0, 0, -1}}).hit) << "above the clip box";
}

TEST(Quadric, RayParallelToTheAxisNeitherHitsTheSideNorMakesNaN) {
  Geometry g = one_shape([](SceneBuilder& b) {
    add_cone(b, DMat4(1.0), {0, 0, 0}, {0, 2, 0}, 1, 1, false, 0);
  });
  EXPECT_FALSE(trace(g, {{0.5f, -1, 0}, {0, 1, 0}}).hit) << "uncapped: straight through";
  EXPECT_FALSE(trace(g, {{1.5f, -1, 0}, {0, 1, 0}}).hit);
  Probe on_surface = trace(g, {{1.f, -1, 0}, {0, 1, 0}});  // along the wall: no NaN either way
  if (on_surface.hit) {
    EXPECT_TRUE(is_finite(on_surface.n));
  }
}

TEST(Quadric, CappedCylinderIsClosedAtTheRim) {
  Geometry g = one_shape([](SceneBuilder& b) {
    add_cone(b, DMat4(1.0), {0, 0, 0}, {0, 2, 0}, 1, 1, true, 0);
  });
  Probe top = trace(g, {{0.2f, 5, 0.1f}, {0, -1, 0}});
  ASSERT_TRUE(top.hit);
  EXPECT_NEAR(top.t, 3.f, 1e-6f);
  EXPECT_NEAR(top.n.y, 1.f, 1e-6f);
  Probe bottom = trace(g, {{0.2f, -5, 0.1f}, {0, 1, 0}});
  ASSERT_TRUE(bottom.hit);
  EXPECT_NEAR(bottom.n.y, -1.f, 1e-6f);
  // Rays aimed exactly at points of the top rim from outside must not slip through the seam.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 6.2831853f);
  int leaks = 0;
  for (int i = 0; i < 5000; ++i) {
    float phi = u(rng);
    Vec3 target{std::cos(phi), 2.f, std::sin(phi)};
    Vec3 org = 3.f * Vec3(target.x, 0, target.z) + Vec3(0, 3.5f, 0);
    leaks += trace(g, {org, glm::normalize(target - org)}).hit ? 0 : 1;
  }
  EXPECT_EQ(leaks, 0);
}

TEST(Quadric, ConeApexGivesAFiniteNormal) {
  Geometry g = one_shape([](SceneBuilder& b) {
    add_cone(b, DMat4(1.0), {0, 0, 0}, {0, 1, 0}, 1, 0, true, 0);
  });
  Probe p = trace(g, {{0, 3, 0}, {0, -1, 0}});
  ASSERT_TRUE(p.hit);
  EXPECT_NEAR(p.t, 2.f, 1e-5f);
  EXPECT_TRUE(is_finite(p.n));
  Probe side = trace(g, {{0, 0.5f, 5}, {0, 0, -1}});
  ASSERT_TRUE(side.hit);
  EXPECT_NEAR(side.t, 4.5f, 1e-5f);
  EXPECT_NEAR(side.n.z, std::sqrt(0.5f), 1e-5f) << "45 degree cone: normal at 45 degrees";
}

TEST(Quadric, ParaboloidRayAlongTheAxisIsALinearRootWithTheRightDistance) {
  // x^2 + z^2 = (r^2/h) y with r = 1, h = 1: a ray down at x = 0.5 hits y = 0.25.
  Geometry g = one_shape([](SceneBuilder& b) {
    add_paraboloid(b, DMat4(1.0), {0, 0, 0}, {0, 1, 0}, 1, false, 0);
  });
  Probe p = trace(g, {{0.5f, 3, 0}, {0, -1, 0}});
  ASSERT_TRUE(p.hit);
  EXPECT_NEAR(p.t, 2.75f, 4 * 2.75f * 1.2e-7f);
}

TEST(Quadric, EllipsoidAndHyperboloidHitWhereTheirEquationsSay) {
  Geometry e = one_shape([](SceneBuilder& b) {
    add_ellipsoid(b, DMat4(1.0), {0, 0, 0}, {3, 2, 1}, 0);
  });
  EXPECT_NEAR(trace(e, {{10, 0, 0}, {-1, 0, 0}}).t, 7.f, 1e-5f);
  EXPECT_NEAR(trace(e, {{0, 10, 0}, {0, -1, 0}}).t, 8.f, 1e-5f);
  EXPECT_NEAR(trace(e, {{0, 0, 10}, {0, 0, -1}}).t, 9.f, 1e-5f);
  Geometry h = one_shape([](SceneBuilder& b) {
    add_hyperboloid(b, DMat4(1.0), {0, 0, 0}, {0, 2, 0}, 0.5, 1, false, 0);
  });
  EXPECT_NEAR(trace(h, {{5, 1, 0}, {-1, 0, 0}}).t, 4.5f, 1e-5f) << "waist radius at mid-height";
  EXPECT_NEAR(trace(h, {{5, 1.999f, 0}, {-1, 0, 0}}).t,
              5.f - std::sqrt(0.25f + 0.75f * 0.999f * 0.999f), 1e-4f);
}

TEST(Quadric, UnclippedQuadricIsUnbounded) {
  SceneBuilder b("test");
  CameraSpec cam;
  cam.eye = DVec3(0, 0, 10);
  b.set_camera(cam);
  std::array<double, 10> c{1, 1, 0, 0, 0, 0, 0, 0, 0, -1};  // infinite cylinder along z
  b.add_quadric(c, DMat4(1.0), DVec3(-INFINITY), DVec3(INFINITY), -1, 0, b.new_object());
  Geometry g = b.finish().geometry;
  EXPECT_EQ(g.bounded_count(), 0u);
  EXPECT_EQ(g.open_quadrics.size(), 1u);
  Probe p = trace(g, {{5, 0, 0}, {-1, 0, 0}});  // relative to the eye at z = 10
  ASSERT_TRUE(p.hit);
  EXPECT_NEAR(p.t, 4.f, 1e-6f);
}

}  // namespace
}  // namespace whitted
