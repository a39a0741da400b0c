#include "geometry/textbook.h"

#include <cmath>

namespace whitted {

bool intersect_triangle_mt(const Ray& ray, Vec3 p0, Vec3 p1, Vec3 p2, float tmin, float tmax,
                           TriangleHit& out, float eps) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const Vec3 pv = glm::cross(ray.dir, e2);
  const float det = glm::dot(e1, pv);
  if (det == 0.f || !std::isfinite(det)) return false;
  const float inv_det = 1.f / det;
  const Vec3 tv = ray.org - p0;
  const float u = glm::dot(tv, pv) * inv_det;
  if (u < -eps || u > 1.f + eps) return false;
  const Vec3 qv = glm::cross(tv, e1);
  const float v = glm::dot(ray.dir, qv) * inv_det;
  if (v < -eps || u + v > 1.f + eps) return false;
  const float t = glm::dot(e2, qv) * inv_det;
  if (!(t > tmin && t < tmax)) return false;
  out = {t, 1.f - u - v, u, v};
  return true;
}

bool intersect_sphere_naive(const Ray& ray, Vec3 centre, float radius, float tmin, float tmax,
                            float& t) {
  const Vec3 f = ray.org - centre;
  const float a = glm::dot(ray.dir, ray.dir);
  const float b = glm::dot(f, ray.dir);
  const float c = glm::dot(f, f) - radius * radius;
  const float disc = b * b - a * c;
  if (!(disc >= 0.f)) return false;
  const float s = std::sqrt(disc);
  const float t0 = (-b - s) / a, t1 = (-b + s) / a;
  if (t0 > tmin && t0 < tmax) {
    t = t0;
    return true;
  }
  if (t1 > tmin && t1 < tmax) {
    t = t1;
    return true;
  }
  return false;
}

int solve_quadratic_naive(double a, double b, double c, double roots[2]) {
  const double disc = b * b - 4 * a * c;
  if (!(disc >= 0)) return 0;
  const double s = std::sqrt(disc);
  roots[0] = (-b - s) / (2 * a);
  roots[1] = (-b + s) / (2 * a);
  if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
  return 2;
}

}  // namespace whitted
