#include "render/optics.h"

#include <algorithm>

namespace whitted {

namespace {

/// cos^2 of the transmitted angle, 1 - eta^2 (1 - cos_i^2), written so that
/// eta = 1 gives cos_i^2 exactly: the textbook order rounds 1 - cos_i^2 to 1 at
/// grazing incidence and turns an index-matched interface into a mirror
/// (NUMERICS.md N8). <= 0 means total internal reflection.
double cos2_transmitted(double cos_i, double eta) {
  return (1.0 - eta * eta) + eta * eta * (cos_i * cos_i);
}

}  // namespace

std::optional<Vec3> refract(Vec3 wo, Vec3 n, float eta) {
  // In double, on renormalised inputs: the float-normalised wo and n are ~1e-7
  // off unit length, and eta (up to 2.4 for diamond) multiplies that into the
  // Snell residual.
  const DVec3 w = glm::normalize(DVec3(wo)), nn = glm::normalize(DVec3(n));
  const double e = eta;
  const double cos_i = std::clamp(glm::dot(w, nn), -1.0, 1.0);
  const double cos2_t = cos2_transmitted(cos_i, e);
  if (!(cos2_t > 0.0)) return std::nullopt;
  const double cos_t = std::sqrt(cos2_t);
  const DVec3 t = -e * w + (e * cos_i - cos_t) * nn;
  return Vec3(glm::normalize(t));
}

float fresnel_dielectric(float cos_i_in, float eta) {
  const double cos_i = std::clamp(double(cos_i_in), 0.0, 1.0), e = eta;
  const double cos2_t = cos2_transmitted(cos_i, e);
  if (!(cos2_t > 0.0)) return 1.f;
  const double cos_t = std::sqrt(cos2_t);
  // Ratios in terms of eta = n1/n2: r_s = (eta cos_i - cos_t)/(eta cos_i + cos_t), etc.
  const double rs = (e * cos_i - cos_t) / (e * cos_i + cos_t);
  const double rp = (cos_i - e * cos_t) / (cos_i + e * cos_t);
  const double r = 0.5 * (rs * rs + rp * rp);
  return std::isfinite(r) ? static_cast<float>(r) : 1.f;
}

}  // namespace whitted
