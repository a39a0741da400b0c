#pragma once
// What a material's diffuse texture is: an image sampled through OpenImageIO's
// TextureSystem (render/texture_sampler.h), or a procedural checker. Pure data:
// loaders fill it, the sampler evaluates it, nothing here opens a file.

#include "core/math.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace whitted {

enum class TextureKind : uint8_t { kImage, kChecker };
enum class TextureWrap : uint8_t { kRepeat, kClamp, kMirror };
enum class TextureFilter : uint8_t { kNearest, kLinear, kCubic };
/// Where a checker's cells are laid out: texture coordinates or world space.
enum class CheckerSpace : uint8_t { kUv, kWorld };

/// uv' = translate(offset) * rotate(radians, counter-clockwise in uv) * scale * uv:
/// our JSON and MTL options. glTF's KHR_texture_transform passes -rotation
/// (gltf_loader.cpp says why).
inline glm::mat3 uv_transform_matrix(Vec2 offset, float radians, Vec2 scale) {
  const float c = std::cos(radians), s = std::sin(radians);
  const glm::mat3 translate(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
  const glm::mat3 rotate(c, s, 0, -s, c, 0, 0, 0, 1);  // column-major
  const glm::mat3 scaling(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
  return translate * rotate * scaling;
}

struct Texture {
  TextureKind kind = TextureKind::kImage;
  /// Image: a file path, or (embedded glTF images) a unique name for `embedded`.
  std::string file;
  /// The encoded bytes (PNG/JPEG) of an image that lives inside a scene file.
  std::shared_ptr<const std::vector<unsigned char>> embedded;
  std::string embedded_format;  ///< "png" or "jpeg", when embedded
  /// Where the reference came from (scene file and JSON pointer or line), for errors.
  std::string referenced_by;
  TextureWrap wrap_s = TextureWrap::kRepeat, wrap_t = TextureWrap::kRepeat;
  TextureFilter filter = TextureFilter::kLinear;
  bool mipmap = true;  ///< trilinear between MIP levels chosen from the ray footprint
  /// Colour data: 8- and 16-bit images are then decoded from sRGB; float images are linear.
  bool srgb = true;
  /// uv' = uv_matrix * (u, v, 1): scale, rotation and offset (glTF KHR_texture_transform, MTL
  /// -s/-o).
  glm::mat3 uv_matrix{1.f};
  /// OBJ, and our generated coordinates, put v = 0 at the bottom of the image;
  /// glTF puts it at the top, as OIIO's t does.
  bool flip_v = true;
  /// Which texture coordinates it reads: 0, or 1 for a mesh's second set (glTF TEXCOORD_1).
  int uv_set = 0;
  // Checker.
  Color checker_a{0.9f}, checker_b{0.1f};
  float checker_size = 1.f;  ///< cell edge, in uv units or world units
  CheckerSpace checker_space = CheckerSpace::kWorld;
};

/// An equirectangular environment image (RenderSettings::Environment): u wraps
/// around, v runs from the top row (+y) to the bottom and clamps there.
inline Texture environment_texture(std::string file, std::string referenced_by) {
  Texture t;
  t.file = std::move(file);
  t.referenced_by = std::move(referenced_by);
  t.wrap_s = TextureWrap::kRepeat;
  t.wrap_t = TextureWrap::kClamp;
  t.flip_v = false;
  return t;
}

}  // namespace whitted
