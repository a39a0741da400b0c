#include "render/optics.h"

#include <algorithm>

namespace whitted {

std::optional<Vec3> refract(Vec3 wo, Vec3 n, float eta) {
  float cos_i = std::clamp(glm::dot(wo, n), -1.f, 1.f);
  float sin2_i = std::max(0.f, 1.f - cos_i * cos_i);
  float sin2_t = eta * eta * sin2_i;
  if (sin2_t >= 1.f) return std::nullopt;
  float cos_t = std::sqrt(1.f - sin2_t);
  Vec3 t = -eta * wo + (eta * cos_i - cos_t) * n;
  return glm::normalize(t);
}

float fresnel_dielectric(float cos_i, float eta) {
  cos_i = std::clamp(cos_i, 0.f, 1.f);
  float sin2_i = 1.f - cos_i * cos_i;
  float sin2_t = eta * eta * sin2_i;
  if (sin2_t >= 1.f) return 1.f;
  float cos_t = std::sqrt(1.f - sin2_t);
  // Ratios in terms of eta = n1/n2: r_s = (eta cos_i - cos_t)/(eta cos_i + cos_t), etc.
  float rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  float rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

}  // namespace whitted
