#pragma once
// glTF's metallic-roughness model mapped onto the Whitted material. The loader
// maps a material's factors once; where textures or vertex colours vary them
// across a surface, the integrator maps the values found at each hit with the
// same function, so both paths agree by construction.

#include "scene/material.h"

#include <string>

namespace whitted {

/// The Whitted coefficients of a surface point: a material's, or what its
/// textures and vertex colours make of it at one hit.
struct ShadingCoefficients {
  Color ambient{0.f}, diffuse{0.f}, specular{0.f};
  float shininess = 32.f;
  Color reflective{0.f}, transmissive{0.f};
  float ior = 1.5f;
  bool fresnel = false, thin_walled = false;
  Color absorption{0.f};
  SpecularModel specular_model = SpecularModel::kPhong;

  static ShadingCoefficients of(const Material& m) {
    return {m.ambient, m.diffuse, m.specular,    m.shininess,  m.reflective,    m.transmissive,
            m.ior,     m.fresnel, m.thin_walled, m.absorption, m.specular_model};
  }
  bool is_transmissive() const { return max_component(transmissive) > 0.f; }
};

/// The one mapping from glTF's metallic-roughness model to a Whitted material:
/// - diffuse = base (1 - metallic) (1 - transmission);
/// - ambient = mix(diffuse, F0, metallic): ambient stands for light from every
///   direction, which a metal returns tinted by F0 rather than not at all;
/// - F0 = mix(((ior - 1) / (ior + 1))^2, base, metallic); specular = F0 (Blinn),
///   shininess 2 / alpha^2 - 2 with alpha = roughness^2 (clamped to [1, 10^4]);
/// - mirror term: reflective = F0 (1 - roughness)^2;
/// - transmission > 0 (and metallic < 1): transmissive = base transmission (1 - metallic),
///   Fresnel on; with thickness > 0 a refracting dielectric of index `ior` absorbing
///   -ln(attenuation_color) / attenuation_distance per unit length, otherwise thin-walled
///   (straight through, tinted by base, plus Fresnel reflection).
ShadingCoefficients pbr_shading(const PbrParams& p);

/// Writes pbr_shading(p) into `m`: name, textures and alpha stay as they are.
void apply_pbr(const PbrParams& p, Material& m);

}  // namespace whitted
