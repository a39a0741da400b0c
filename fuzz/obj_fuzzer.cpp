// libFuzzer target: an OBJ file and its MTL library through our mapping. The
// bytes after the first line "#%mtl" become m.mtl beside the OBJ (seeds say
// `mtllib m.mtl`); without that line the whole input is the OBJ.
#include "fuzz_input.h"

#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace whitted::fuzz;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSplit = "\n#%mtl\n";
  const size_t at = text.find(kSplit);
  const size_t obj_size = at == std::string_view::npos ? size : at;
  const size_t mtl_at = at == std::string_view::npos ? size : at + kSplit.size();
  write_scratch("m.mtl", data + mtl_at, size - mtl_at);
  return load_and_render(write_scratch("scene.obj", data, obj_size));
}
