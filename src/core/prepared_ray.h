#pragma once
// Per-ray data computed once and shared by every box and triangle test of a
// traversal: the reciprocal direction and its signs for the slab test, and the
// axis permutation and shear of the watertight triangle test (Woop et al. 2013
// precompute these per ray, not per triangle).

#include "core/ray.h"

namespace whitted {

struct PreparedRay {
  Ray ray;
  Vec3 inv_dir;
  bool neg[3];       ///< direction component has its sign bit set (so -0 counts as negative)
  int kx, ky, kz;    ///< kz: the dominant axis of the direction
  Vec3 org_perm;     ///< origin permuted to (kx, ky, kz)
  float sx, sy, sz;  ///< shear mapping the direction to +z

  explicit PreparedRay(const Ray& r) : ray(r) {
    inv_dir = Vec3(1.f / r.dir.x, 1.f / r.dir.y, 1.f / r.dir.z);
    for (int a = 0; a < 3; ++a) neg[a] = std::signbit(r.dir[a]);
    kz = max_dimension(abs(r.dir));
    kx = kz + 1 == 3 ? 0 : kz + 1;
    ky = kx + 1 == 3 ? 0 : kx + 1;
    org_perm = Vec3(r.org[kx], r.org[ky], r.org[kz]);
    const float dz = r.dir[kz];
    sx = -r.dir[kx] / dz;
    sy = -r.dir[ky] / dz;
    sz = 1.f / dz;
  }
};

}  // namespace whitted
