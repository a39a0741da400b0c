#include "geometry/sphere.h"

namespace whitted {

bool intersect_sphere(const Ray& ray, Vec3 centre, float radius, float tmin, float tmax, float& t) {
  Vec3 f = ray.org - centre;
  float a = glm::dot(ray.dir, ray.dir);
  float b_half = -glm::dot(f, ray.dir);  // -b/2 of a t^2 + b t + c
  float c = glm::dot(f, f) - radius * radius;
  Vec3 v = f + (b_half / a) * ray.dir;  // f minus its projection on d
  float disc = radius * radius - glm::dot(v, v);
  if (!(disc >= 0.f)) return false;  // also rejects NaN
  float q = b_half + std::copysign(std::sqrt(a * disc), b_half);
  float t0 = c / q, t1 = q / a;
  if (q == 0.f) t0 = t1 = 0.f;  // origin at the centre of a zero sphere
  if (t0 > t1) std::swap(t0, t1);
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

SpherePoint sphere_point(const Ray& ray, float t, Vec3 centre, float radius) {
  Vec3 local = ray.at(t) - centre;
  float len = glm::length(local);
  if (len > 0.f) local *= radius / len;
  Vec3 p = centre + local;
  return {p, gamma(5) * abs(local) + gamma(3) * abs(p)};
}

}  // namespace whitted
