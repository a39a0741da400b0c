#pragma once
// The measuring cores that N13 (far origin) re-runs at O = 1e5 ... 1e7, shared
// between the files of their own tests.

#include "geometry/quadric.h"
#include "stress/stress_util.h"

#include <string>
#include <vector>

namespace whitted {

/// N1: random triangles (coordinates 10^U(-8,8) + offset), `rays` spawned rays
/// per hit per query kind; one row per spawn variant.
std::vector<StressRow> triangle_reintersection(int triangles, int rays, double offset,
                                               uint64_t seed, const std::string& test);
/// N2: spheres, cylinders, cones, paraboloids and hyperboloids, randomly transformed.
std::vector<StressRow> convex_reintersection(int shapes, int rays, double offset, uint64_t seed,
                                             const std::string& test);
/// N3: acne pixels of the sphere-on-ground image at each placement.
std::vector<StressRow> acne_image(int size, const std::vector<Placement>& placements,
                                  const std::string& image_dir, const std::string& test);

/// Whether the hit at t_hit on quadric q of a ray spawned from surface point
/// `source` is a real second crossing rather than self-intersection, decided in
/// binary128 on the float ray: the origin lies strictly on the side the ray
/// leaves towards (the gradient at `source`), and the exact line
/// meets the clipped surface no later than t_hit (1 + 1e-6). Saddle surfaces
/// (hyperboloids) curve back across a ray that leaves them nearly tangent.
bool quadric_rehit_is_real_crossing(const Quadric& q, Vec3 source, const Ray& spawned, float t_hit);

}  // namespace whitted
