#pragma once
// Limits on what a scene file or the command line may ask for: beyond them the
// input is rejected with a clear error (exit 2, nothing written) instead of
// exhausting memory, time or the stack. Every limit is an option,
// `--limit NAME=VALUE` (docs/reliability.md), with the defaults below; each
// may be raised only up to a hard ceiling that keeps the program itself safe.

#include <cstdint>
#include <string>

namespace whitted {

struct Limits {
  /// Width and height, each.
  int64_t image_size = 65536;
  /// Memory of the film and its per-pixel buffers; also never more than the
  /// machine's physical memory.
  int64_t film_mb = 4096;
  int64_t spp = 65536;
  /// Ray depth (the integrator recurses once per bounce).
  int64_t depth = 256;
  /// JSON includes nested inside each other.
  int64_t include_depth = 32;
  /// Triangles, spheres, quadrics and planes in one scene.
  int64_t primitives = int64_t{1} << 27;
  /// Numbers in one glTF accessor (count x components): an accessor without a
  /// buffer view allocates them all, so this bounds it (2^26: 256 MB of floats).
  int64_t accessor_numbers = int64_t{1} << 26;
  /// Bytes of any one file read (scene, include, mesh, buffer, texture), in MiB.
  int64_t file_mb = 4096;
  /// Placements of an object made by expanding glTF node hierarchies and JSON
  /// includes: a DAG that lists a child twice at every level doubles per level.
  int64_t instances = int64_t{1} << 20;
  /// Vertices decoded in one scene (all meshes), so accessor reuse is bounded too;
  /// loading stages about 100 bytes a vertex (2^23: ~0.8 GB).
  int64_t vertices = int64_t{1} << 23;
  /// Width and height of a texture, each.
  int64_t texture_size = 32768;
  /// Reflection and refraction rays spawned for one camera sample: nested glass
  /// would otherwise double the ray tree at every interface (4096: a full
  /// binary tree 12 deep). Per sample, not per pixel, so that more samples do
  /// not mean a shallower tree for each.
  int64_t rays_per_sample = 4096;

  uint64_t file_bytes() const { return static_cast<uint64_t>(file_mb) << 20; }

  /// "film-mb=8192"; throws InputError naming --limit and the known names.
  void set(const std::string& entry);
  /// The names, defaults and ceilings, for --help and the docs.
  static std::string describe();

  /// Bytes per pixel of the film and the buffers that grow with it (done mask,
  /// adaptive corner lattice, cost AOVs, the output conversion).
  static int64_t film_bytes(int64_t width, int64_t height, bool adaptive, bool cost);
  /// Empty when a width x height film fits, else what is wrong ("needs 3.2 GiB ...").
  std::string check_film(int64_t width, int64_t height, bool adaptive, bool cost) const;
};

}  // namespace whitted
