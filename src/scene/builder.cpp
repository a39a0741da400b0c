#include "scene/builder.h"

#include "core/input_file.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cstring>
#include <unordered_map>

namespace whitted {

namespace {

/// Appends a mesh's `values` (or `count` copies of `none` when it has none) to a
/// per-vertex array that stays empty until some mesh brings values.
template <class T>
void append_padded(std::vector<T>& all, std::span<const T> values, size_t base, size_t count,
                   T none) {
  if (values.empty() && all.empty()) return;
  all.resize(base, none);
  if (values.empty())
    all.resize(base + count, none);
  else
    all.insert(all.end(), values.begin(), values.end());
}

/// Room for `more` elements, growing geometrically: one large mesh is one
/// allocation, many small ones stay amortised O(1) each.
template <class T>
void grow(std::vector<T>& v, size_t more) {
  if (v.capacity() - v.size() < more) v.reserve(std::max(v.size() + more, 2 * v.capacity()));
}

}  // namespace

SceneBuilder::SceneBuilder(std::string path, Limits limits) : limits_(limits) {
  scene_.path = std::move(path);
  scene_.materials.push_back(default_material());
}

void SceneBuilder::reserve_primitives(size_t more) {
  if (static_cast<int64_t>(more) > limits_.primitives - primitives_)
    throw InputError(scene_.path + ": more than " + std::to_string(limits_.primitives) +
                     " primitives (the limit; raise it with --limit primitives=N)");
  primitives_ += static_cast<int64_t>(more);
}

std::string SceneBuilder::read_input(const std::string& path) {
  std::string text = read_input_file(path, limits_.file_bytes());
  if (input_set_.insert(path).second) scene_.inputs.push_back(path);
  return text;
}

void SceneBuilder::check_input(const std::string& path) {
  check_input_file(path, limits_.file_bytes());
  if (input_set_.insert(path).second) scene_.inputs.push_back(path);
}

void SceneBuilder::count_instances(uint64_t n, const std::string& where) {
  instances_ += n;
  if (instances_ > static_cast<uint64_t>(limits_.instances))
    throw InputError(where + ": expanding node hierarchies and includes places more than " +
                     std::to_string(limits_.instances) +
                     " objects (the limit instances; a child listed twice at every level "
                     "doubles them; raise it with --limit instances=N)");
}

void SceneBuilder::count_vertices(uint64_t n, const std::string& where) {
  vertices_ += n;
  if (vertices_ > static_cast<uint64_t>(limits_.vertices))
    throw InputError(where + ": more than " + std::to_string(limits_.vertices) +
                     " vertices in the scene (the limit vertices; raise it with "
                     "--limit vertices=N)");
}

void SceneBuilder::warn_once(const std::string& kind, const std::string& message) {
  for (auto& [k, w] : repeated_)
    if (k == kind) {
      ++w.count;
      return;
    }
  repeated_.push_back({kind, {message, 1}});
}

uint32_t SceneBuilder::add_material(Material m) {
  scene_.materials.push_back(std::move(m));
  return static_cast<uint32_t>(scene_.materials.size() - 1);
}

uint32_t SceneBuilder::new_object() {
  return scene_.object_count++;
}

uint32_t SceneBuilder::add_texture(Texture t) {
  scene_.textures.push_back(std::move(t));
  return static_cast<uint32_t>(scene_.textures.size() - 1);
}

void SceneBuilder::add_mesh(std::span<const DVec3> positions, std::span<const glm::uvec3> indices,
                            std::span<const DVec3> normals, std::span<const Vec2> uvs,
                            std::span<const uint32_t> materials, const MeshExtras& extras) {
  reserve_primitives(indices.size());
  if (positions.size() > static_cast<size_t>(limits_.vertices) ||
      positions_.size() + positions.size() > static_cast<size_t>(limits_.vertices))
    throw InputError(scene_.path + ": more than " + std::to_string(limits_.vertices) +
                     " vertices in the scene (the limit vertices; raise it with "
                     "--limit vertices=N)");
  Geometry& g = scene_.geometry;
  const uint32_t base = static_cast<uint32_t>(positions_.size());
  const uint32_t object = extras.object == kNewObject ? new_object() : extras.object;
  positions_.insert(positions_.end(), positions.begin(), positions.end());
  if (!normals.empty()) {
    if (!any_normals_) normals_.resize(base, DVec3(0.0));
    any_normals_ = true;
    normals_.insert(normals_.end(), normals.begin(), normals.end());
  } else if (any_normals_) {
    normals_.resize(positions_.size(), DVec3(0.0));
  }
  if (!uvs.empty() || !uvs_.empty()) {
    uvs_.resize(base, Vec2(0.f));
    if (uvs.empty())
      uvs_.resize(positions_.size(), Vec2(0.f));
    else
      uvs_.insert(uvs_.end(), uvs.begin(), uvs.end());
  }
  append_padded(uvs1_, extras.uvs1, base, positions.size(), Vec2(0.f));
  append_padded(colors_, extras.colors, base, positions.size(), glm::vec4(1.f));
  append_padded(tangents_, extras.tangents, base, positions.size(), glm::vec4(0.f));
  grow(g.tri_indices, indices.size());
  grow(g.tri_material, indices.size());
  grow(g.tri_object, indices.size());
  DVec3 mesh_lo(INFINITY), mesh_hi(-INFINITY);
  for (size_t i = 0; i < indices.size(); ++i) {
    const glm::uvec3 t = indices[i];
    g.tri_indices.push_back(t + glm::uvec3(base));
    g.tri_material.push_back(materials.size() == 1 ? materials[0] : materials[i]);
    g.tri_object.push_back(object);
    for (int k = 0; k < 3; ++k) {
      mesh_lo = glm::min(mesh_lo, positions[t[k]]);
      mesh_hi = glm::max(mesh_hi, positions[t[k]]);
    }
  }
  if (!indices.empty()) {
    lo_ = glm::min(lo_, mesh_lo);
    hi_ = glm::max(hi_, mesh_hi);
    extend_object(object, mesh_lo, mesh_hi);
  }
}

void SceneBuilder::remove_duplicate_triangles() {
  Geometry& g = scene_.geometry;
  const size_t n = g.tri_indices.size();
  if (n < 2) return;
  // A triangle's corners from its smallest one on, winding kept: the same
  // triangle however its corners were listed (and whatever vertices it names).
  auto corners = [&](size_t t) {
    std::array<DVec3, 3> c{positions_[g.tri_indices[t].x], positions_[g.tri_indices[t].y],
                           positions_[g.tri_indices[t].z]};
    auto less = [](const DVec3& a, const DVec3& b) {
      return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
    };
    const int first = less(c[1], c[0]) ? (less(c[2], c[1]) ? 2 : 1) : (less(c[2], c[0]) ? 2 : 0);
    std::rotate(c.begin(), c.begin() + first, c.end());
    return c;
  };
  std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
  // In parallel: on a 1M-triangle mesh the pass is otherwise ~15 % of the load.
  tbb::parallel_for(size_t{0}, n, [&](size_t t) {
    const std::array<DVec3, 3> c = corners(t);
    uint64_t h = 1469598103934665603ull ^ g.tri_material[t];
    for (const DVec3& p : c)
      for (int k = 0; k < 3; ++k) {
        uint64_t bits;
        const double v = p[k] == 0.0 ? 0.0 : p[k];  // -0 and +0 alike
        std::memcpy(&bits, &v, sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
        h ^= h >> 29;
      }
    keyed[t] = {h, static_cast<uint32_t>(t)};
  });
  tbb::parallel_sort(keyed.begin(), keyed.end());
  std::vector<char> drop(n, 0);
  size_t dropped = 0;
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && keyed[j].first == keyed[i].first) ++j;
    // Within a run of equal hashes (in file order), each triangle equal to an
    // earlier kept one is left out: only the first of coincident copies can be
    // hit (ties go to the lower id), so the image does not change.
    for (size_t a = i; a < j; ++a) {
      const uint32_t ta = keyed[a].second;
      if (drop[ta]) continue;
      const std::array<DVec3, 3> ca = corners(ta);
      for (size_t b = a + 1; b < j; ++b) {
        const uint32_t tb = keyed[b].second;
        if (drop[tb] || g.tri_material[tb] != g.tri_material[ta] || corners(tb) != ca) continue;
        // Two media sharing a face are one interface between them
        // (render/interfaces.h), so each keeps its copy.
        if (g.tri_object[tb] != g.tri_object[ta] &&
            scene_.materials[g.tri_material[ta]].is_medium())
          continue;
        drop[tb] = 1;
        ++dropped;
      }
      if (j - i > 64) break;  // a huge run is one triangle copied: the first pass found them
    }
    i = j;
  }
  if (dropped == 0) return;
  size_t out = 0;
  for (size_t t = 0; t < n; ++t) {
    if (drop[t]) continue;
    g.tri_indices[out] = g.tri_indices[t];
    g.tri_material[out] = g.tri_material[t];
    g.tri_object[out] = g.tri_object[t];
    ++out;
  }
  g.tri_indices.resize(out);
  g.tri_material.resize(out);
  g.tri_object.resize(out);
  scene_.warnings.add(scene_.path + ": " + std::to_string(dropped) +
                      " duplicate triangle(s) left out (the same corners and material as an "
                      "earlier one, which alone can be hit)");
}

