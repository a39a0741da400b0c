#pragma once
// Loads any supported scene file by extension.

#include "scene/limits.h"
#include "scene/scene.h"

#include <string>

namespace whitted {

struct LoadOptions {
  /// glTF: which camera ("" the first, a depth-first index, or a node or camera name).
  std::string camera;
  /// What the file may ask for (--limit).
  Limits limits;
  /// glTF, OBJ and PLY files without lights: add the default headlight, key light
  /// and ambient (SceneBuilder::use_default_lights), or render with none.
  bool default_lights = true;
};

/// Throws InputError (naming the file) for a missing, unreadable or invalid file.
Scene load_scene(const std::string& path, const LoadOptions& options = {});

/// Reads a whole regular file of at most `max_bytes`, or throws InputError naming it.
std::string read_file(const std::string& path, uint64_t max_bytes = UINT64_MAX);

/// Lower-case extension with the dot (".json").
std::string file_extension(const std::string& path);

/// A URI's %XX escapes decoded (glTF URIs are RFC 3986 references:
/// "Box%20With%20Spaces.png" names "Box With Spaces.png").
std::string percent_decoded(const std::string& uri);

/// `name` relative to the folder of the file `from` that names it.
std::string resolve_relative(const std::string& from, const std::string& name);

}  // namespace whitted
