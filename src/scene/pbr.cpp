#include "scene/pbr.h"

#include <algorithm>
#include <cmath>

namespace whitted {

ShadingCoefficients pbr_shading(const PbrParams& p) {
  ShadingCoefficients m;
  const float metallic = std::clamp(p.metallic, 0.f, 1.f);
  const float roughness = std::clamp(p.roughness, 0.f, 1.f);
  const Color base = glm::max(p.base_color, Color(0.f));
  const float ior = p.ior > 0.f ? p.ior : 1.5f;
  // metallic = 1 is opaque whatever transmission says.
  const float transmission = std::clamp(p.transmission, 0.f, 1.f) * (1.f - metallic);
  const float f0_dielectric = ((ior - 1.f) / (ior + 1.f)) * ((ior - 1.f) / (ior + 1.f));
  const Color f0 = glm::mix(Color(f0_dielectric), base, metallic);

  m.diffuse = base * (1.f - metallic) * (1.f - transmission);
  m.ambient = glm::mix(m.diffuse, f0 * (1.f - transmission), metallic);
  m.specular = f0;
  m.specular_model = SpecularModel::kBlinn;
  const float alpha = std::max(roughness * roughness, 1e-3f);
  m.shininess = std::clamp(2.f / (alpha * alpha) - 2.f, 1.f, 1e4f);
  m.reflective = f0 * (1.f - roughness) * (1.f - roughness);
  m.ior = ior;
  if (transmission > 0.f) {
    m.transmissive = base * transmission;
    m.fresnel = true;
    m.thin_walled = !(p.thickness > 0.f);
    if (!m.thin_walled && std::isfinite(p.attenuation_distance) && p.attenuation_distance > 0.f) {
      const Color c = glm::clamp(p.attenuation_color, Color(1e-6f), Color(1.f));
      m.absorption = -glm::log(c) / p.attenuation_distance;
    }
    // With Fresnel on, the mirror share of a transmissive surface comes from F.
    if (metallic == 0.f) m.reflective = Color(0.f);
  }
  return m;
}

void apply_pbr(const PbrParams& p, Material& m) {
  const ShadingCoefficients c = pbr_shading(p);
  m.ambient = c.ambient;
  m.diffuse = c.diffuse;
  m.specular = c.specular;
  m.shininess = c.shininess;
  m.reflective = c.reflective;
  m.transmissive = c.transmissive;
  m.ior = c.ior;
  m.fresnel = c.fresnel;
  m.thin_walled = c.thin_walled;
  m.absorption = c.absorption;
  m.specular_model = c.specular_model;
}

}  // namespace whitted
