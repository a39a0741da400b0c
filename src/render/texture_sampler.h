#pragma once
// Evaluates a scene's diffuse textures: images through OpenImageIO's
// TextureSystem (tiled cache, MIP levels built on demand, so a large texture is
// never loaded whole), checkers procedurally. Created only for scenes that use
// textures; the only file that includes OpenImageIO's texture headers.

#include "scene/scene.h"

#include <memory>

namespace whitted {

class TextureSampler {
 public:
  /// Opens every image texture of `scene`; throws InputError naming the image
  /// and the scene file that references it when one cannot be read.
  explicit TextureSampler(const Scene& scene);
  ~TextureSampler();
  TextureSampler(const TextureSampler&) = delete;
  TextureSampler& operator=(const TextureSampler&) = delete;

  /// Linear RGB of texture `index` at texture coordinates `uv`, filtered over a
  /// footprint `width` wide in uv units (0: the finest level); `world` places
  /// world-space checkers.
  Color lookup(uint32_t index, Vec2 uv, float width, const DVec3& world) const {
    return Color(lookup_rgba(index, uv, width, world));
  }
  /// lookup() with the image's alpha (1 for images without one, and checkers).
  glm::vec4 lookup_rgba(uint32_t index, Vec2 uv, float width, const DVec3& world) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const Scene& scene_;
};

}  // namespace whitted
