// N1 and N2 (NUMERICS.md H1): a ray spawned from a hit must never hit the
// surface it leaves. After pbrt-v4's TEST(Triangle, Reintersect) and
// TestReintersectConvex, run through our own spawn policies.

#include "geometry/offset.h"
#include "scene/builder.h"
#include "scene/shapes.h"
#include "stress/stress_cores.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cstring>

namespace whitted {

namespace {

/// Where a ray leaving surface point s towards w starts, and its tmin, for one
/// of N1's spawn variants.
struct SpawnVariant {
  std::string name;
  Numerics numerics;       ///< primitive tests (textbook: Moller-Trumbore, naive sphere)
  int policy;              ///< 0 error bounds, 1 RTG6, 2 fixed tmin
  double tmin_of_extent;   ///< policy 2: tmin = this x the scene extent, or
  float tmin_fixed = 0.f;  ///< this when tmin_of_extent is 0
  bool required = false;
};

std::vector<SpawnVariant> spawn_variants() {
  return {{"robust", Numerics::kRobust, 0, 0.0, 0.f, true},
          {"rtg6", Numerics::kRobust, 1, 0.0, 0.f, true},  // required for triangles only (N1)
          {"tmin=1e-4", Numerics::kRobust, 2, 0.0, 1e-4f},
          {"tmin=1e-3*extent", Numerics::kRobust, 2, 1e-3},
          {"textbook", Numerics::kTextbook, 2, 0.0, kTextbookEpsilon}};
}

Ray spawn(const SpawnVariant& v, const SurfaceInfo& s, Vec3 w, float tmax, double extent) {
  if (v.policy == 0) return spawn_ray(Numerics::kRobust, s.p, s.p_error, s.n_outward, w, tmax);
  if (v.policy == 1) return spawn_ray(Numerics::kRtg6, s.p, s.p_error, s.n_outward, w, tmax);
  // Fixed-epsilon variants: the unmoved point behind a t_min of their own.
  const float tmin = v.tmin_of_extent > 0 ? float(v.tmin_of_extent * extent) : v.tmin_fixed;
  return {s.p, w, tmin, tmax};
}

/// Re-hits of primitive `prim` by the spawned rays: both query kinds, rays in
/// uniform directions (`fold` folds them to the outward side) and rays towards
/// random points. `max_t`: only hits nearer than this count (non-convex shapes).
/// `real`: when given, re-hits it proves to be real crossings are counted there
/// instead (non-convex quadrics).
size_t count_rehits(const Geometry& g, uint32_t prim, const SurfaceInfo& s, const SpawnVariant& v,
                    double extent, int rays, bool fold, StressRng& rng, double max_t_factor = 0.0,
                    size_t* real = nullptr) {
  size_t rehits = 0;
  // The offset distance of the spec: how far the origin moves along the normal.
  const double offset = glm::dot(glm::abs(DVec3(s.n_outward)), DVec3(s.p_error)) + 1e-30;
  for (int i = 0; i < 2 * rays; ++i) {
    Vec3 w(rng.unit_vector());
    if (fold && glm::dot(w, s.n_outward) < 0.f) w = -w;
    float tmax = kInfinity;
    if (i >= rays) {  // SpawnRayTo a random point along w
      const DVec3 to = DVec3(s.p) + DVec3(w) * (extent * rng.log_uniform(-4, 1));
      const DVec3 d = to - DVec3(s.p);
      w = Vec3(glm::normalize(d));
      tmax = float(glm::length(d));
    }
    const Ray r = spawn(v, s, w, tmax, extent);
    // Both queries (closest hit and any hit) go through the same primitive test.
    for (int query = 0; query < 2; ++query) {
      Hit h{r.tmax};
      if (!g.intersect(prim, r, h)) continue;
      if (max_t_factor > 0 && double(h.t) >= max_t_factor * offset) continue;
      if (real &&
          quadric_rehit_is_real_crossing(g.quadrics[prim - g.quadric_begin()], s.p, r, h.t)) {
        ++*real;
        continue;
      }
      ++rehits;
    }
  }
  return rehits;
}

DVec3 signed_exp(StressRng& rng, double lo, double hi) {
  auto one = [&] { return rng.log_uniform(lo, hi) * (rng.uniform() < 0.5 ? -1.0 : 1.0); };
  return {one(), one(), one()};
}

}  // namespace

std::vector<StressRow> triangle_reintersection(int triangles, int rays, double offset,
                                               uint64_t seed, const std::string& test) {
  std::vector<StressRow> rows;
  for (const SpawnVariant& v : spawn_variants()) {
    StressRng rng(seed);
    size_t rehits = 0, hits = 0;
    for (int i = 0; i < triangles; ++i) {
      DVec3 q[3];
      for (DVec3& x : q) x = signed_exp(rng, -8, 8) + DVec3(offset);
      const Vec3 p0(q[0]), p1(q[1]), p2(q[2]);
      const DVec3 c = glm::cross(DVec3(p1 - p0), DVec3(p2 - p0));
      if (glm::dot(c, c) < 1e-20) continue;
      Geometry g;
      g.positions = {p0, p1, p2};
      g.positions.reserve(4);
      g.tri_indices = {{0, 1, 2}};
      g.tri_material = {0};
      g.tri_object = {0};
      g.numerics = v.numerics;
      // A ray from a random point to a random point of the triangle.
      double b1 = rng.uniform(), b2 = rng.uniform();
      if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
      const DVec3 target = (1 - b1 - b2) * DVec3(p0) + b1 * DVec3(p1) + b2 * DVec3(p2);
      const Vec3 o(signed_exp(rng, -8, 8) + DVec3(offset));
      const Ray r{o, Vec3(target - DVec3(o))};
      Hit h{kInfinity};
      if (!g.intersect(0, r, h)) continue;
      ++hits;
      const SurfaceInfo s = g.surface(r, h);
      Aabb box = Aabb::of_point(p0);
      box.extend(p1);
      box.extend(p2);
      box.extend(o);
      const double extent = glm::length(DVec3(box.extent()));
      rehits += count_rehits(g, 0, s, v, extent, rays, false, rng);
    }
    char detail[160];
    std::snprintf(detail, sizeof detail, "%zu hits x %d rays x 2 queries", hits, 2 * rays);
    rows.push_back({test, v.name, "-", "re-hits of the source triangle", double(rehits), 0.0,
                    v.required, detail});
  }
  return rows;
}

std::vector<StressRow> convex_reintersection(int shapes, int rays, double offset, uint64_t seed,
                                             const std::string& test) {
  std::vector<StressRow> rows;
  const char* kinds[] = {"sphere", "cylinder", "cone", "paraboloid", "hyperboloid"};
  for (const SpawnVariant& v : spawn_variants()) {
    if (v.policy == 2 && v.tmin_of_extent == 0.0 && v.numerics == Numerics::kRobust) continue;
    for (int kind = 0; kind < 5; ++kind) {
      StressRng rng(seed + uint64_t(kind));
      size_t rehits = 0, hits = 0, real = 0;
      for (int i = 0; i < shapes; ++i) {
        const double radius = rng.log_uniform(-4, 4);
        SceneBuilder b("n2");
        CameraSpec cam;  // eye at the origin: no rebase, the shapes stay where they are
        cam.eye = DVec3(0.0);
        cam.look_at = DVec3(0, 0, -1);
        b.set_camera(cam);
        const uint32_t m = b.add_material(default_material());
        const DVec3 centre = signed_exp(rng, -8, 8) + DVec3(offset);
        if (kind == 0) {
          b.add_sphere(centre, radius, m);
        } else {
          // pbrt's randomTransform: per-axis scale, rotation, translation.
          DMat4 xf = glm::translate(DMat4(1.0), centre);
          xf = glm::rotate(xf, rng.uniform(0, 2 * kPi), rng.unit_vector());
          xf = glm::scale(
              xf, DVec3(rng.log_uniform(-4, 4), rng.log_uniform(-4, 4), rng.log_uniform(-4, 4)));
          const double h = rng.log_uniform(-4, 4);
          const DVec3 base(0, -0.5 * h, 0), axis(0, h, 0);
          if (kind == 1) add_cone(b, xf, base, axis, radius, radius, false, m);
          if (kind == 2) add_cone(b, xf, base, axis, radius, 0.5 * radius, false, m);
          if (kind == 3) add_paraboloid(b, xf, base, axis, radius, false, m);
          if (kind == 4) add_hyperboloid(b, xf, base, axis, 0.5 * radius, radius, false, m);
        }
        Scene scene = b.finish();
        Geometry& g = scene.geometry;
        g.numerics = v.numerics;
        if (g.bounded_count() == 0) continue;
        std::vector<Aabb> boxes;
        std::vector<Vec3> centres;
        g.bounds(boxes, centres);
        const Aabb box = boxes[0];
        if (!box.finite()) continue;
        // Aim at a random point of the shape's box, from anywhere.
        const DVec3 aim = DVec3(box.lo) +
                          DVec3(box.extent()) * DVec3(rng.uniform(), rng.uniform(), rng.uniform());
        const Vec3 o(signed_exp(rng, -8, 8) + DVec3(offset));
        const Ray r{o, Vec3(aim - DVec3(o))};
        Hit hit{kInfinity};
        if (!g.intersect(0, r, hit)) continue;
        ++hits;
        const SurfaceInfo s = g.surface(r, hit);
        const double extent = glm::length(DVec3(box.extent()));
        // Cones and hyperboloids are not convex: later hits can be real. The
        // spec's window (t < 2 x offset) still admits real ones on a saddle
        // that a ray leaves nearly tangent, so those are proved real and set apart.
        const bool non_convex = kind == 2 || kind == 4;
        rehits += count_rehits(g, 0, s, v, extent, rays, true, rng, non_convex ? 2.0 : 0.0,
                               non_convex ? &real : nullptr);
      }
      char detail[200];
      std::snprintf(detail, sizeof detail, "%zu hits x %d rays x 2 queries", hits, 2 * rays);
      if (kind == 2 || kind == 4)
        std::snprintf(detail + std::strlen(detail), sizeof detail - std::strlen(detail),
                      "; %zu real crossings within 2 x offset set apart (binary128)", real);
      // RTG6 is specified for triangles (N1): its 256-ulp step assumes a hit
      // point accurate to a few ulps of itself, as barycentric interpolation
      // gives, not o + t d of a ray from far away (quadrics), so here it is
      // reported, not required.
      const bool required = v.required && v.policy == 0;
      rows.push_back({test, v.name, kinds[kind], "re-hits of the source surface", double(rehits),
                      0.0, required, detail});
    }
  }
  return rows;
}

void stress_n1(StressContext& ctx) {
  for (StressRow& r :
       triangle_reintersection(ctx.pick(200, 1000), ctx.pick(200, 1000), 0.0, 1, "N1"))
    ctx.add(std::move(r));
}

void stress_n2(StressContext& ctx) {
  for (StressRow& r : convex_reintersection(ctx.pick(300, 1000), ctx.pick(100, 1000), 0.0, 2, "N2"))
    ctx.add(std::move(r));
}

}  // namespace whitted
