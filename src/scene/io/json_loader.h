#pragma once
// The native JSON scene format (DESIGN.md 4, docs/scene-format.md).

#include "scene/builder.h"

#include <string>
#include <vector>

namespace whitted {

/// Loads a JSON scene file into `builder`. At top level the camera, image and
/// render settings are taken; in an include (`xf` the include's transform,
/// `include_stack` the files above it) they are ignored. Throws InputError.
void load_json_scene(SceneBuilder& builder, const std::string& path, const DMat4& xf,
                     std::vector<std::string>& include_stack);

}  // namespace whitted
