configure_file(app/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/app/version.h @ONLY)

add_library(whitted_core STATIC
  accel/accel_options.cpp
  accel/accelerator.cpp
  accel/bvh.cpp
  accel/bvh_build.cpp
  accel/sbvh_build.cpp
  accel/bvh4.cpp
  accel/bvh8.cpp
  accel/wide_bvh.cpp
  accel/embree_accel.cpp
  accel/grid.cpp
  accel/clip.cpp
  accel/kdtree.cpp
  accel/octree.cpp
  accel/list.cpp
  app/app.cpp
  app/bench_command.cpp
  app/check_command.cpp
  app/diff_command.cpp
  app/info_command.cpp
  app/interrupt.cpp
  app/progress.cpp
  app/regress_command.cpp
  app/render_command.cpp
  app/stats_json.cpp
  app/stress_command.cpp
  app/sweep_command.cpp
  core/input_file.cpp
  core/output_file.cpp
  core/temporary_files.cpp
  geometry/quadric.cpp
  geometry/sphere.cpp
  geometry/textbook.cpp
  geometry/triangle.cpp
  image/flip.cpp
  image/compare.cpp
  image/heatmap.cpp
  image/image_io.cpp
  image/metrics.cpp
  image/plot.cpp
  lab/bench.cpp
  lab/cross_check.cpp
  lab/oracle.cpp
  lab/ray_sets.cpp
  lab/regress.cpp
  lab/regress_report.cpp
  lab/sweep.cpp
  render/optics.cpp
  render/fingerprint.cpp
  render/interfaces.cpp
  render/plan.cpp
  render/renderer.cpp
  render/texture_sampler.cpp
  render/whitted_integrator.cpp
  stress/stress.cpp
  stress/stress_registry.cpp
  stress/stress_util.cpp
  stress/n01_reintersect.cpp
  stress/n03_acne.cpp
  stress/n04_leaks.cpp
  stress/n06_sphere.cpp
  stress/n07_quadric.cpp
  stress/n08_optics_slab.cpp
  stress/n09_media.cpp
  stress/n13_far_origin.cpp
  stress/n15_scale.cpp
  stress/n19_interfaces.cpp
  scene/builder.cpp
  scene/geometry.cpp
  scene/limits.cpp
  scene/pbr.cpp
  scene/polygon.cpp
  image/tonemap.cpp
  scene/scene.cpp
  scene/shapes.cpp
  scene/io/gltf_compression.cpp
  scene/io/gltf_loader.cpp
  scene/io/json_loader.cpp
  scene/io/json_reader.cpp
  scene/io/load.cpp
  scene/io/nff_loader.cpp
  scene/io/obj_loader.cpp
  scene/io/ply_loader.cpp
)
target_include_directories(whitted_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                               ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(whitted_core
  PUBLIC glm::glm TBB::tbb nlohmann_json::nlohmann_json CLI11::CLI11 whitted_fp whitted_sanitizers
  PRIVATE whitted_warnings OpenImageIO::OpenImageIO tinyobjloader::tinyobjloader_double TinyGLTF::TinyGLTF embree
          draco::draco meshoptimizer::meshoptimizer
          Threads::Threads)

add_executable(whitted app/main.cpp)
target_link_libraries(whitted PRIVATE whitted_core whitted_warnings)
set_target_properties(whitted PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The wide BVH's vector pass must compute what the scalar watertight test
# computes, lane for lane: neither may fuse a multiply-add, in any build.
set_source_files_properties(accel/bvh4.cpp accel/bvh8.cpp geometry/triangle.cpp PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off)
