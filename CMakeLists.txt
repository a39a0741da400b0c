cmake_minimum_required(VERSION 3.25)
project(whitted LANGUAGES CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(WHITTED_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(WHITTED_BUILD_BENCH "Build the Google Benchmark kernels" ${PROJECT_IS_TOP_LEVEL})
option(WHITTED_BUILD_FUZZERS "Build the libFuzzer targets (clang; see the fuzz preset)" OFF)
option(WHITTED_WERROR "Treat compiler warnings as errors" OFF)
set(WHITTED_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address;undefined")

include(cmake/dependencies.cmake)
include(cmake/warnings.cmake)

# The numerics must not depend on how the compiler rounds: the default build
# keeps every product rounded (no FMA contraction), and WHITTED_NATIVE builds
# for this CPU with contraction on, so the stress suite can show both give the
# same guarantees (NUMERICS.md 0: "tests run in two builds"). The watertight
# edge functions are products of floats formed in double, exact either way.
option(WHITTED_NATIVE "Build for this CPU (-march=native) with FMA contraction on" OFF)
add_library(whitted_fp INTERFACE)
if(WHITTED_NATIVE)
  target_compile_options(whitted_fp INTERFACE -march=native -ffp-contract=fast)
else()
  target_compile_options(whitted_fp INTERFACE -ffp-contract=off)
endif()

execute_process(
  COMMAND git rev-parse --short HEAD
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  OUTPUT_VARIABLE WHITTED_GIT_SHA
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT WHITTED_GIT_SHA)
  set(WHITTED_GIT_SHA "unknown")
endif()

add_subdirectory(src)

if(WHITTED_BUILD_TESTS)
  include(CTest)
  add_subdirectory(tests)
endif()
if(WHITTED_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(WHITTED_BUILD_FUZZERS OR WHITTED_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
