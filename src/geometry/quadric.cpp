#include "geometry/quadric.h"

#include "geometry/textbook.h"

#include <algorithm>

namespace whitted {

namespace {

struct LocalRay {
  DVec3 o, d;
};

LocalRay to_local(const Quadric& q, const Ray& ray) {
  DVec3 o = DVec3(q.world_to_local * glm::dvec4(DVec3(ray.org), 1.0));
  DVec3 d = DVec3(q.world_to_local * glm::dvec4(DVec3(ray.dir), 0.0));
  return {o, d};
}

bool inside_clip(const Quadric& q, DVec3 p) {
  // A relative tolerance closes the seam where a side meets its cap: a ray
  // through the rim must not be rejected by both by rounding.
  DVec3 size = q.clip_hi - q.clip_lo;
  double tol = 1e-9 * std::max({size.x, size.y, size.z, 1e-300});
  if (p.x < q.clip_lo.x - tol || p.y < q.clip_lo.y - tol || p.z < q.clip_lo.z - tol) return false;
  if (p.x > q.clip_hi.x + tol || p.y > q.clip_hi.y + tol || p.z > q.clip_hi.z + tol) return false;
  if (q.radial_limit2 >= 0 && p.x * p.x + p.z * p.z > q.radial_limit2 * (1 + 2e-9)) return false;
  return true;
}

}  // namespace

Quadric make_quadric(const std::array<double, 10>& coef, const DMat4& local_to_world, DVec3 clip_lo,
                     DVec3 clip_hi, double radial_limit2) {
  Quadric q;
  q.coef = coef;
  q.world_to_local = glm::inverse(local_to_world);
  q.normal_to_world = glm::transpose(DMat3(q.world_to_local));
  q.clip_lo = clip_lo;
  q.clip_hi = clip_hi;
  q.radial_limit2 = radial_limit2;
  return q;
}

Aabb quadric_bounds(const Quadric& q, const DMat4& local_to_world) {
  Aabb box;
  for (int i = 0; i < 8; ++i) {
    DVec3 c{i & 1 ? q.clip_hi.x : q.clip_lo.x, i & 2 ? q.clip_hi.y : q.clip_lo.y,
            i & 4 ? q.clip_hi.z : q.clip_lo.z};
    DVec3 w = DVec3(local_to_world * glm::dvec4(c, 1.0));
    // Round outwards so the float box contains the double one.
    Vec3 wf(w);
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = std::min(box.lo[a], next_float_down(wf[a]));
      box.hi[a] = std::max(box.hi[a], next_float_up(wf[a]));
    }
  }
  return box;
}

int solve_quadratic(double a, double b, double c, double degenerate_a, double roots[2]) {
  if (std::fabs(a) <= degenerate_a) {
    if (b == 0) return 0;
    roots[0] = -c / b;
    return std::isfinite(roots[0]) ? 1 : 0;
  }
  double disc = b * b - 4 * a * c;
  if (!(disc >= 0)) return 0;
  double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  double t0 = q / a;
  double t1 = q != 0 ? c / q : t0;
  if (t0 > t1) std::swap(t0, t1);
  roots[0] = t0;
  roots[1] = t1;
  return 2;
}

bool intersect_quadric(const Ray& ray, const Quadric& q, float tmin, float tmax, float& t,
                       bool textbook) {
  auto [o, d] = to_local(q, ray);
  const auto& k = q.coef;
  double a = k[0] * d.x * d.x + k[1] * d.y * d.y + k[2] * d.z * d.z + k[3] * d.x * d.y +
             k[4] * d.x * d.z + k[5] * d.y * d.z;
  double b = 2 * (k[0] * o.x * d.x + k[1] * o.y * d.y + k[2] * o.z * d.z) +
             k[3] * (o.x * d.y + o.y * d.x) + k[4] * (o.x * d.z + o.z * d.x) +
             k[5] * (o.y * d.z + o.z * d.y) + k[6] * d.x + k[7] * d.y + k[8] * d.z;
  double c = k[0] * o.x * o.x + k[1] * o.y * o.y + k[2] * o.z * o.z + k[3] * o.x * o.y +
             k[4] * o.x * o.z + k[5] * o.y * o.z + k[6] * o.x + k[7] * o.y + k[8] * o.z + k[9];
  // NUMERICS.md H4: a relative threshold on the leading coefficient; below it
  // the ray is parallel to an axis or asymptote and the equation is linear.
  double scale = (std::fabs(k[0]) + std::fabs(k[1]) + std::fabs(k[2]) + std::fabs(k[3]) +
                  std::fabs(k[4]) + std::fabs(k[5])) *
                 glm::dot(d, d);
  double roots[2];
  int n = textbook
              ? solve_quadratic_naive(a, b, c, roots)
              : solve_quadratic(a, b, c, 8 * std::numeric_limits<double>::epsilon() * scale, roots);
  for (int i = 0; i < n; ++i) {
    float ti = static_cast<float>(roots[i]);
    if (!(ti > tmin && ti < tmax)) continue;
    if (!inside_clip(q, o + roots[i] * d)) continue;
    t = ti;
    return true;
  }
  return false;
}

Vec3 quadric_normal(const Quadric& q, const Ray& ray, float t) {
  auto [o, d] = to_local(q, ray);
  DVec3 p = o + static_cast<double>(t) * d;
  const auto& k = q.coef;
  DVec3 g{2 * k[0] * p.x + k[3] * p.y + k[4] * p.z + k[6],
          2 * k[1] * p.y + k[3] * p.x + k[5] * p.z + k[7],
          2 * k[2] * p.z + k[4] * p.x + k[5] * p.y + k[8]};
  DVec3 n = q.normal_to_world * g;
  double len = glm::length(n);
  if (!(len > 0) || !std::isfinite(len)) return -glm::normalize(ray.dir);
  return Vec3(n / len);
}

}  // namespace whitted
