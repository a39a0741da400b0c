find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_executable(whitted_tests
  accel/bvh_test.cpp
  accel/conformance_test.cpp
  accel/list_test.cpp
  accel/packet_test.cpp
  accel/structure_edge_cases_test.cpp
  accel/tri4_test.cpp
  app/lab_commands_test.cpp
  app/app_test.cpp
  app/bad_corpus_test.cpp
  app/interrupt_test.cpp
  app/regress_test.cpp
  core/aabb_test.cpp
  core/input_file_test.cpp
  core/output_file_test.cpp
  geometry/quadric_test.cpp
  geometry/self_intersection_test.cpp
  geometry/sphere_test.cpp
  geometry/triangle_test.cpp
  image/compare_test.cpp
  lab/oracle_test.cpp
  lab/sweep_test.cpp
  image/flip_test.cpp
  image/metrics_test.cpp
  image/image_io_test.cpp
  image/tonemap_test.cpp
  render/optics_test.cpp
  render/medium_stack_test.cpp
  render/interfaces_test.cpp
  render/fog_test.cpp
  render/adaptive_sampler_test.cpp
  render/nonfinite_test.cpp
  render/plan_test.cpp
  render/real_scenes_test.cpp
  render/render_test.cpp
  render/surface_outputs_test.cpp
  render/resume_test.cpp
  render/sampler_test.cpp
  render/spd_sampling_test.cpp
  render/texture_test.cpp
  scene/builder_test.cpp
  scene/gltf_loader_test.cpp
  scene/json_loader_test.cpp
  scene/limits_test.cpp
  scene/nff_loader_test.cpp
  scene/obj_loader_test.cpp
  scene/ply_loader_test.cpp
  scene/polygon_test.cpp
  stress/stress_test.cpp
  test_util.cpp
)
# The vector pass is checked against the scalar test lane for lane: as in
# src/CMakeLists.txt, neither may fuse a multiply-add.
set_source_files_properties(accel/tri4_test.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(whitted_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(whitted_tests PRIVATE whitted_core whitted_warnings GTest::gtest_main
                                            meshoptimizer::meshoptimizer)
target_compile_definitions(whitted_tests PRIVATE
  WHITTED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WHITTED_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WHITTED_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  WHITTED_BINARY="$<TARGET_FILE:whitted>")
add_dependencies(whitted_tests whitted)
gtest_discover_tests(whitted_tests DISCOVERY_TIMEOUT 60)

# The project's image regression suite (tests/images): one test per scene,
# labelled `render`; `WHITTED_TEST_UPDATE=1 ctest -L render` rewrites the references.
file(GLOB regress_cases RELATIVE ${PROJECT_SOURCE_DIR}/tests/images CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/tests/images/*.regress.json)
foreach(case ${regress_cases})
  string(REPLACE ".regress.json" "" name ${case})
  add_test(NAME render.${name}
           COMMAND whitted regress tests/images --filter ${name}
                   --output-dir ${PROJECT_BINARY_DIR}/test-report/${name}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(render.${name} PROPERTIES LABELS render)
endforeach()

# The red-team suite (tests/hostile): every hostile case under a 1 GiB
# address-space cap and a 10 s timeout; a sanitizer build reserves terabytes of
# shadow memory and runs slower, so there the cap is off and the time longer
# (the 200,000-corner PLY face takes 47 s alone under ASan, more beside other
# tests: 120 s still catches a hang).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(WHITTED_SANITIZE)
  set(hostile_options --no-memory-cap --timeout 120)
else()
  set(hostile_options)
endif()
add_test(NAME hostile
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/hostile/hostile.py
                 --whitted $<TARGET_FILE:whitted> ${hostile_options})
set_tests_properties(hostile PROPERTIES TIMEOUT 900)
