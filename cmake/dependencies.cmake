# Every dependency is a Debian 12 package (scripts/install-deps.sh installs them).
find_package(embree 3 CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(Threads REQUIRED)

# Debian's OpenImageIO config lists include/opencv4, which does not exist unless
# libopencv-dev is installed; CMake refuses to generate with a missing include dir.
get_target_property(_whitted_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _whitted_oiio_inc EXCLUDE REGEX "opencv4")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_whitted_oiio_inc}")
# Compressed glTF meshes: KHR_draco_mesh_compression and EXT_meshopt_compression.
find_package(draco CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)
