#pragma once
// Collects primitives in double-precision world coordinates from any loader,
// then rebases them to a floating origin and converts to float once (DESIGN.md 1,
// NUMERICS.md H7), so a scene placed at 1e6 renders like one at the origin.

#include "core/aabb.h"
#include "scene/limits.h"
#include "scene/scene.h"

#include <array>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

namespace whitted {

struct CameraSpec {
  CameraType type = CameraType::kPerspective;
  DVec3 eye{0.0, 0.0, 5.0};
  DVec3 look_at{0.0};
  DVec3 up{0.0, 1.0, 0.0};
  double fov_y_deg = 40.0;
  double ortho_height = 2.0;
};

struct LightSpec {
  Light light;  ///< radiance, attenuation, cone; position/direction below
  DVec3 position{0.0};
  DVec3 direction{0.0, -1.0, 0.0};
};

/// Per-vertex data beyond positions, normals and uvs: each empty, or one per position.
inline constexpr uint32_t kNewObject = std::numeric_limits<uint32_t>::max();

struct MeshExtras {
  /// The object the triangles belong to (SceneBuilder::new_object), or a new one.
  uint32_t object = kNewObject;
  std::span<const Vec2> uvs1;           ///< a second texture coordinate set
  std::span<const glm::vec4> colors;    ///< linear RGBA
  std::span<const glm::vec4> tangents;  ///< world-space unit tangent, bitangent sign in w
};

class SceneBuilder {
 public:
  explicit SceneBuilder(std::string path, Limits limits = {});

  /// The limits loaders check what a file asks for against.
  const Limits& limits() const { return limits_; }

  /// Reads a file the scene names (only a regular file within file-mb; a NUL
  /// byte in the name refused) and records it among the run's inputs.
  std::string read_input(const std::string& path);
  /// Checks a file that is read later (a texture) the same way and records it.
  void check_input(const std::string& path);
  /// Counts `n` more placements made by expanding a hierarchy (glTF nodes, JSON
  /// includes) against the instances limit; `where` names the file and pointer.
  void count_instances(uint64_t n, const std::string& where);
  /// Counts `n` more decoded vertices against the vertices limit, before they
  /// are allocated.
  void count_vertices(uint64_t n, const std::string& where);
  /// A warning that repeats per object or visit is printed once, with a count.
  void warn_once(const std::string& kind, const std::string& message);

  uint32_t add_material(Material m);
  uint32_t new_object();

  /// Triangles in world space, one object; `normals` and `uvs` empty or one per
  /// position; `materials` one for all triangles or one per triangle.
  void add_mesh(std::span<const DVec3> positions, std::span<const glm::uvec3> indices,
                std::span<const DVec3> normals, std::span<const Vec2> uvs,
                std::span<const uint32_t> materials, const MeshExtras& extras = {});
  void add_mesh(std::span<const DVec3> positions, std::span<const glm::uvec3> indices,
                std::span<const DVec3> normals, std::span<const uint32_t> materials) {
    add_mesh(positions, indices, normals, {}, materials);
  }
  uint32_t add_texture(Texture t);
  void add_sphere(DVec3 centre, double radius, uint32_t material);
  /// A quadric given in its local frame; unbounded when the clip box is infinite.
  void add_quadric(const std::array<double, 10>& coef, const DMat4& local_to_world, DVec3 clip_lo,
                   DVec3 clip_hi, double radial_limit2, uint32_t material, uint32_t object);
  void add_plane(DVec3 point, DVec3 normal, uint32_t material);
  void add_light(const LightSpec& l) { lights_.push_back(l); }

  void set_camera(const CameraSpec& c) { camera_ = c; }
  /// Off: no rebase, world coordinates go to float as they are (for measuring
  /// what the floating origin buys, NUMERICS.md N14).
  void set_floating_origin(bool on) { floating_origin_ = on; }
  bool has_camera() const { return camera_.has_value(); }
  bool has_lights() const { return !lights_.empty(); }
  Scene& scene() { return scene_; }

  /// World bounds of all bounded primitives (double).
  void bounds(DVec3& lo, DVec3& hi) const;
  /// The bounds the default camera frames and the default lights are placed
  /// from: those of the bounded primitives, less any flat object (thinnest
  /// extent under 1 % of its largest) more than 10 times the size of all the
  /// other objects together: a ground quad must not dwarf the model on it.
  void framing_bounds(DVec3& lo, DVec3& hi) const;

  /// The default framing of BENCH_RAYS.md / DESIGN.md 3 for files without a camera.
  CameraSpec default_camera() const;
  /// The default point light at c + r (0.4, 1.2, 0.6) (JSON scenes' documented fallback).
  LightSpec default_light() const;
  /// For a file that brings no lights: finish() adds a headlight at the eye (so
  /// no surface the camera sees is in its shadow), a key light above and to the
  /// left of the camera's view of the bounds, ambient 0.1 and a background of
  /// 0.18 grey (each when the file sets none), all placed from the final camera.
  void use_default_lights() { default_lights_ = true; }

  /// Rebase, convert to float and return the finished scene. Throws InputError
  /// (naming the file) on a degenerate camera.
  Scene finish();

 private:
  /// Throws InputError when `more` primitives would pass limits_.primitives.
  void reserve_primitives(size_t more);
  /// Objects and lights beyond the float range are errors; objects left out or
  /// too small to hit at their distance are warnings.
  void check_ranges(DVec3 origin);
  /// Coincident copies of a triangle with its material: only the first can be
  /// hit, and a million copies would make every ray visit a million leaves.
  void remove_duplicate_triangles();

  Scene scene_;
  Limits limits_;
  int64_t primitives_ = 0;
  uint64_t instances_ = 0, vertices_ = 0;
  std::unordered_set<std::string> input_set_;
  struct RepeatedWarning {
    std::string first;
    uint64_t count = 0;
  };
  std::vector<std::pair<std::string, RepeatedWarning>> repeated_;  ///< by kind, in order
  std::optional<CameraSpec> camera_;
  bool floating_origin_ = true;
  bool default_lights_ = false;
  std::vector<LightSpec> lights_;
  // Double-precision staging, rebased in finish().
  std::vector<DVec3> positions_, normals_;
  bool any_normals_ = false;
  std::vector<Vec2> uvs_;  ///< empty until a mesh brings coordinates
  // Each empty until a mesh brings one; then padded for the meshes without.
  std::vector<Vec2> uvs1_;
  std::vector<glm::vec4> colors_, tangents_;
  std::vector<DVec3> sphere_centres_;
  struct StagedQuadric {
    std::array<double, 10> coef;
    DMat4 local_to_world;
    DVec3 lo, hi;
    double radial;
    uint32_t material, object;
  };
  std::vector<StagedQuadric> quadrics_;
  std::vector<DVec3> plane_points_;
  DVec3 lo_{INFINITY}, hi_{-INFINITY};
  /// Per object id: the world box of its bounded primitives (empty when it has none).
  struct Box {
    DVec3 lo{INFINITY}, hi{-INFINITY};
  };
  std::vector<Box> object_boxes_;
  void extend_object(uint32_t object, DVec3 lo, DVec3 hi);
};

}  // namespace whitted
