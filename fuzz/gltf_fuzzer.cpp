// libFuzzer target: a glTF 2.0 asset through our mapping, as .glb when the
// bytes start with the binary magic "glTF", as .gltf (JSON) otherwise.
#include "fuzz_input.h"

#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace whitted::fuzz;
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  return load_and_render(write_scratch(binary ? "scene.glb" : "scene.gltf", data, size));
}
