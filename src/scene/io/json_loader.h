#pragma once
// The native JSON scene format (DESIGN.md 4, docs/scene-format.md).

#include "scene/builder.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace whitted {

/// What a load shares across the files it includes.
struct JsonIncludes {
  std::vector<std::string> stack;  ///< canonical names of the files being loaded
  /// Parsed documents and canonical names by path: a file a DAG of includes
  /// names many times is read, parsed and resolved once.
  std::unordered_map<std::string, std::shared_ptr<const nlohmann::json>> docs;
  std::unordered_map<std::string, std::string> canonical;
  /// Each file's material names and ids, made on its first load.
  std::unordered_map<std::string, std::map<std::string, uint32_t>> materials;
};

/// Loads a JSON scene file into `builder`. At top level the camera, image and
/// render settings are taken; in an include (`xf` the include's transform,
/// `includes` the files above it) they are ignored. Throws InputError.
void load_json_scene(SceneBuilder& builder, const std::string& path, const DMat4& xf,
                     JsonIncludes& includes);

}  // namespace whitted
