#include "fuzz_input.h"

#include "core/error.h"
#include "render/renderer.h"
#include "scene/io/load.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace whitted::fuzz {

const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::filesystem::path p = std::filesystem::path(base && *base ? base : "/tmp") /
                              ("whitted-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    static const std::string keep = p.string();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(keep, ec);
    });
    return p.string();
  }();
  return dir;
}

std::string write_scratch(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

int load_and_render(const std::string& path) {
  Scene scene;
  try {
    scene = load_scene(path);
  } catch (const InputError&) {
    return 0;  // the expected outcome for most inputs: a clear error
  }
  // Rendering reaches what loading only stores: NaN-free geometry, materials,
  // textures and lights as the integrator sees them. A few pixels suffice.
  scene.image.width = 6;
  scene.image.height = 4;
  scene.settings.spp = 1;
  scene.settings.max_depth = std::min(scene.settings.max_depth, 4);
  RenderOptions options;
  options.threads = 1;
  try {
    (void)render(scene, options);
  } catch (const InputError&) {
    return 0;
  }
  return 0;
}

}  // namespace whitted::fuzz
