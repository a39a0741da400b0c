#pragma once
// All primitives of a scene, stored once as structure-of-arrays per kind, under
// one global id space: bounded triangles, then spheres, then quadrics; then the
// unbounded planes and quadrics, which accelerators never see (DESIGN.md 1).

#include "core/aabb.h"
#include "core/math.h"
#include "core/prepared_ray.h"
#include "geometry/hit.h"
#include "geometry/numerics.h"
#include "geometry/quadric.h"
#include "geometry/triangle.h"

#include <cstdint>
#include <span>
#include <vector>

namespace whitted {

/// What the integrator needs to know about a hit.
struct SurfaceInfo {
  Vec3 p;          ///< hit point
  Vec3 p_error;    ///< bound on the rounding error of p, per component
  Vec3 n_outward;  ///< unit geometric normal pointing out of the object
  Vec3 n_shading;  ///< unit shading normal, same side as n_outward
  uint32_t material;
  uint32_t object;
};

struct TexCoord {
  Vec2 uv{0.f};
  float uv_per_length = 0.f;  ///< how fast uv changes per unit of surface length (for filtering)
};

/// Embree's limit: primitives with a coordinate beyond it are never built in.
inline constexpr float kMaxCoordinate = 1.844e18f;

enum class PrimKind : uint8_t { kTriangle, kSphere, kQuadric, kPlane, kUnboundedQuadric };

class Geometry {
 public:
  // Triangles: shared vertex arrays, one index triple per triangle.
  std::vector<Vec3> positions;
  std::vector<Vec3> vertex_normals;  ///< empty, or one per position (zero: use the face normal)
  std::vector<Vec2> vertex_uvs;      ///< empty, or one per position
  std::vector<Vec2> vertex_uvs1;     ///< a second set (glTF TEXCOORD_1): empty, or one per position
  /// Linear RGBA multiplying the base colour (glTF COLOR_0, PLY colours): empty, or one per
  /// position.
  std::vector<glm::vec4> vertex_colors;
  /// Unit tangent (xyz) and bitangent sign (w) for normal maps: empty, or one per
  /// position (zero: derive one from the texture coordinates).
  std::vector<glm::vec4> vertex_tangents;
  std::vector<glm::uvec3> tri_indices;
  std::vector<uint32_t> tri_material, tri_object;
  // Spheres.
  std::vector<Vec3> sphere_centre;
  std::vector<float> sphere_radius;
  std::vector<uint32_t> sphere_material, sphere_object;
  // Bounded quadrics (clipped, caps, ellipsoids).
  std::vector<Quadric> quadrics;
  std::vector<Aabb> quadric_box;
  std::vector<uint32_t> quadric_material, quadric_object;
  // Unbounded.
  std::vector<Vec3> plane_point, plane_normal;
  std::vector<uint32_t> plane_material, plane_object;
  std::vector<Quadric> open_quadrics;
  std::vector<uint32_t> open_quadric_material, open_quadric_object;

  /// The arithmetic of every primitive test (textbook only for the stress suite
  /// and `--numerics textbook` measurements).
  Numerics numerics = Numerics::kRobust;

  uint32_t triangle_count() const { return static_cast<uint32_t>(tri_indices.size()); }
  uint32_t sphere_begin() const { return triangle_count(); }
  uint32_t quadric_begin() const {
    return sphere_begin() + static_cast<uint32_t>(sphere_radius.size());
  }
  uint32_t bounded_count() const {
    return quadric_begin() + static_cast<uint32_t>(quadrics.size());
  }
  uint32_t plane_begin() const { return bounded_count(); }
  uint32_t open_quadric_begin() const {
    return plane_begin() + static_cast<uint32_t>(plane_point.size());
  }
  uint32_t primitive_count() const {
    return open_quadric_begin() + static_cast<uint32_t>(open_quadrics.size());
  }
  bool has_unbounded() const { return bounded_count() != primitive_count(); }

  PrimKind kind(uint32_t prim) const;

  /// Box and centroid of every bounded primitive, in id order (what builders see).
  void bounds(std::vector<Aabb>& boxes, std::vector<Vec3>& centres) const;

  /// The one primitive test every structure shares: if `prim` is hit in
  /// (ray.tmin, hit) under Hit's tie rule, update `hit` and return true.
  bool intersect(uint32_t prim, const PreparedRay& ray, Hit& hit) const;
  bool intersect(uint32_t prim, const Ray& ray, Hit& hit) const {
    return intersect(prim, PreparedRay(ray), hit);
  }
  /// The triangle case of intersect() on vertices the caller already holds (a
  /// structure's leaf-order copy): the same arithmetic, so the same answer.
  bool intersect_triangle_at(uint32_t prim, Vec3 p0, Vec3 p1, Vec3 p2, const PreparedRay& ray,
                             Hit& hit) const {
    if (numerics == Numerics::kTextbook) [[unlikely]]
      return intersect_triangle_textbook(prim, p0, p1, p2, ray.ray, hit);
    TriangleHit th;
    // The tie rule needs hits at t == hit.t too, so test against the next float up.
    if (!intersect_triangle(ray, p0, p1, p2, next_float_up(hit.t), th)) return false;
    if (!(th.t > ray.ray.tmin) || !hit.is_closer(th.t, prim)) return false;
    if (hit.skip_object != kNoPrimitive && tri_object[prim] == hit.skip_object) [[unlikely]]
      return false;
    hit.record(th.t, prim, th.b1, th.b2);
    return true;
  }

  /// Closest hit among the unbounded primitives (tested beside the structure).
  bool intersect_unbounded(const Ray& ray, Hit& hit) const;

  SurfaceInfo surface(const Ray& ray, const Hit& hit) const;
  /// Texture coordinates at a hit, computed only for textured materials:
  /// triangles interpolate their vertices' (barycentric coordinates without
  /// them), spheres and bounded quadrics map latitude-longitude about their
  /// centre, planes project onto a tangent frame in world units.
  TexCoord texcoord(const Hit& hit, const SurfaceInfo& s, int uv_set = 0) const;
  /// The interpolated vertex colour at a triangle hit; white for everything else.
  glm::vec4 vertex_color(const Hit& hit) const;
  /// Tangent-space frame for a normal map at a triangle hit: the unit tangent
  /// along +u, orthogonal to `n_shading`, and the sign that makes
  /// cross(n, t) * sign point along -v (up in a glTF image). From the vertex
  /// tangents where the mesh has them, else from the triangle's uv derivatives,
  /// as MikkTSpace does per face. False where there is none (no uvs, degenerate).
  bool tangent_frame(const Hit& hit, Vec3 n_shading, int uv_set, Vec3& tangent, float& sign) const;
  uint32_t material_of(uint32_t prim) const;
  uint32_t object_of(uint32_t prim) const;

 private:
  bool intersect_triangle_textbook(uint32_t prim, Vec3 p0, Vec3 p1, Vec3 p2, const Ray& ray,
                                   Hit& hit) const;
};

}  // namespace whitted
