#pragma once
// glTF's mesh compression extensions decoded before tinygltf (which knows
// neither) reads the file: KHR_draco_mesh_compression through Draco and
// EXT_meshopt_compression through meshoptimizer. The result is the same
// document as a GLB in memory, the decoded data in its binary chunk, so the
// loader reads it like any uncompressed file and reports the same pointers.

#include <cstdint>
#include <optional>
#include <string>

namespace whitted {

/// The extensions decompress_gltf decodes.
inline constexpr const char* kDracoExtension = "KHR_draco_mesh_compression";
inline constexpr const char* kMeshoptExtension = "EXT_meshopt_compression";

/// `json_text` and (GLB files) `bin_chunk` are the file's; external buffers are
/// read relative to `path`. Returns the GLB bytes when the document uses either
/// extension, nullopt when it uses neither. Throws InputError naming the file
/// and the JSON pointer when a compressed stream is corrupt, or when decoding
/// would produce more than `max_numbers` numbers (the accessor-numbers limit).
std::optional<std::string> decompress_gltf(const std::string& path, const std::string& json_text,
                                           const std::string& bin_chunk, int64_t max_numbers);

}  // namespace whitted
