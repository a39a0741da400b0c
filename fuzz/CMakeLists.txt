# Fuzz targets. With WHITTED_BUILD_FUZZERS (the `fuzz` preset: clang, whitted_core
# built with -fsanitize=fuzzer-no-link,address,undefined) each is a libFuzzer
# binary that scripts/fuzz.sh runs. With the tests, each is also a replay binary
# and a CTest test that runs it on every input ever found (tests/data/fuzz/TARGET),
# so a fixed crash or hang stays fixed in every build, sanitizers included.
set(whitted_fuzz_targets json nff obj ply gltf render_cli)

add_library(whitted_fuzz_input STATIC fuzz_input.cpp)
target_link_libraries(whitted_fuzz_input PUBLIC whitted_core PRIVATE whitted_warnings)

foreach(target ${whitted_fuzz_targets})
  if(WHITTED_BUILD_FUZZERS)
    add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
    target_link_libraries(${target}_fuzzer PRIVATE whitted_fuzz_input whitted_warnings)
    target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
    set_target_properties(${target}_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  endif()
  if(WHITTED_BUILD_TESTS)
    add_executable(${target}_replay ${target}_fuzzer.cpp replay_main.cpp)
    target_link_libraries(${target}_replay PRIVATE whitted_fuzz_input whitted_warnings)
    set_target_properties(${target}_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
    add_test(NAME fuzz.${target}.regressions
             COMMAND ${target}_replay ${PROJECT_SOURCE_DIR}/tests/data/fuzz/${target})
    set_tests_properties(fuzz.${target}.regressions PROPERTIES TIMEOUT 120 LABELS fuzz)
  endif()
endforeach()
