#include "lab/oracle.h"

#include "geometry/plane.h"

#include <algorithm>
#include <cmath>

namespace whitted {

namespace {

// Float rounding unit, and how many of them the float tests may lose: a few
// operations deep, each with inputs that are themselves rounded (generous, so
// that AMBIGUOUS covers every case where the float answer could flip).
constexpr double kEpsF = 0x1p-24;
constexpr double kBand = 8.0 * kEpsF;

OracleAnswer ambiguous(double t, const char* why, uint32_t prim) {
  return {OracleVerdict::kAmbiguous, prim, t, why};
}

/// Places t against the ray's interval, given the float path's error on t.
OracleAnswer place(double t, double t_error, const Ray& ray, uint32_t prim) {
  const double lo = ray.tmin, hi = ray.tmax;
  if (std::abs(t - lo) <= t_error) return ambiguous(t, "tmin", prim);
  if (std::isfinite(hi) && std::abs(t - hi) <= t_error) return ambiguous(t, "tmax", prim);
  if (t > lo && t < hi) return {OracleVerdict::kHit, prim, t, ""};
  return {};
}

// Woop-Benthin-Wald in double: shear to the ray's frame, three edge functions.
OracleAnswer triangle(const Geometry& g, uint32_t prim, const Ray& ray) {
  const glm::uvec3 idx = g.tri_indices[prim];
  const DVec3 o(ray.org), d(ray.dir);
  const DVec3 dabs = glm::abs(d);
  const int kz = dabs.x > dabs.y ? (dabs.x > dabs.z ? 0 : 2) : (dabs.y > dabs.z ? 1 : 2);
  const int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  if (d[kz] == 0.0) return {};
  const double sx = d[kx] / d[kz], sy = d[ky] / d[kz], sz = 1.0 / d[kz];
  DVec3 p[3], mag[3];
  for (int i = 0; i < 3; ++i) {
    const DVec3 a = DVec3(g.positions[idx[i]]) - o;
    p[i] = {a[kx] - sx * a[kz], a[ky] - sy * a[kz], sz * a[kz]};
    mag[i] = {std::abs(a[kx]) + std::abs(sx * a[kz]), std::abs(a[ky]) + std::abs(sy * a[kz]),
              std::abs(sz * a[kz])};
  }
  const double e[3] = {p[2].x * p[1].y - p[2].y * p[1].x, p[0].x * p[2].y - p[0].y * p[2].x,
                       p[1].x * p[0].y - p[1].y * p[0].x};
  const double err[3] = {kBand * (mag[2].x * mag[1].y + mag[2].y * mag[1].x),
                         kBand * (mag[0].x * mag[2].y + mag[0].y * mag[2].x),
                         kBand * (mag[1].x * mag[0].y + mag[1].y * mag[0].x)};
  bool pos = false, neg = false, near = false;
  for (int i = 0; i < 3; ++i) {
    if (e[i] > err[i])
      pos = true;
    else if (e[i] < -err[i])
      neg = true;
    else
      near = true;
  }
  if (pos && neg) return {};  // definitely outside an edge
  const double det = e[0] + e[1] + e[2];
  if (det == 0.0) return near ? ambiguous(0.0, "edge", prim) : OracleAnswer{};
  const double t = (e[0] * p[0].z + e[1] * p[1].z + e[2] * p[2].z) / det;
  const double t_error =
      kBand * (std::abs(t) + (mag[0].z + mag[1].z + mag[2].z) + glm::length(o) / glm::length(d));
  // Near an edge, a hit inside the interval may or may not be found in float;
  // outside the interval it is a miss either way.
  OracleAnswer a = place(t, t_error, ray, prim);
  if (near && a.verdict != OracleVerdict::kMiss) return ambiguous(t, "edge", prim);
  return a;
}

// The RTG ch. 7 sphere in double: the discriminant from the perpendicular offset.
OracleAnswer sphere(const Geometry& g, uint32_t prim, const Ray& ray) {
  const size_t s = prim - g.sphere_begin();
  const DVec3 c(g.sphere_centre[s]), o(ray.org), d(ray.dir);
  const double r = g.sphere_radius[s];
  const DVec3 f = o - c;
  const double a = glm::dot(d, d);
  const double b_half = -glm::dot(f, d);
  const DVec3 v = f + (b_half / a) * d;
  const double disc = r * r - glm::dot(v, v);
  const double scale = glm::length(f) + std::abs(b_half / a) * std::sqrt(a);
  const double disc_error = kBand * (r * r + glm::length(v) * scale + scale * scale * kEpsF);
  if (disc < -disc_error) return {};
  const double root = std::sqrt(std::max(0.0, a * disc));
  const double q = b_half + std::copysign(root, b_half);
  double t0 = q != 0.0 ? (glm::dot(f, f) - r * r) / q : 0.0, t1 = q / a;
  if (t0 > t1) std::swap(t0, t1);
  const double t_error = kBand * (scale + r + glm::length(o)) / std::sqrt(a);
  OracleAnswer first = place(t0, t_error, ray, prim);
  if (first.verdict == OracleVerdict::kMiss) first = place(t1, t_error, ray, prim);
  if (disc <= disc_error && first.verdict != OracleVerdict::kMiss)
    return ambiguous(first.t, "silhouette", prim);
  return first;
}

// Quadrics and planes are already solved in double by the render path; the
// oracle takes that answer and flags grazing hits, where it is fragile.
OracleAnswer solved_in_double(const Geometry& g, uint32_t prim, const Ray& ray) {
  // A slightly wider interval, so that hits just outside it are seen and placed.
  Ray wide = ray;
  wide.tmin = std::max(0.f, ray.tmin * 0.5f);
  wide.tmax = ray.tmax * (1.f + 1e-5f);
  Hit hit{wide.tmax};
  bool found = false;
  switch (g.kind(prim)) {
    case PrimKind::kQuadric:
      found = g.intersect(prim, wide, hit);
      break;
    case PrimKind::kPlane: {
      const size_t i = prim - g.plane_begin();
      found =
          intersect_plane(wide, g.plane_point[i], g.plane_normal[i], wide.tmin, wide.tmax, hit.t);
      break;
    }
    default: {
      const size_t i = prim - g.open_quadric_begin();
      found = intersect_quadric(wide, g.open_quadrics[i], wide.tmin, wide.tmax, hit.t);
    }
  }
  if (!found) return {};
  hit.prim = prim;
  const SurfaceInfo si = g.surface(ray, hit);
  const double cos = std::abs(glm::dot(glm::normalize(DVec3(ray.dir)), DVec3(si.n_outward)));
  const double t_error =
      kBand * (hit.t + glm::length(DVec3(ray.org)) / glm::length(DVec3(ray.dir)));
  OracleAnswer a = place(hit.t, t_error, ray, prim);
  if (a.verdict == OracleVerdict::kHit && cos < 1e-3) return ambiguous(hit.t, "grazing", prim);
  return a;
}

}  // namespace

const char* verdict_word(OracleVerdict v) {
  switch (v) {
    case OracleVerdict::kMiss:
      return "MISS";
    case OracleVerdict::kHit:
      return "HIT";
    case OracleVerdict::kAmbiguous:
      return "AMBIGUOUS";
  }
  return "?";
}

OracleAnswer oracle_primitive(const Geometry& g, uint32_t prim, const Ray& ray) {
  if (!is_finite(ray.org) || !is_finite(ray.dir) || ray.dir == Vec3(0.f)) return {};
  switch (g.kind(prim)) {
    case PrimKind::kTriangle:
      return triangle(g, prim, ray);
    case PrimKind::kSphere:
      return sphere(g, prim, ray);
    default:
      return solved_in_double(g, prim, ray);
  }
}

OracleAnswer oracle_closest(const Geometry& g, const Ray& ray) {
  OracleAnswer best;
  double best_t = INFINITY, ambiguous_t = INFINITY;
  std::string ambiguous_why;
  uint32_t ambiguous_prim = kNoPrimitive;
  double second_t = INFINITY;
  for (uint32_t p = 0; p < g.primitive_count(); ++p) {
    const OracleAnswer a = oracle_primitive(g, p, ray);
    if (a.verdict == OracleVerdict::kHit) {
      if (a.t < best_t) {
        second_t = best_t;
        best_t = a.t;
        best = a;
      } else {
        second_t = std::min(second_t, a.t);
      }
    } else if (a.verdict == OracleVerdict::kAmbiguous && a.t < ambiguous_t) {
      ambiguous_t = a.t;
      ambiguous_why = a.why;
      ambiguous_prim = a.prim;
    }
  }
  // A fragile hit that may come first, or two hits within rounding of each other.
  const double tie = 8.0 * kEpsF * (best_t + glm::length(DVec3(ray.org)));
  if (ambiguous_t <= best_t + tie)
    return ambiguous(ambiguous_t, ambiguous_why.c_str(), ambiguous_prim);
  if (best.verdict == OracleVerdict::kHit && second_t - best_t <= tie)
    return ambiguous(best_t, "tie", best.prim);
  return best;
}

OracleAnswer oracle_occluded(const Geometry& g, const Ray& ray) {
  OracleAnswer any;
  for (uint32_t p = 0; p < g.primitive_count(); ++p) {
    const OracleAnswer a = oracle_primitive(g, p, ray);
    if (a.verdict == OracleVerdict::kHit) return a;
    if (a.verdict == OracleVerdict::kAmbiguous) any = a;
  }
  return any;
}

}  // namespace whitted