void SceneBuilder::check_ranges(DVec3 origin) {
  constexpr double kFloatMax = 3.4028234663852886e38;
  constexpr double kDropped = 1.844e18;  // the structures leave such coordinates out
  auto far = [&](DVec3 p) {
    const DVec3 d = glm::abs(p - origin);
    return std::max({d.x, d.y, d.z});
  };
  uint64_t unhittable = 0;
  for (size_t o = 0; o < object_boxes_.size(); ++o) {
    const Box& b = object_boxes_[o];
    if (!(b.lo.x <= b.hi.x)) continue;
    const double distance = std::max(far(b.lo), far(b.hi));
    if (!(distance <= kDropped))
      throw InputError(scene_.path + ": object " + std::to_string(o) + " lies " +
                       std::to_string(distance) +
                       " from the camera, beyond 1.8e18, where float coordinates cannot be "
                       "traced (the float range ends at 3.4e38)");
    const DVec3 e = b.hi - b.lo;
    // Float spacing at that distance is distance * 2^-23; an object a few
    // spacings wide cannot be hit reliably.
    if (std::max({e.x, e.y, e.z}) < distance * 0x1p-19) ++unhittable;
  }
  if (unhittable)
    scene_.warnings.add(scene_.path + ": " + std::to_string(unhittable) +
                        " object(s) so far from the camera for their size that float "
                        "precision cannot hit them reliably (move the camera or the object)");
  for (size_t i = 0; i < lights_.size(); ++i) {
    const LightSpec& l = lights_[i];
    const Color c = l.light.radiance;
    if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b))
      throw InputError(scene_.path + ": light " + std::to_string(i) +
                       ": intensity or colour is not finite as a float (beyond 3.4e38)");
    if (l.light.type != LightType::kDirectional && !(far(l.position) <= kFloatMax))
      throw InputError(scene_.path + ": light " + std::to_string(i) +
                       ": position beyond the float range (3.4e38)");
  }
}

