#pragma once
// glTF 2.0 (.gltf, .glb) through tinygltf (the only file that includes it):
// the default scene's node tree, triangle meshes with normals and UVs, cameras,
// KHR_lights_punctual, and metallic-roughness materials with
// KHR_materials_transmission / _ior / _volume mapped onto the Whitted model by
// classify_gltf_material (rules in ../shared/ECOSYSTEM.md 7 and docs/scene-format.md).

#include "scene/builder.h"

#include <string>

namespace whitted {

struct GltfOptions {
  /// "" (the first camera), a depth-first index, or a node or camera name.
  std::string camera;
  /// At top level cameras are taken and a default light is added when there are none.
  bool top_level = true;
};

/// The values of a glTF material that the Whitted mapping reads, with the
/// spec's defaults, so the mapping can be tested without a file.
struct GltfMaterialParams {
  std::string name;
  Color base_color{1.f};
  float metallic = 1.f;
  float roughness = 1.f;
  float transmission = 0.f;  ///< KHR_materials_transmission
  float ior = 1.5f;          ///< KHR_materials_ior
  float thickness = 0.f;     ///< KHR_materials_volume; 0 means thin-walled
  Color attenuation_color{1.f};
  float attenuation_distance = kInfinity;
};

/// The one mapping from glTF's metallic-roughness model to a Whitted material:
/// - diffuse = base (1 - metallic) (1 - transmission);
/// - F0 = mix(((ior - 1) / (ior + 1))^2, base, metallic); specular = F0 (Blinn),
///   shininess 2 / alpha^2 - 2 with alpha = roughness^2 (clamped to [1, 10^4]);
/// - mirror term: reflective = F0 (1 - roughness)^2;
/// - transmission > 0 (and metallic < 1): transmissive = base transmission (1 - metallic),
///   Fresnel on; with thickness > 0 a refracting dielectric of index `ior` absorbing
///   -ln(attenuation_color) / attenuation_distance per unit length, otherwise thin-walled
///   (straight through, tinted by base, plus Fresnel reflection).
Material classify_gltf_material(const GltfMaterialParams& p);

/// Loads a .gltf or .glb file into `builder`, transformed by `xf`. Throws
/// InputError naming the file and the JSON pointer of what is wrong.
void load_gltf(SceneBuilder& builder, const std::string& path, const DMat4& xf,
               const GltfOptions& options);

}  // namespace whitted
