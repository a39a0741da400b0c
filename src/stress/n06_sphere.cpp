// N6 (NUMERICS.md H3): a sphere far away or small keeps its silhouette and its
// distance. Each ray's answer is compared with the double-precision oracle on
// the same float inputs.

#include "geometry/sphere.h"
#include "geometry/textbook.h"
#include "lab/oracle.h"
#include "stress/stress_util.h"

#include <cstdio>

namespace whitted {

namespace {

struct SphereCase {
  std::string name;
  Vec3 origin;  ///< ray origin
  Vec3 centre;
  float radius;
};

struct SphereErrors {
  size_t rays = 0, flips = 0, ambiguous = 0, over_4_ulp = 0;
  double max_ulp = 0.0, max_rel_r = 0.0;
};

SphereErrors measure(const SphereCase& c, bool naive, size_t disk_rays, size_t rim_rays,
                     uint64_t seed) {
  Geometry g;
  g.positions.reserve(1);
  g.sphere_centre = {c.centre};
  g.sphere_radius = {c.radius};
  g.sphere_material = {0};
  g.sphere_object = {0};
  StressRng rng(seed);
  // Aim points on a disk of radius 1.5 r facing the origin, then at the rim +- k 2^-12 r.
  const DVec3 to_centre = glm::normalize(DVec3(c.centre) - DVec3(c.origin));
  const DVec3 a = glm::normalize(
      glm::cross(to_centre, std::abs(to_centre.y) < 0.9 ? DVec3(0, 1, 0) : DVec3(1, 0, 0)));
  const DVec3 b = glm::cross(to_centre, a);
  SphereErrors e;
  for (size_t i = 0; i < disk_rays + rim_rays; ++i) {
    const double phi = rng.uniform(0, 2 * kPi);
    double rho;
    if (i < disk_rays) {
      rho = 1.5 * std::sqrt(rng.uniform());
    } else {
      const int k = int(rng.next() % 65) - 32;
      rho = 1.0 + k * 0x1p-12;
    }
    const DVec3 aim =
        DVec3(c.centre) + double(c.radius) * rho * (std::cos(phi) * a + std::sin(phi) * b);
    const Ray r{c.origin, Vec3(aim - DVec3(c.origin))};
    const OracleAnswer o = oracle_primitive(g, 0, r);
    float t = 0.f;
    const bool hit = naive ? intersect_sphere_naive(r, c.centre, c.radius, 0.f, kInfinity, t)
                           : intersect_sphere(r, c.centre, c.radius, 0.f, kInfinity, t);
    ++e.rays;
    if (o.verdict == OracleVerdict::kAmbiguous) {
      ++e.ambiguous;
      continue;
    }
    if (hit != (o.verdict == OracleVerdict::kHit)) {
      ++e.flips;
      continue;
    }
    if (!hit) continue;
    const float tr = float(o.t);
    const double ulp = double(next_float_up(tr)) - double(tr);
    const double err = std::abs(double(t) - o.t);
    e.max_ulp = std::max(e.max_ulp, err / ulp);
    e.over_4_ulp += err > 4 * ulp;
    e.max_rel_r = std::max(e.max_rel_r, err * glm::length(DVec3(r.dir)) / double(c.radius));
  }
  return e;
}

}  // namespace

void stress_n6(StressContext& ctx) {
  std::vector<SphereCase> cases;
  for (double d : {1e1, 1e2, 1e3, 1e4, 3e4, 1e5}) {
    char name[32];
    std::snprintf(name, sizeof name, "r=1 D=%g", d);
    cases.push_back({name, Vec3(0.f), Vec3(0.f, 0.f, float(-d)), 1.f});
  }
  cases.push_back({"r=1e-4 D=10", Vec3(0.f), Vec3(0.f, 0.f, -10.f), 1e-4f});
  cases.push_back({"r=1 D=10 O=1e6", Vec3(1e6f), Vec3(1e6f, 1e6f, 1e6f - 10.f), 1.f});
  const size_t disk = ctx.pick<size_t>(20000, 200000), rim = ctx.pick<size_t>(4000, 20000);
  for (bool naive : {false, true}) {
    const std::string variant = naive ? "textbook(naive)" : "robust(RTG7)";
    uint64_t seed = 60;
    for (const SphereCase& c : cases) {
      const SphereErrors e = measure(c, naive, disk, rim, seed++);
      char detail[160];
      std::snprintf(detail, sizeof detail, "%s: %zu rays, %zu ambiguous, max %.3g ulp, %.3g r",
                    c.name.c_str(), e.rays, e.ambiguous, e.max_ulp, e.max_rel_r);
      const std::string structure = c.name;
      ctx.report("N6", variant, structure, "hit/miss flips vs oracle", double(e.flips), 0, !naive,
                 detail);
      ctx.report("N6", variant, structure, "hits with |t - t_ref| > 4 ulp", double(e.over_4_ulp), 0,
                 !naive, detail);
    }
  }
}

}  // namespace whitted
