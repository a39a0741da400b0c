#pragma once
// Wavefront OBJ/MTL meshes through tinyobjloader (the only file that includes it).

#include "scene/builder.h"

#include <optional>
#include <string>

namespace whitted {

/// Adds the triangles of an OBJ file, transformed by `xf`. With `material` set,
/// every face uses it; otherwise the MTL materials (or the default grey).
void load_obj_mesh(SceneBuilder& builder, const std::string& path, const DMat4& xf,
                   std::optional<uint32_t> material);

}  // namespace whitted
