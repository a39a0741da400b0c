#pragma once
// Pure optics: mirror reflection, Snell refraction and the dielectric Fresnel
// equations. Directions are unit vectors; `wo` points away from the surface
// (towards where the ray came from), `n` is on the side of `wo`.

#include "core/math.h"

#include <optional>

namespace whitted {

/// Mirror of wo about n (the reflected direction, leaving the surface).
inline Vec3 reflect(Vec3 wo, Vec3 n) {
  return 2.f * glm::dot(wo, n) * n - wo;
}

/// Refracted direction for relative index eta = n_incident / n_transmitted, or
/// nothing on total internal reflection (decided on sin^2 before any sqrt, so no
/// NaN at or past the critical angle; NUMERICS.md H5).
std::optional<Vec3> refract(Vec3 wo, Vec3 n, float eta);

/// Unpolarised Fresnel reflectance of a dielectric interface for the incident
/// cosine cos_i (clamped to [0, 1]) and eta = n_incident / n_transmitted.
/// Exactly 1 under total internal reflection; R + T = 1 by construction.
float fresnel_dielectric(float cos_i, float eta);

}  // namespace whitted
