# libFuzzer targets (clang only): configure with the `fuzz` preset, which builds
# whitted_core with -fsanitize=fuzzer-no-link,address,undefined. scripts/fuzz.sh
# makes the seed corpora and runs them (docs/reliability.md).
add_library(whitted_fuzz_input STATIC fuzz_input.cpp)
target_link_libraries(whitted_fuzz_input PUBLIC whitted_core PRIVATE whitted_warnings)

foreach(target json nff obj ply gltf render_cli)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE whitted_fuzz_input whitted_warnings)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target}_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
