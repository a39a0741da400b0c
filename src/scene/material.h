#pragma once
// The Whitted material (DESIGN.md 4.3) and the lights.

#include "core/math.h"

#include <optional>
#include <string>

namespace whitted {

enum class SpecularModel : uint8_t { kPhong, kBlinn };

/// glTF's alphaMode (MTL's d and map_d map to kMask): opaque; a cut-out where
/// coverage < alpha_cutoff, for every ray; or coverage, the surface shading a
/// share alpha and the ray going straight on with the rest (docs/scene-format.md).
enum class AlphaMode : uint8_t { kOpaque, kMask, kBlend };

/// The values of a glTF material that the Whitted mapping reads (scene/pbr.h),
/// with the spec's defaults.
struct PbrParams {
  Color base_color{1.f};
  float metallic = 1.f;
  float roughness = 1.f;
  float transmission = 0.f;  ///< KHR_materials_transmission
  float ior = 1.5f;          ///< KHR_materials_ior
  float thickness = 0.f;     ///< KHR_materials_volume; 0 means thin-walled
  Color attenuation_color{1.f};
  float attenuation_distance = kInfinity;
  int32_t metallic_roughness_texture = -1;  ///< G: roughness, B: metallic (linear)
  int32_t transmission_texture = -1;        ///< R: transmission (linear)
};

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
  /// Nested dielectrics (Schmidt & Budge 2002): where media overlap, the one of
  /// higher priority is the medium; a surface of lower priority inside it is no
  /// interface. Equal priorities: the medium entered last.
  int32_t priority = 0;
  SpecularModel specular_model = SpecularModel::kPhong;
  /// Index into Scene::textures multiplying ambient and diffuse, or -1.
  int32_t diffuse_texture = -1;

  /// Light the surface gives off whatever lights it (glTF emissive x strength, MTL Ke),
  /// times emission_texture where there is one.
  Color emission{0.f};
  int32_t emission_texture = -1;
  /// Tangent-space normal map (OpenGL convention, glTF's), scaled in x and y.
  int32_t normal_texture = -1;
  float normal_scale = 1.f;

  AlphaMode alpha_mode = AlphaMode::kOpaque;
  float alpha = 1.f;  ///< coverage factor (glTF baseColorFactor[3], MTL d)
  float alpha_cutoff = 0.5f;
  /// Coverage also from the diffuse texture's alpha channel (glTF), or from this
  /// texture's first channel (MTL map_d).
  bool alpha_from_diffuse_texture = false;
  int32_t alpha_texture = -1;
  /// false: camera rays see only the front face (counter-clockwise), as glTF viewers cull.
  bool double_sided = true;

  /// glTF materials keep their metallic-roughness values: where a texture or
  /// vertex colour varies them across a surface, the integrator maps the values
  /// at each hit (scene/pbr.h) instead of using the fields above.
  std::optional<PbrParams> pbr;

  bool is_transmissive() const { return max_component(transmissive) > 0.f; }
  /// A refracting solid: its inside is a medium the ray enters (thin walls are not).
  bool is_medium() const { return is_transmissive() && !thin_walled; }
  bool is_emissive() const { return max_component(emission) > 0.f; }
  bool has_cutout() const { return alpha_mode != AlphaMode::kOpaque; }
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
