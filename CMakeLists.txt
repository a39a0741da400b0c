cmake_minimum_required(VERSION 3.25)
project(whitted LANGUAGES CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(WHITTED_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(WHITTED_BUILD_BENCH "Build the Google Benchmark kernels" ${PROJECT_IS_TOP_LEVEL})
option(WHITTED_WERROR "Treat compiler warnings as errors" OFF)
set(WHITTED_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address;undefined")

include(cmake/dependencies.cmake)
include(cmake/warnings.cmake)

# The numerics rely on edge functions being exact negations of each other on
# shared edges (NUMERICS.md H2), which FMA contraction breaks.
add_library(whitted_fp INTERFACE)
target_compile_options(whitted_fp INTERFACE -ffp-contract=off)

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
