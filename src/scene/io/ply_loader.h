#pragma once
// Stanford PLY meshes: ascii and binary (little and big endian), vertices with
// optional normals, faces as `vertex_indices` or `vertex_index` lists (polygons
// fanned into triangles), every other element and property skipped. No Debian
// package provides a PLY reader, so this small one is ours.

#include "scene/builder.h"

#include <optional>
#include <string>

namespace whitted {

/// Adds the triangles of a PLY file, transformed by `xf`, with `material` (or
/// the default grey). Throws InputError naming the file (and the header line).
void load_ply_mesh(SceneBuilder& builder, const std::string& path, const DMat4& xf,
                   std::optional<uint32_t> material);

}  // namespace whitted
