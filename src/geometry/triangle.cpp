#include "geometry/triangle.h"

#include <algorithm>
#include <cmath>

namespace whitted {

namespace {

/// The 2D edge function a.x b.y - a.y b.x. Products of two floats are exact in
/// double, so the one rounding of the difference keeps the exact sign and the
/// value for a shared edge is the exact negation of its neighbour's: this is
/// what makes the test watertight (the double fallback of Woop et al. always on).
double edge_function(Vec3 a, Vec3 b) {
  return static_cast<double>(a.x) * b.y - static_cast<double>(a.y) * b.x;
}

/// The ray's distance to the triangle's plane in double (transform, edge
/// functions and t from the same float inputs), when it is certainly positive:
/// pbrt-v4's error bound on t, evaluated for double rounding.
[[gnu::cold, gnu::noinline]] bool t_in_double(const PreparedRay& pr, Vec3 p0, Vec3 p1, Vec3 p2,
                                              double& t_out) {
  const Ray& r = pr.ray;
  const int kx = pr.kx, ky = pr.ky, kz = pr.kz;
  const double sz = 1.0 / double(r.dir[kz]);
  const double sx = -double(r.dir[kx]) * sz, sy = -double(r.dir[ky]) * sz;
  DVec3 q[3];
  const Vec3 p[3] = {p0, p1, p2};
  for (int i = 0; i < 3; ++i) {
    const double z = double(p[i][kz]) - double(r.org[kz]);
    q[i] = {double(p[i][kx]) - double(r.org[kx]) + sx * z,
            double(p[i][ky]) - double(r.org[ky]) + sy * z, z * sz};
  }
  const double e0 = q[1].x * q[2].y - q[1].y * q[2].x;
  const double e1 = q[2].x * q[0].y - q[2].y * q[0].x;
  const double e2 = q[0].x * q[1].y - q[0].y * q[1].x;
  const double det = e0 + e1 + e2;
  if (det == 0.0 || !std::isfinite(det)) return false;
  const double t = (e0 * q[0].z + e1 * q[1].z + e2 * q[2].z) / det;
  double max_x = 0, max_y = 0, max_z = 0;
  for (const DVec3& v : q) {
    max_x = std::max(max_x, std::abs(v.x));
    max_y = std::max(max_y, std::abs(v.y));
    max_z = std::max(max_z, std::abs(v.z));
  }
  const double max_e = std::max({std::abs(e0), std::abs(e1), std::abs(e2)});
  constexpr double u = 0x1p-53;  // double rounding unit; gamma(n) = n u / (1 - n u)
  auto g = [&](int n) { return n * u / (1 - n * u); };
  const double dz = g(3) * max_z;
  const double dx = g(5) * (max_x + std::abs(sx) * max_z),
               dy = g(5) * (max_y + std::abs(sy) * max_z);
  const double de = 2 * (g(2) * max_x * max_y + dy * max_x + dx * max_y);
  const double dt = 3 * (g(3) * max_e * max_z + de * max_z + dz * max_e) / std::abs(det);
  t_out = t;
  // A hit within a few float ulps of the origin's coordinates cannot be told
  // from the surface the ray leaves (the float origin itself is only that
  // precise): still rejected, as the float bound did, so no self-hits return.
  const double origin_ulps = 8 * 0x1p-24 * double(max_component(abs(r.org)));
  return t > dt && t * double(glm::length(r.dir)) > origin_ulps;
}

}  // namespace

bool intersect_triangle(const PreparedRay& pr, Vec3 p0, Vec3 p1, Vec3 p2, float tmax,
                        TriangleHit& out) {
  // Translate to the ray origin and permute so the dominant axis of d is z
  // (both precomputed per ray), then shear so d = +z.
  const float sx = pr.sx, sy = pr.sy, sz = pr.sz;
  if (!std::isfinite(sz)) return false;  // zero or NaN direction
  const Vec3& o = pr.org_perm;
  Vec3 p0t(p0[pr.kx] - o.x, p0[pr.ky] - o.y, p0[pr.kz] - o.z);
  Vec3 p1t(p1[pr.kx] - o.x, p1[pr.ky] - o.y, p1[pr.kz] - o.z);
  Vec3 p2t(p2[pr.kx] - o.x, p2[pr.ky] - o.y, p2[pr.kz] - o.z);
  p0t.x += sx * p0t.z;
  p0t.y += sy * p0t.z;
  p1t.x += sx * p1t.z;
  p1t.y += sy * p1t.z;
  p2t.x += sx * p2t.z;
  p2t.y += sy * p2t.z;

  double e0 = edge_function(p1t, p2t);
  double e1 = edge_function(p2t, p0t);
  double e2 = edge_function(p0t, p1t);
  if ((e0 < 0 || e1 < 0 || e2 < 0) && (e0 > 0 || e1 > 0 || e2 > 0)) return false;
  double det = e0 + e1 + e2;
  if (det == 0 || !std::isfinite(det)) return false;

  p0t.z *= sz;
  p1t.z *= sz;
  p2t.z *= sz;
  double t_scaled = e0 * p0t.z + e1 * p1t.z + e2 * p2t.z;
  if (det < 0 && (t_scaled >= 0 || t_scaled < tmax * det)) return false;
  if (det > 0 && (t_scaled <= 0 || t_scaled > tmax * det)) return false;

  double inv_det = 1.0 / det;
  float t = static_cast<float>(t_scaled * inv_det);
  if (!(t < tmax)) return false;

  // Reject hits that might lie behind the origin. t is a convex combination of
  // the vertices' sheared z (the barycentrics are non-negative), so when every z
  // exceeds its own rounding error t is certainly positive. Otherwise apply
  // pbrt-v4's bound on the error of t, with the shear's actual |s| in place of
  // its bound 1 (the same derivation, tighter for near-axis rays).
  const float max_zt = max_component(abs(Vec3(p0t.z, p1t.z, p2t.z)));
  const float delta_z = gamma(3) * max_zt;
  if (!(std::fmin(p0t.z, std::fmin(p1t.z, p2t.z)) > delta_z)) {
    const float max_xt = max_component(abs(Vec3(p0t.x, p1t.x, p2t.x)));
    const float max_yt = max_component(abs(Vec3(p0t.y, p1t.y, p2t.y)));
    const float delta_x = gamma(5) * (max_xt + std::fabs(sx) * max_zt);
    const float delta_y = gamma(5) * (max_yt + std::fabs(sy) * max_zt);
    const float delta_e = 2 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    const float max_e =
        static_cast<float>(std::fmax(std::fabs(e0), std::fmax(std::fabs(e1), std::fabs(e2))));
    const float delta_t = 3 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) *
                          static_cast<float>(std::fabs(inv_det));
    // The float bound grows with the triangle's size, so near the origin it also
    // drops real hits (a shadow ray leaving a surface 5 mm above a 2 km ground
    // quad), and there the float t itself is off by up to that much. In doubt,
    // t is recomputed in double from the same float inputs, where the same bound
    // is ~1e-9 of the float one; the edge decision stays the float one above
    // (watertightness depends on it).
    if (t <= delta_t) {
      double td = 0.0;
      if (!t_in_double(pr, p0, p1, p2, td)) return false;
      t = static_cast<float>(td);
      if (!(t > 0.f) || !(t < tmax)) return false;
    }
  }

  out.t = t;
  out.b0 = static_cast<float>(e0 * inv_det);
  out.b1 = static_cast<float>(e1 * inv_det);
  out.b2 = static_cast<float>(e2 * inv_det);
  return true;
}

}  // namespace whitted
