#include "scene/geometry.h"

#include "geometry/plane.h"
#include "geometry/sphere.h"
#include "geometry/textbook.h"
#include "geometry/triangle.h"

namespace whitted {

PrimKind Geometry::kind(uint32_t prim) const {
  if (prim < sphere_begin()) return PrimKind::kTriangle;
  if (prim < quadric_begin()) return PrimKind::kSphere;
  if (prim < plane_begin()) return PrimKind::kQuadric;
  if (prim < open_quadric_begin()) return PrimKind::kPlane;
  return PrimKind::kUnboundedQuadric;
}

void Geometry::bounds(std::vector<Aabb>& boxes, std::vector<Vec3>& centres) const {
  boxes.resize(bounded_count());
  centres.resize(bounded_count());
  for (uint32_t i = 0; i < triangle_count(); ++i) {
    const glm::uvec3 v = tri_indices[i];
    const Vec3 p0 = positions[v.x], p1 = positions[v.y], p2 = positions[v.z];
    Aabb b = Aabb::of_point(p0);
    b.extend(p1);
    b.extend(p2);
    // Triangles no test can ever hit stay out of every structure (NUMERICS.md
    // H9): zero area (exactly, in double: float products are exact there) and,
    // as Embree does, coordinates beyond 1.844e18, whose squares overflow float.
    // A NaN vertex must be tested here: min/max drop a NaN, so its box looks finite.
    const DVec3 e1 = DVec3(p1) - DVec3(p0), e2 = DVec3(p2) - DVec3(p0);
    if (!is_finite(p0) || !is_finite(p1) || !is_finite(p2) || glm::cross(e1, e2) == DVec3(0.0) ||
        max_component(glm::max(abs(b.lo), abs(b.hi))) > kMaxCoordinate)
      b = Aabb{};
    boxes[i] = b;
  }
  for (uint32_t i = 0; i < sphere_radius.size(); ++i) {
    Vec3 r(sphere_radius[i]);
    // Widen by one ulp-ish margin: centre +- r is rounded.
    Vec3 margin = gamma(2) * (abs(sphere_centre[i]) + r);
    boxes[sphere_begin() + i] = {sphere_centre[i] - r - margin, sphere_centre[i] + r + margin};
  }
  for (uint32_t i = 0; i < quadrics.size(); ++i) boxes[quadric_begin() + i] = quadric_box[i];
  for (uint32_t i = 0; i < boxes.size(); ++i) centres[i] = boxes[i].centre();
}

bool Geometry::intersect(uint32_t prim, const PreparedRay& pr, Hit& hit) const {
  const Ray& ray = pr.ray;
  if (prim < sphere_begin()) {
    const glm::uvec3 v = tri_indices[prim];
    return intersect_triangle_at(prim, positions[v.x], positions[v.y], positions[v.z], pr, hit);
  }
  float t;
  const bool textbook = numerics == Numerics::kTextbook;
  if (prim < quadric_begin()) {
    uint32_t i = prim - sphere_begin();
    const auto test = textbook ? intersect_sphere_naive : intersect_sphere;
    if (!test(ray, sphere_centre[i], sphere_radius[i], ray.tmin, next_float_up(hit.t), t))
      return false;
  } else {
    if (!intersect_quadric(ray, quadrics[prim - quadric_begin()], ray.tmin, next_float_up(hit.t), t,
                           textbook))
      return false;
  }
  if (!hit.is_closer(t, prim)) return false;
  if (hit.skip_object != kNoPrimitive && object_of(prim) == hit.skip_object) [[unlikely]]
    return false;
  hit.record(t, prim, 0.f, 0.f);
  return true;
}

bool Geometry::intersect_triangle_textbook(uint32_t prim, Vec3 p0, Vec3 p1, Vec3 p2, const Ray& ray,
                                           Hit& hit) const {
  TriangleHit th;
  if (!intersect_triangle_mt(ray, p0, p1, p2, ray.tmin, next_float_up(hit.t), th)) return false;
  if (!hit.is_closer(th.t, prim)) return false;
  if (hit.skip_object != kNoPrimitive && tri_object[prim] == hit.skip_object) [[unlikely]]
    return false;
  hit.record(th.t, prim, th.b1, th.b2);
  return true;
}

bool Geometry::intersect_unbounded(const Ray& ray, Hit& hit) const {
  bool found = false;
  float t;
  for (uint32_t i = 0; i < plane_point.size(); ++i) {
    if (intersect_plane(ray, plane_point[i], plane_normal[i], ray.tmin, next_float_up(hit.t), t) &&
        hit.is_closer(t, plane_begin() + i) && plane_object[i] != hit.skip_object) {
      hit.record(t, plane_begin() + i, 0.f, 0.f);
      found = true;
    }
  }
  for (uint32_t i = 0; i < open_quadrics.size(); ++i) {
    if (intersect_quadric(ray, open_quadrics[i], ray.tmin, next_float_up(hit.t), t,
                          numerics == Numerics::kTextbook) &&
        hit.is_closer(t, open_quadric_begin() + i) && open_quadric_object[i] != hit.skip_object) {
      hit.record(t, open_quadric_begin() + i, 0.f, 0.f);
      found = true;
    }
  }
  return found;
}

uint32_t Geometry::material_of(uint32_t prim) const {
  switch (kind(prim)) {
    case PrimKind::kTriangle:
      return tri_material[prim];
    case PrimKind::kSphere:
      return sphere_material[prim - sphere_begin()];
    case PrimKind::kQuadric:
      return quadric_material[prim - quadric_begin()];
    case PrimKind::kPlane:
      return plane_material[prim - plane_begin()];
    case PrimKind::kUnboundedQuadric:
      return open_quadric_material[prim - open_quadric_begin()];
  }
  return 0;
}

uint32_t Geometry::object_of(uint32_t prim) const {
  switch (kind(prim)) {
    case PrimKind::kTriangle:
      return tri_object[prim];
    case PrimKind::kSphere:
      return sphere_object[prim - sphere_begin()];
    case PrimKind::kQuadric:
      return quadric_object[prim - quadric_begin()];
    case PrimKind::kPlane:
      return plane_object[prim - plane_begin()];
    case PrimKind::kUnboundedQuadric:
      return open_quadric_object[prim - open_quadric_begin()];
  }
  return 0;
}

SurfaceInfo Geometry::surface(const Ray& ray, const Hit& hit) const {
  SurfaceInfo s{};
  const uint32_t prim = hit.prim;
  switch (kind(prim)) {
    case PrimKind::kTriangle: {
      const glm::uvec3 v = tri_indices[prim];
      Vec3 p0 = positions[v.x], p1 = positions[v.y], p2 = positions[v.z];
      float b0 = 1.f - hit.b1 - hit.b2;
      TriangleHit th{hit.t, b0, hit.b1, hit.b2};
      s.p = b0 * p0 + hit.b1 * p1 + hit.b2 * p2;
      s.p_error = triangle_point_error(th, p0, p1, p2);
      // In double: the float squared length of a cross product goes as size^4,
      // so it under- or overflows for triangles at 2^-40 or 2^40 scale
      // (NUMERICS.md N15), and a needle whose float cross product rounds to
      // zero still has a direction.
      const DVec3 n = glm::cross(DVec3(p1) - DVec3(p0), DVec3(p2) - DVec3(p0));
      const double n_len = glm::length(n);
      s.n_outward = n_len > 0 ? Vec3(n / n_len) : -glm::normalize(ray.dir);
      s.n_shading = s.n_outward;
      if (!vertex_normals.empty()) {
        Vec3 ns =
            b0 * vertex_normals[v.x] + hit.b1 * vertex_normals[v.y] + hit.b2 * vertex_normals[v.z];
        float len = glm::length(ns);
        if (len > 0.f && std::isfinite(len)) {
          ns /= len;
          s.n_shading = glm::dot(ns, s.n_outward) < 0.f ? -ns : ns;
        }
      }
      s.material = tri_material[prim];
      s.object = tri_object[prim];
      break;
    }
    case PrimKind::kSphere: {
      uint32_t i = prim - sphere_begin();
      SpherePoint sp = sphere_point(ray, hit.t, sphere_centre[i], sphere_radius[i]);
      s.p = sp.p;
      s.p_error = sp.error;
      s.n_outward = sp.normal;
      s.n_shading = s.n_outward;
      s.material = sphere_material[i];
      s.object = sphere_object[i];
      break;
    }
    case PrimKind::kQuadric:
    case PrimKind::kUnboundedQuadric: {
      bool bounded = kind(prim) == PrimKind::kQuadric;
      uint32_t i = prim - (bounded ? quadric_begin() : open_quadric_begin());
      const Quadric& q = bounded ? quadrics[i] : open_quadrics[i];
      s.p = ray.at(hit.t);
      // t is computed in double on the float ray, so the error is that of o + t d.
      s.p_error = ray_point_error(ray, hit.t);
      s.n_outward = quadric_normal(q, ray, hit.t);
      s.n_shading = s.n_outward;
      s.material = bounded ? quadric_material[i] : open_quadric_material[i];
      s.object = bounded ? quadric_object[i] : open_quadric_object[i];
      break;
    }
    case PrimKind::kPlane: {
      uint32_t i = prim - plane_begin();
      s.p = ray.at(hit.t);
      // The plane's anchor point enters the distance computation too.
      s.p_error = ray_point_error(ray, hit.t) + gamma(3) * abs(plane_point[i]);
      s.n_outward = plane_normal[i];
      s.n_shading = s.n_outward;
      s.material = plane_material[i];
      s.object = plane_object[i];
      break;
    }
  }
  return s;
}

namespace {

TexCoord lat_long(Vec3 p, Vec3 centre, float radius) {
  const Vec3 d = p - centre;
  const float len = glm::length(d);
  if (!(len > 0.f)) return {};
  const Vec3 u = d / len;
  const float phi = std::atan2(u.x, u.z);  // about +y, seam at -z
  const float theta = std::acos(std::clamp(u.y, -1.f, 1.f));
  TexCoord t;
  t.uv = {0.5f + phi / (2.f * kPi), 1.f - theta / kPi};
  // u spans 2 pi r, v spans pi r: their geometric mean.
  t.uv_per_length = 1.f / (kPi * std::sqrt(2.f) * std::max(radius, 1e-30f));
  return t;
}

}  // namespace

TexCoord Geometry::texcoord(const Hit& hit, const SurfaceInfo& s, int uv_set) const {
  const uint32_t prim = hit.prim;
  switch (kind(prim)) {
    case PrimKind::kTriangle: {
      const glm::uvec3 v = tri_indices[prim];
      const float b0 = 1.f - hit.b1 - hit.b2;
      Vec2 t0{0.f, 0.f}, t1{1.f, 0.f}, t2{0.f, 1.f};
      const std::vector<Vec2>& uvs = uv_set == 1 && !vertex_uvs1.empty() ? vertex_uvs1 : vertex_uvs;
      if (!uvs.empty()) {
        t0 = uvs[v.x];
        t1 = uvs[v.y];
        t2 = uvs[v.z];
      }
      TexCoord t;
      t.uv = b0 * t0 + hit.b1 * t1 + hit.b2 * t2;
      const Vec3 p0 = positions[v.x], p1 = positions[v.y], p2 = positions[v.z];
      const float area_world = glm::length(glm::cross(p1 - p0, p2 - p0));
      const Vec2 e1 = t1 - t0, e2 = t2 - t0;
      const float area_uv = std::abs(e1.x * e2.y - e1.y * e2.x);
      t.uv_per_length = area_world > 0.f ? std::sqrt(area_uv / area_world) : 0.f;
      return t;
    }
    case PrimKind::kSphere: {
      const uint32_t i = prim - sphere_begin();
      return lat_long(s.p, sphere_centre[i], sphere_radius[i]);
    }
    case PrimKind::kQuadric: {
      const Aabb& box = quadric_box[prim - quadric_begin()];
      return lat_long(s.p, box.centre(), 0.5f * glm::length(box.hi - box.lo));
    }
    case PrimKind::kPlane: {
      const uint32_t i = prim - plane_begin();
      const Vec3 n = plane_normal[i];
      const Vec3 axis = std::abs(n.y) < 0.9f ? Vec3(0.f, 1.f, 0.f) : Vec3(0.f, 0.f, 1.f);
      const Vec3 t1 = glm::normalize(glm::cross(axis, n));
      const Vec3 t2 = glm::cross(n, t1);
      const Vec3 d = s.p - plane_point[i];
      return {Vec2(glm::dot(d, t1), glm::dot(d, t2)), 1.f};
    }
    case PrimKind::kUnboundedQuadric:
      break;
  }
  return {};
}

glm::vec4 Geometry::vertex_color(const Hit& hit) const {
  if (vertex_colors.empty() || kind(hit.prim) != PrimKind::kTriangle) return glm::vec4(1.f);
  const glm::uvec3 v = tri_indices[hit.prim];
  const float b0 = 1.f - hit.b1 - hit.b2;
  return b0 * vertex_colors[v.x] + hit.b1 * vertex_colors[v.y] + hit.b2 * vertex_colors[v.z];
}

bool Geometry::tangent_frame(const Hit& hit, Vec3 n, int uv_set, Vec3& tangent, float& sign) const {
  if (kind(hit.prim) != PrimKind::kTriangle) return false;
  const glm::uvec3 v = tri_indices[hit.prim];
  const float b0 = 1.f - hit.b1 - hit.b2;
  Vec3 t(0.f);
  sign = 1.f;
  if (!vertex_tangents.empty()) {
    const glm::vec4 a = vertex_tangents[v.x], b = vertex_tangents[v.y], c = vertex_tangents[v.z];
    t = b0 * Vec3(a) + hit.b1 * Vec3(b) + hit.b2 * Vec3(c);
    sign = a.w < 0.f ? -1.f : 1.f;
  }
  if (!(glm::dot(t, t) > 0.f)) {
    const std::vector<Vec2>& uvs = uv_set == 1 && !vertex_uvs1.empty() ? vertex_uvs1 : vertex_uvs;
    if (uvs.empty()) return false;
    const Vec3 e1 = positions[v.y] - positions[v.x], e2 = positions[v.z] - positions[v.x];
    const Vec2 d1 = uvs[v.y] - uvs[v.x], d2 = uvs[v.z] - uvs[v.x];
    const float det = d1.x * d2.y - d2.x * d1.y;
    if (!(std::abs(det) > 0.f)) return false;
    t = (e1 * d2.y - e2 * d1.y) / det;                 // dp/du
    const Vec3 dp_dv = (e2 * d1.x - e1 * d2.x) / det;  // dp/dv
    t -= n * glm::dot(n, t);
    // glTF's v runs down the image, so the map's +y (up) is -dp/dv.
    sign = glm::dot(glm::cross(n, t), dp_dv) > 0.f ? -1.f : 1.f;
  } else {
    t -= n * glm::dot(n, t);
  }
  const float len = glm::length(t);
  if (!(len > 0.f) || !std::isfinite(len)) return false;
  tangent = t / len;
  return true;
}

}  // namespace whitted
