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
  /// Thin-walled transmission (glTF transmission without a volume): the ray
  /// passes straight through, no medium is entered, Fresnel still uses `ior`.
  bool thin_walled = false;
  /// Beer-Lambert absorption coefficient per unit length inside the object.
  Color absorption{0.f};
  SpecularModel specular_model = SpecularModel::kPhong;
  /// Index into Scene::textures multiplying ambient and diffuse, or -1.
  int32_t diffuse_texture = -1;

  bool is_transmissive() const { return max_component(transmissive) > 0.f; }
  bool is_reflective() const { return max_component(reflective) > 0.f; }
};

enum class LightType : uint8_t { kPoint, kDirectional, kSpot };
/// How a spot light fades between its cones: smoothstep (our JSON format), or
/// linear in the cosine and then squared (KHR_lights_punctual's reference code).
enum class SpotFalloff : uint8_t { kSmoothstep, kLinearSquared };

struct Light {
  LightType type = LightType::kPoint;
  Vec3 position{0.f};               ///< point and spot (rebased)
  Vec3 direction{0.f};              ///< unit, the way the light travels (directional, spot)
  Color radiance{1.f};              ///< colour x intensity
  Vec3 attenuation{1.f, 0.f, 0.f};  ///< constant, linear, quadratic
  float cos_inner = 1.f;            ///< spot
  float cos_outer = 1.f;
  SpotFalloff spot_falloff = SpotFalloff::kSmoothstep;
  /// Beyond this distance the light adds nothing; finite ranges use glTF's
  /// smooth window max(min(1 - (d/range)^4, 1), 0).
  float range = kInfinity;
};

}  // namespace whitted
