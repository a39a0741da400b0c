// Spawned rays never re-hit the surface they leave (NUMERICS.md H1, after pbrt-v4's
// Triangle.Reintersect and TestReintersectConvex), over scales from 1e-4 to 1e4
// and positions up to 1e6: the offset follows the hit point's error bound.

#include "geometry/offset.h"
#include "geometry/quadric.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"

#include <gtest/gtest.h>

#include <random>

namespace whitted {
namespace {

class Sampler {
 public:
  explicit Sampler(unsigned seed) : rng_(seed) {}
  float uniform() { return u_(rng_); }
  float log_uniform(float lo_exp, float hi_exp) {
    return std::pow(10.f, lo_exp + (hi_exp - lo_exp) * uniform());
  }
  Vec3 direction() {
    float z = 1.f - 2.f * uniform(), phi = 6.2831853f * uniform(),
          s = std::sqrt(std::max(0.f, 1.f - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
  }
  /// A direction in the hemisphere of n.
  Vec3 around(Vec3 n) {
    Vec3 d = direction();
    return glm::dot(d, n) < 0.f ? -d : d;
  }

 private:
  std::mt19937 rng_;
  std::uniform_real_distribution<float> u_{0.f, 1.f};
};

TEST(SelfIntersection, TrianglesAreNeverReHitFromTheirOwnSurface) {
  Sampler s(1);
  int rehits = 0, trials = 0;
  for (int tri = 0; tri < 400; ++tri) {
    float scale = s.log_uniform(-4, 4), place = s.log_uniform(-4, 6);
    Vec3 base = place * s.direction();
    Vec3 p0 = base + scale * s.direction(), p1 = base + scale * s.direction(),
         p2 = base + scale * s.direction();
    Vec3 n = glm::cross(p1 - p0, p2 - p0);
    if (!(glm::length(n) > 1e-6f * scale * scale)) continue;
    n = glm::normalize(n);
    Vec3 target = 0.2f * p0 + 0.3f * p1 + 0.5f * p2;
    Vec3 org = target + s.log_uniform(-3, 3) * s.around(n);
    TriangleHit h;
    if (!intersect_triangle({org, glm::normalize(target - org)}, p0, p1, p2, kInfinity, h))
      continue;
    Vec3 p = h.b0 * p0 + h.b1 * p1 + h.b2 * p2;
    Vec3 err = triangle_point_error(h, p0, p1, p2);
    for (int k = 0; k < 100; ++k) {
      Vec3 w = s.direction();  // both hemispheres
      Vec3 o = offset_ray_origin(p, err, n, w);
      TriangleHit again;
      rehits += intersect_triangle({o, w}, p0, p1, p2, kInfinity, again);
      ++trials;
    }
  }
  EXPECT_GT(trials, 20000);
  EXPECT_EQ(rehits, 0);
}

TEST(SelfIntersection, SpheresAreNeverReHitByOutgoingRays) {
  Sampler s(2);
  int rehits = 0, trials = 0;
  for (int sph = 0; sph < 400; ++sph) {
    float r = s.log_uniform(-4, 4), place = s.log_uniform(-4, 6);
    Vec3 c = place * s.direction();
    Vec3 org = c + r * s.log_uniform(0.1f, 3) * s.direction();
    Vec3 aim = c + 0.9f * r * s.direction();
    Ray ray{org, glm::normalize(aim - org)};
    float t;
    if (!intersect_sphere(ray, c, r, 0.f, kInfinity, t)) continue;
    SpherePoint sp = sphere_point(ray, t, c, r);
    Vec3 n = glm::normalize(sp.p - c);
    for (int k = 0; k < 100; ++k) {
      Vec3 w = s.around(n);  // leaving a convex surface: any hit is a self-hit
      Vec3 o = offset_ray_origin(sp.p, sp.error, n, w);
      float t2;
      rehits += intersect_sphere({o, w}, c, r, 0.f, kInfinity, t2);
      ++trials;
    }
  }
  EXPECT_GT(trials, 20000);
  EXPECT_EQ(rehits, 0);
}

TEST(SelfIntersection, QuadricsAreNeverReHitByOutgoingRays) {
  Sampler s(3);
  int rehits = 0, trials = 0;
  for (int q = 0; q < 200; ++q) {
    double r = s.log_uniform(-3, 3);
    DVec3 centre = double(s.log_uniform(-3, 5)) * DVec3(s.direction());
    DMat4 l2w(1.0);
    l2w[3] = glm::dvec4(centre, 1.0);
    // Ellipsoid radii r, 2r, r/2: convex, so any hit of an outgoing ray is a self-hit.
    std::array<double, 10> k{1 / (r * r), 1 / (4 * r * r), 4 / (r * r), 0, 0, 0, 0, 0, 0, -1};
    Quadric quad = make_quadric(k, l2w, DVec3(-r, -2 * r, -r / 2), DVec3(r, 2 * r, r / 2));
    Vec3 org = Vec3(centre) + float(5 * r) * s.direction();
    Ray ray{org, glm::normalize(Vec3(centre) - org)};
    float t;
    if (!intersect_quadric(ray, quad, 0.f, kInfinity, t)) continue;
    Vec3 p = ray.at(t);
    Vec3 err = ray_point_error(ray, t);
    Vec3 n = quadric_normal(quad, ray, t);
    for (int i = 0; i < 100; ++i) {
      Vec3 w = s.around(n);
      Vec3 o = offset_ray_origin(p, err, n, w);
      float t2;
      rehits += intersect_quadric({o, w}, quad, 0.f, kInfinity, t2);
      ++trials;
    }
  }
  EXPECT_GT(trials, 10000);
  EXPECT_EQ(rehits, 0);
}

}  // namespace
}  // namespace whitted
