#include "lab/cross_check.h"

#include "geometry/offset.h"
#include "lab/oracle.h"
#include "render/optics.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>

namespace whitted {

namespace {

RayAnswer answer(const SceneIntersector& is, const RaySet& set, const Ray& ray) {
  RayAnswer a;
  if (set.any_hit) {
    a.hit = is.occluded(ray);
    return a;
  }
  Hit h{ray.tmax};
  a.hit = is.intersect(ray, h);
  if (a.hit) {
    a.prim = h.prim;
    a.t = h.t;
  }
  return a;
}

double ulps_between(float a, float b) {
  if (a == b) return 0;
  const int32_t ia = std::bit_cast<int32_t>(a), ib = std::bit_cast<int32_t>(b);
  return std::fabs(static_cast<double>(ia) - static_cast<double>(ib));
}

/// Why two correct tracers may answer a ray differently.
std::string classify(const Scene& scene, const Ray& ray, const RayAnswer& a, const RayAnswer& b) {
  const Geometry& g = scene.geometry;
  if (a.hit && b.hit && a.prim != b.prim && std::fabs(a.t - b.t) <= 1e-5f * std::max(a.t, b.t))
    return "tie at equal t";
  const RayAnswer& h = a.hit ? a : b;
  if (!h.hit) return "other";
  const double scale = std::max(1e-30, static_cast<double>(glm::length(ray.org)) + h.t);
  if (h.t < 1e-4 * scale) return "near-origin hit (self-hit or contact)";
  if (h.prim == kNoPrimitive) return "other";
  switch (g.kind(h.prim)) {
    case PrimKind::kTriangle: {
      // Barycentrics of the hit in double: near 0 means an edge or a vertex.
      const glm::uvec3 t = g.tri_indices[h.prim];
      const DVec3 p0(g.positions[t.x]), p1(g.positions[t.y]), p2(g.positions[t.z]);
      const DVec3 p = DVec3(ray.org) + double(h.t) * DVec3(ray.dir);
      const DVec3 n = glm::cross(p1 - p0, p2 - p0);
      const double area2 = glm::dot(n, n);
      if (!(area2 > 0)) return "degenerate triangle";
      const double b0 = glm::dot(glm::cross(p2 - p1, p - p1), n) / area2;
      const double b1 = glm::dot(glm::cross(p0 - p2, p - p2), n) / area2;
      const double b2 = 1 - b0 - b1;
      return std::min({b0, b1, b2}) < 1e-4 ? "edge/vertex graze" : "other";
    }
    default: {
      Hit hit{h.t, h.prim, 0.f, 0.f};
      const Vec3 n = g.surface(ray, hit).n_outward;
      const float cos = std::fabs(glm::dot(glm::normalize(ray.dir), n));
      return cos < 1e-2f ? "near-tangent" : "other";
    }
  }
}

}  // namespace

std::vector<RaySet> check_ray_sets(const Scene& scene, const SceneIntersector& reference,
                                   const CheckOptions& options) {
  const size_t per_kind = std::max<size_t>(16, options.rays / 5);
  const double aspect = double(scene.image.width) / scene.image.height;
  const int h = std::max(1, static_cast<int>(std::sqrt(per_kind / aspect)));
  const int w = std::max(1, static_cast<int>(per_kind / h));
  std::vector<RaySet> sets;
  sets.push_back(scene_camera_rays(scene, w, h));
  RaySet shadow{"shadow", true, {}}, reflection{"reflection", false, {}},
      refraction{"refraction", false, {}};
  std::vector<Vec3> light_positions;
  for (const Light& l : scene.lights)
    if (l.type != LightType::kDirectional) light_positions.push_back(l.position);
  const SceneFrame frame = scene_frame(scene);
  if (light_positions.empty())
    light_positions.push_back(
        Vec3(frame.centre() + frame.radius() * DVec3(0.4, 1.2, 0.6) - scene.origin));
  size_t light = 0;
  for (const Ray& ray : sets[0].rays) {
    Hit hit{ray.tmax};
    if (!reference.intersect(ray, hit)) continue;
    const SurfaceInfo s = scene.geometry.surface(ray, hit);
    const Vec3 wo = -glm::normalize(ray.dir);
    const Vec3 n = glm::dot(wo, s.n_outward) >= 0.f ? s.n_outward : -s.n_outward;
    const Vec3 lp = light_positions[light++ % light_positions.size()];
    const Vec3 o_l = offset_ray_origin(s.p, s.p_error, n, lp - s.p);
    shadow.rays.push_back({o_l, glm::normalize(lp - o_l), 0.f, glm::length(lp - o_l)});
    const Vec3 r = reflect(wo, n);
    reflection.rays.push_back({offset_ray_origin(s.p, s.p_error, n, r), r, 0.f, kInfinity});
    const bool entering = glm::dot(wo, s.n_outward) >= 0.f;
    if (auto t = refract(wo, n, entering ? 1.f / 1.5f : 1.5f))
      refraction.rays.push_back({offset_ray_origin(s.p, s.p_error, n, *t), *t, 0.f, kInfinity});
  }
  sets.push_back(std::move(shadow));
  sets.push_back(std::move(reflection));
  sets.push_back(std::move(refraction));
  sets.push_back(random_rays(scene, per_kind, options.seed));
  return sets;
}

CheckResult cross_check(const Scene& scene, const std::vector<RaySet>& sets,
                        const std::string& accel, const std::string& versus,
                        const CheckOptions& options) {
  CheckResult res;
  res.accel = accel;
  res.versus = versus;
  res.identical_required = versus != EmbreeAccel::kName && accel != EmbreeAccel::kName;
  const SceneIntersector a(scene.geometry,
                           build_accelerator(accel, scene.geometry, options.accel_options));
  const SceneIntersector b(scene.geometry,
                           build_accelerator(versus, scene.geometry, options.accel_options));
  size_t total = 0;
  for (const RaySet& set : sets) total += set.rays.size();
  const bool brute = accel == ListAccel::kName || versus == ListAccel::kName;
  const double cost = double(total) * std::max(1u, scene.geometry.bounded_count());
  res.stride = brute && cost > options.list_test_budget
                   ? static_cast<size_t>(std::ceil(cost / options.list_test_budget))
                   : 1;
  std::vector<double> ulps;
  for (const RaySet& set : sets) {
    const size_t n = (set.rays.size() + res.stride - 1) / res.stride;
    std::vector<RayAnswer> ours(n), theirs(n);
    tbb::parallel_for(size_t{0}, n, [&](size_t k) {
      ours[k] = answer(a, set, set.rays[k * res.stride]);
      theirs[k] = answer(b, set, set.rays[k * res.stride]);
    });
    for (size_t k = 0; k < n; ++k) {
      const size_t i = k * res.stride;
      const RayAnswer& x = ours[k];
      const RayAnswer& y = theirs[k];
      ++res.rays;
      bool same;
      if (res.identical_required) {
        same = x.hit == y.hit && x.prim == y.prim &&
               std::bit_cast<uint32_t>(x.t) == std::bit_cast<uint32_t>(y.t);
      } else {
        same = x.hit == y.hit &&
               (x.prim == y.prim || std::fabs(x.t - y.t) <= 1e-5f * std::max(x.t, y.t));
        if (x.hit && y.hit && x.prim == y.prim && !set.any_hit)
          ulps.push_back(ulps_between(x.t, y.t));
      }
      if (same) {
        ++res.agree;
        continue;
      }
      ++res.disagree;
      ++res.disagree_by_kind[set.name];
      // Any-hit answers carry no distance: look the hit up to classify it.
      RayAnswer cx = x, cy = y;
      if (set.any_hit) {
        const RaySet closest{set.name, false, {}};
        if (cx.hit) cx = answer(a, closest, set.rays[i]);
        if (cy.hit) cy = answer(b, closest, set.rays[i]);
      }
      std::string cause = classify(scene, set.rays[i], cx, cy);
      if (!res.identical_required && res.oracle_rays < options.max_oracle_rays) {
        ++res.oracle_rays;
        const Ray& ray = set.rays[i];
        const OracleAnswer o = set.any_hit ? oracle_occluded(scene.geometry, ray)
                                           : oracle_closest(scene.geometry, ray);
        const bool a_is_embree = accel == EmbreeAccel::kName;
        const RayAnswer& in_house = a_is_embree ? y : x;
        const RayAnswer& embree = a_is_embree ? x : y;
        auto matches = [&](const RayAnswer& r) {
          if (o.verdict != OracleVerdict::kHit) return !r.hit;
          return r.hit && (set.any_hit || r.prim == o.prim);
        };
        if (o.verdict == OracleVerdict::kAmbiguous) {
          cause = "ambiguous per the oracle (" + o.why + ")";
          ++res.excused;
        } else if (matches(in_house)) {
          cause = "Embree wrong per the oracle: " + cause;
          ++res.excused;
        } else if (matches(embree)) {
          cause = "in-house wrong per the oracle: " + cause;
          ++res.in_house_wrong;
        } else {
          cause = "both differ from the oracle: " + cause;
        }
      }
      ++res.classified[cause];
      if (res.examples.size() < options.max_examples)
        res.examples.push_back({set.name, i, set.rays[i], x, y, cause});
    }
  }
  if (!ulps.empty()) {
    std::sort(ulps.begin(), ulps.end());
    res.dt_ulps_p50 = ulps[ulps.size() / 2];
    res.dt_ulps_p99 = ulps[std::min(ulps.size() - 1, static_cast<size_t>(ulps.size() * 0.99))];
    res.dt_ulps_max = ulps.back();
  }
  res.passed = res.identical_required
                   ? res.disagree == 0
                   : res.in_house_wrong == 0 &&
                         (res.rays == 0 || double(res.agree + res.excused) / double(res.rays) >=
                                               options.embree_min_agreement);
  return res;
}

}  // namespace whitted
