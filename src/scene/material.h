#pragma once
// The Whitted material (DESIGN.md 4.3) and the lights.

#include "core/math.h"

#include <string>

namespace whitted {

enum class SpecularModel : uint8_t { kPhong, kBlinn };

struct Material {
  std::string name;
  Color ambient{0.8f};  ///< ka; the loader defaults it to the diffuse colour
  Color diffuse{0.8f};
  Color specular{0.f};
  float shininess = 32.f;
  Color reflective{0.f};
  Color transmissive{0.f};
  float ior = 1.5f;
  bool fresnel = false;
  SpecularModel specular_model = SpecularModel::kPhong;

  bool is_transmissive() const { return max_component(transmissive) > 0.f; }
  bool is_reflective() const { return max_component(reflective) > 0.f; }
};

enum class LightType : uint8_t { kPoint, kDirectional, kSpot };

struct Light {
  LightType type = LightType::kPoint;
  Vec3 position{0.f};               ///< point and spot (rebased)
  Vec3 direction{0.f};              ///< unit, the way the light travels (directional, spot)
  Color radiance{1.f};              ///< colour x intensity
  Vec3 attenuation{1.f, 0.f, 0.f};  ///< constant, linear, quadratic
  float cos_inner = 1.f;            ///< spot
  float cos_outer = 1.f;
};

}  // namespace whitted