void SceneBuilder::extend_object(uint32_t object, DVec3 lo, DVec3 hi) {
  if (object >= object_boxes_.size()) object_boxes_.resize(object + 1);
  Box& b = object_boxes_[object];
  b.lo = glm::min(b.lo, lo);
  b.hi = glm::max(b.hi, hi);
}

void SceneBuilder::framing_bounds(DVec3& lo, DVec3& hi) const {
  auto extent = [](const Box& b) { return b.hi - b.lo; };
  auto is_flat = [&](const Box& b) {
    const DVec3 e = extent(b);
    const double big = std::max({e.x, e.y, e.z}), small = std::min({e.x, e.y, e.z});
    return small < 0.01 * big;
  };
  Box rest;
  for (const Box& b : object_boxes_)
    if (b.lo.x <= b.hi.x && !is_flat(b)) {
      rest.lo = glm::min(rest.lo, b.lo);
      rest.hi = glm::max(rest.hi, b.hi);
    }
  if (!(rest.lo.x <= rest.hi.x)) {  // nothing but flat objects: frame them all
    lo = lo_;
    hi = hi_;
    return;
  }
  const DVec3 re = extent(rest);
  const double rest_size = std::max({re.x, re.y, re.z});
  for (const Box& b : object_boxes_) {
    if (!(b.lo.x <= b.hi.x) || !is_flat(b)) continue;
    const DVec3 e = extent(b);
    if (std::max({e.x, e.y, e.z}) > 10.0 * rest_size) continue;
    rest.lo = glm::min(rest.lo, b.lo);
    rest.hi = glm::max(rest.hi, b.hi);
  }
  lo = rest.lo;
  hi = rest.hi;
}

void SceneBuilder::add_sphere(DVec3 centre, double radius, uint32_t material) {
  reserve_primitives(1);
  Geometry& g = scene_.geometry;
  sphere_centres_.push_back(centre);
  g.sphere_radius.push_back(static_cast<float>(radius));
  g.sphere_material.push_back(material);
  const uint32_t object = new_object();
  g.sphere_object.push_back(object);
  lo_ = glm::min(lo_, centre - radius);
  hi_ = glm::max(hi_, centre + radius);
  extend_object(object, centre - radius, centre + radius);
}

