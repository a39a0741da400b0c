#include "geometry/sphere.h"

#include <initializer_list>

namespace whitted {

bool intersect_sphere(const Ray& ray, Vec3 centre, float radius, float tmin, float tmax, float& t) {
  // In double on the float inputs: it keeps t within an ulp or two of the exact
  // root for the hit/miss decision and the distance (NUMERICS.md N6 asks for 4
  // ulp; the same algebra in float reaches 6-8 ulp at D = 10). In double the
  // Hearn & Baker discriminant needs no factored form: r^2 - |v|^2 loses at
  // most the 29 bits double has over float.
  const DVec3 d(ray.dir);
  const DVec3 f = DVec3(ray.org) - DVec3(centre);
  const double r2 = double(radius) * double(radius);
  const double inv_a = 1.0 / glm::dot(d, d);
  const double b_half = -glm::dot(f, d);     // -b/2 of a t^2 + b t + c
  const DVec3 v = f + (b_half * inv_a) * d;  // f minus its projection on d
  const double disc = r2 - glm::dot(v, v);
  if (!(disc >= 0.0)) return false;  // also rejects NaN
  const double q = b_half + std::copysign(std::sqrt(disc / inv_a), b_half);
  double t0 = (glm::dot(f, f) - r2) / q, t1 = q * inv_a;
  if (q == 0.0) t0 = t1 = 0.0;  // origin at the centre of a zero sphere
  if (t0 > t1) std::swap(t0, t1);
  for (double root : {t0, t1}) {
    const float tf = static_cast<float>(root);
    if (tf > tmin && tf < tmax) {
      t = tf;
      return true;
    }
  }
  return false;
}

SpherePoint sphere_point(const Ray& ray, float t, Vec3 centre, float radius) {
  // Relative to the centre in double: with the centre's coordinates far larger
  // than r, the float difference p - c keeps none of the direction, and a
  // normal from it would offset spawned rays the wrong way (NUMERICS.md N2).
  DVec3 local = DVec3(ray.org) + double(t) * DVec3(ray.dir) - DVec3(centre);
  const double len = glm::length(local);
  if (len > 0.0) local *= double(radius) / len;
  const Vec3 p(DVec3(centre) + local);
  const Vec3 normal =
      len > 0.0 && radius > 0.f ? Vec3(local / double(radius)) : -glm::normalize(ray.dir);
  return {p, gamma(5) * abs(Vec3(local)) + gamma(3) * abs(p), normal};
}

}  // namespace whitted
