#pragma once
// glTF 2.0 (.gltf, .glb) through tinygltf (the only file that includes it):
// the default scene's node tree, triangle meshes with normals and UVs, cameras,
// KHR_lights_punctual, and metallic-roughness materials with
// KHR_materials_transmission / _ior / _volume mapped onto the Whitted model by
// classify_gltf_material (rules in ../shared/ECOSYSTEM.md 7 and docs/scene-format.md).

#include "scene/builder.h"
#include "scene/pbr.h"

#include <string>

namespace whitted {

struct GltfOptions {
  /// "" (the first camera), a depth-first index, or a node or camera name.
  std::string camera;
  /// At top level cameras are taken and a default light is added when there are none.
  bool top_level = true;
  /// At top level, a file without lights gets SceneBuilder::use_default_lights.
  bool default_lights = true;
};

/// A glTF material's values with its name, so the mapping can be tested
/// without a file.
struct GltfMaterialParams : PbrParams {
  std::string name;
};

/// The default material with the metallic-roughness mapping of scene/pbr.h applied.
Material classify_gltf_material(const GltfMaterialParams& p);

/// Loads a .gltf or .glb file into `builder`, transformed by `xf`. Throws
/// InputError naming the file and the JSON pointer of what is wrong.
void load_gltf(SceneBuilder& builder, const std::string& path, const DMat4& xf,
               const GltfOptions& options);

}  // namespace whitted