void SceneBuilder::add_quadric(const std::array<double, 10>& coef, const DMat4& local_to_world,
                               DVec3 clip_lo, DVec3 clip_hi, double radial_limit2,
                               uint32_t material, uint32_t object) {
  reserve_primitives(1);
  quadrics_.push_back({coef, local_to_world, clip_lo, clip_hi, radial_limit2, material, object});
  Quadric q = make_quadric(coef, local_to_world, clip_lo, clip_hi, radial_limit2);
  if (q.bounded()) {
    for (int i = 0; i < 8; ++i) {
      DVec3 c{i & 1 ? clip_hi.x : clip_lo.x, i & 2 ? clip_hi.y : clip_lo.y,
              i & 4 ? clip_hi.z : clip_lo.z};
      DVec3 w = DVec3(local_to_world * glm::dvec4(c, 1.0));
      lo_ = glm::min(lo_, w);
      hi_ = glm::max(hi_, w);
      extend_object(object, w, w);
    }
  }
}

void SceneBuilder::add_plane(DVec3 point, DVec3 normal, uint32_t material) {
  reserve_primitives(1);
  Geometry& g = scene_.geometry;
  plane_points_.push_back(point);
  g.plane_normal.push_back(Vec3(glm::normalize(normal)));
  g.plane_material.push_back(material);
  g.plane_object.push_back(new_object());
}

void SceneBuilder::bounds(DVec3& lo, DVec3& hi) const {
  lo = lo_;
  hi = hi_;
}

CameraSpec SceneBuilder::default_camera() const {
  CameraSpec c;
  DVec3 lo, hi;
  framing_bounds(lo, hi);
  if (!(lo.x <= hi.x)) lo = hi = DVec3(0.0);
  DVec3 centre = 0.5 * (lo + hi);
  double r = 0.5 * glm::length(hi - lo);
  if (!(r > 0)) r = 1.0;
  c.fov_y_deg = 45.0;
  double dist = r / std::sin(22.5 * kPi / 180.0);
  c.eye = centre + dist * glm::normalize(DVec3(0.3, 0.3, 1.0));
  c.look_at = centre;
  c.up = DVec3(0.0, 1.0, 0.0);
  return c;
}

LightSpec SceneBuilder::default_light() const {
  DVec3 lo = lo_, hi = hi_;
  if (!(lo.x <= hi.x)) lo = hi = DVec3(0.0);
  double r = 0.5 * glm::length(hi - lo);
  if (!(r > 0)) r = 1.0;
  LightSpec l;
  l.light.type = LightType::kPoint;
  l.position = 0.5 * (lo + hi) + r * DVec3(0.4, 1.2, 0.6);
  return l;
}

