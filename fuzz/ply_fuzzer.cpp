// libFuzzer target: arbitrary bytes as a .ply scene file (see fuzz_input.h).
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return whitted::fuzz::load_and_render(whitted::fuzz::write_scratch("scene.ply", data, size));
}
