#pragma once
// A 64-bit fingerprint of everything that decides a render's pixels: the loaded
// scene (geometry, materials, textures with their image bytes, lights, camera,
// settings, image size) and the options that change pixel values. A partial
// image carries it, so --resume continues only the render it came from. Thread
// count and progress reporting are left out: they change no pixel.

#include "render/renderer.h"
#include "scene/scene.h"

#include <cstdint>
#include <string>

namespace whitted {

uint64_t render_fingerprint(const Scene& scene, const RenderOptions& options);

/// 16 lower-case hex digits.
std::string fingerprint_hex(uint64_t fingerprint);

}  // namespace whitted