Scene SceneBuilder::finish() {
  Geometry& g = scene_.geometry;
  const CameraSpec cam = camera_ ? *camera_ : default_camera();
  const DVec3 origin = floating_origin_ ? cam.eye : DVec3(0.0);
  scene_.origin = origin;
  check_ranges(origin);
  remove_duplicate_triangles();
  for (const auto& [kind, w] : repeated_)
    scene_.warnings.add(w.count == 1
                            ? w.first
                            : w.first + " (and " + std::to_string(w.count - 1) + " more like it)");
  // The same line from every copy of an included file is said once, counted.
  {
    std::vector<std::string>& all = scene_.warnings.messages;
    std::unordered_map<std::string, size_t> seen;  // message -> times
    std::vector<std::string> once;
    for (std::string& m : all)
      if (seen[m]++ == 0) once.push_back(m);
    for (std::string& m : once)
      if (const size_t n = seen[m]; n > 1) m += " (" + std::to_string(n) + " times)";
    all = std::move(once);
  }

  DVec3 forward = cam.look_at - cam.eye;
  if (!(glm::length(forward) > 0))
    throw InputError(scene_.path + ": /camera: eye and look_at coincide");
  forward = glm::normalize(forward);
  DVec3 right = glm::cross(forward, cam.up);
  if (!(glm::length(right) > 1e-9 * glm::length(cam.up)))
    throw InputError(scene_.path + ": /camera/up: parallel to the view direction");
  right = glm::normalize(right);
  DVec3 up = glm::cross(right, forward);
  Camera& c = scene_.camera;
  c.type = cam.type;
  c.eye = Vec3(cam.eye - origin);
  c.forward = Vec3(forward);
  c.right = Vec3(right);
  c.up = Vec3(up);
  c.fov_y_deg = static_cast<float>(cam.fov_y_deg);
  c.ortho_height = static_cast<float>(cam.ortho_height);

  // One spare element of capacity: Embree reads each vertex as 16 bytes, so the
  // buffer it shares must stay readable 4 bytes past the last vertex.
  g.positions.reserve(positions_.size() + 1);
  g.positions.resize(positions_.size());
  for (size_t i = 0; i < positions_.size(); ++i) g.positions[i] = Vec3(positions_[i] - origin);
  if (any_normals_) {
    normals_.resize(positions_.size(), DVec3(0.0));
    g.vertex_normals.resize(normals_.size());
    for (size_t i = 0; i < normals_.size(); ++i) {
      double len = glm::length(normals_[i]);
      g.vertex_normals[i] = len > 0 ? Vec3(normals_[i] / len) : Vec3(0.f);
    }
  }
  if (!uvs_.empty()) {
    uvs_.resize(positions_.size(), Vec2(0.f));
    g.vertex_uvs = uvs_;
  }
  if (!uvs1_.empty()) {
    uvs1_.resize(positions_.size(), Vec2(0.f));
    g.vertex_uvs1 = std::move(uvs1_);
  }
  if (!colors_.empty()) {
    colors_.resize(positions_.size(), glm::vec4(1.f));
    g.vertex_colors = std::move(colors_);
  }
  if (!tangents_.empty()) {
    tangents_.resize(positions_.size(), glm::vec4(0.f));
    g.vertex_tangents = std::move(tangents_);
  }
  g.sphere_centre.resize(sphere_centres_.size());
  for (size_t i = 0; i < sphere_centres_.size(); ++i)
    g.sphere_centre[i] = Vec3(sphere_centres_[i] - origin);
  g.plane_point.resize(plane_points_.size());
  for (size_t i = 0; i < plane_points_.size(); ++i)
    g.plane_point[i] = Vec3(plane_points_[i] - origin);

  const DMat4 rebase = glm::translate(DMat4(1.0), -origin);
  for (const StagedQuadric& s : quadrics_) {
    DMat4 l2w = rebase * s.local_to_world;
    Quadric q = make_quadric(s.coef, l2w, s.lo, s.hi, s.radial);
    if (q.bounded()) {
      g.quadrics.push_back(q);
      g.quadric_box.push_back(quadric_bounds(q, l2w));
      g.quadric_material.push_back(s.material);
      g.quadric_object.push_back(s.object);
    } else {
      g.open_quadrics.push_back(q);
      g.open_quadric_material.push_back(s.material);
      g.open_quadric_object.push_back(s.object);
    }
  }

  if (default_lights_) {
    const CameraSpec view = cam;
    DVec3 lo, hi;
    framing_bounds(lo, hi);
    if (!(lo.x <= hi.x)) lo = hi = DVec3(0.0);
    const DVec3 centre = 0.5 * (lo + hi);
    const double r = std::max(0.5 * glm::length(hi - lo), 1e-6);
    // Unattenuated, so the look does not depend on the scene's units: 0.55 from
    // the eye and 0.65 from the key sum to about 1 on a surface facing both.
    LightSpec head;
    head.light.type = LightType::kPoint;
    head.light.radiance = Color(0.55f);
    head.position = view.eye;
    const DVec3 back = DVec3(-forward), side = DVec3(-right), lift = up;
    LightSpec key;
    key.light.type = LightType::kPoint;
    key.light.radiance = Color(0.65f);
    key.position = centre + 2.5 * r * glm::normalize(0.6 * side + 1.0 * lift + 0.8 * back);
    lights_.push_back(head);
    lights_.push_back(key);
    if (max_component(scene_.settings.ambient) == 0.f) scene_.settings.ambient = Color(0.1f);
    // A mid-grey surround rather than black, as glTF viewers show: what mirrors
    // and metals reflect where the scene has nothing.
    if (max_component(scene_.settings.background) == 0.f) scene_.settings.background = Color(0.18f);
    scene_.settings.default_lights = true;
  }

  for (const LightSpec& ls : lights_) {
    Light l = ls.light;
    l.position = Vec3(ls.position - origin);
    double len = glm::length(ls.direction);
    l.direction = len > 0 ? Vec3(ls.direction / len) : Vec3(0.f, -1.f, 0.f);
    scene_.lights.push_back(l);
  }
  return std::move(scene_);
}

}  // namespace whitted
