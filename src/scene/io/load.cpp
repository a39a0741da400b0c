#include "scene/io/load.h"

#include "core/input_file.h"

#include "scene/io/gltf_loader.h"
#include "scene/io/json_loader.h"
#include "scene/io/nff_loader.h"
#include "scene/io/obj_loader.h"
#include "scene/io/ply_loader.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace whitted {

std::string read_file(const std::string& path, uint64_t max_bytes) {
  return read_input_file(path, max_bytes);
}

std::string file_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string resolve_relative(const std::string& from, const std::string& name) {
  std::filesystem::path p(name);
  if (p.is_absolute()) return name;
  return (std::filesystem::path(from).parent_path() / p).lexically_normal().string();
}

std::string percent_decoded(const std::string& uri) {
  std::string out;
  out.reserve(uri.size());
  auto hex = [](char c) {
    return c >= '0' && c <= '9'   ? c - '0'
           : c >= 'a' && c <= 'f' ? c - 'a' + 10
           : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                  : -1;
  };
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

Scene load_scene(const std::string& path, const LoadOptions& options) {
  const std::string ext = file_extension(path);
  check_input_file(path, options.limits.file_bytes());
  SceneBuilder builder(path, options.limits);
  if (!options.camera.empty() && ext != ".gltf" && ext != ".glb")
    throw InputError(path + ": --camera selects among glTF cameras; this file has one camera");
  if (ext == ".gltf" || ext == ".glb") {
    GltfOptions g;
    g.camera = options.camera;
    g.default_lights = options.default_lights;
    load_gltf(builder, path, DMat4(1.0), g);
    return builder.finish();
  }
  if (ext == ".json") {
    JsonIncludes includes;
    load_json_scene(builder, path, DMat4(1.0), includes);
    return builder.finish();
  }
  if (ext == ".nff") {
    load_nff(builder, path, DMat4(1.0), true);
    return builder.finish();
  }
  if (ext == ".obj" || ext == ".ply") {
    if (ext == ".obj")
      load_obj_mesh(builder, path, DMat4(1.0), std::nullopt);
    else
      load_ply_mesh(builder, path, DMat4(1.0), std::nullopt);
    const std::string format = ext == ".obj" ? "an OBJ" : "a PLY";
    builder.scene().warnings.add(path + ": no camera in " + format +
                                 " file; using the default framing");
    if (options.default_lights) {
      builder.scene().warnings.add(path + ": no lights in " + format +
                                   " file; using the default lights (--default-lights none: "
                                   "none)");
      builder.use_default_lights();
    }
    return builder.finish();
  }
  throw InputError(path + ": unsupported scene format '" + ext +
                   "' (supported: .json, .gltf, .glb, .nff, .obj, .ply)");
}

}  // namespace whitted
