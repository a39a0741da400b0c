#include "render/fingerprint.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <span>
#include <type_traits>
#include <vector>

namespace whitted {

namespace {

/// FNV-1a, 64 bits, fed value by value (never whole structs, whose padding is
/// indeterminate), so the fingerprint is the same on every run of the same input.
class Hasher {
 public:
  void bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ull;
  }
  template <class T>
  requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  void operator()(T v) { bytes(&v, sizeof v); }
  void operator()(const std::string& s) {
    (*this)(s.size());
    bytes(s.data(), s.size());
  }
  template <glm::length_t N, class T>
  void operator()(const glm::vec<N, T>& v) {
    for (glm::length_t i = 0; i < N; ++i) (*this)(v[i]);
  }
  template <glm::length_t C, glm::length_t R, class T>
  void operator()(const glm::mat<C, R, T>& m) {
    for (glm::length_t i = 0; i < C; ++i) (*this)(m[i]);
  }
  void operator()(const Aabb& b) {
    (*this)(b.lo);
    (*this)(b.hi);
  }
  void operator()(const Quadric& q) {
    for (double c : q.coef) (*this)(c);
    (*this)(q.world_to_local);
    (*this)(q.normal_to_world);
    (*this)(q.clip_lo);
    (*this)(q.clip_hi);
    (*this)(q.radial_limit2);
  }
  template <class T>
  void operator()(const std::vector<T>& v) {
    (*this)(v.size());
    for (const T& x : v) (*this)(x);
  }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ull;
};

void hash_file(Hasher& h, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h.bytes(buf.data(), static_cast<size_t>(in.gcount()));
  }
}

}  // namespace

uint64_t render_fingerprint(const Scene& scene, const RenderOptions& options) {
  Hasher h;
  const Geometry& g = scene.geometry;
  h(g.positions);
  h(g.vertex_normals);
  h(g.vertex_uvs);
  h(g.vertex_uvs1);
  h(g.vertex_colors);
  h(g.vertex_tangents);
  h(g.tri_indices);
  h(g.tri_material);
  h(g.tri_object);
  h(g.sphere_centre);
  h(g.sphere_radius);
  h(g.sphere_material);
  h(g.sphere_object);
  h(g.quadrics);
  h(g.quadric_box);
  h(g.quadric_material);
  h(g.quadric_object);
  h(g.plane_point);
  h(g.plane_normal);
  h(g.plane_material);
  h(g.plane_object);
  h(g.open_quadrics);
  h(g.open_quadric_material);
  h(g.open_quadric_object);
  h(g.numerics);
  for (const Material& m : scene.materials) {
    h(m.ambient);
    h(m.diffuse);
    h(m.specular);
    h(m.shininess);
    h(m.reflective);
    h(m.transmissive);
    h(m.ior);
    h(m.fresnel);
    h(m.thin_walled);
    h(m.absorption);
    h(m.priority);
    h(m.specular_model);
    h(m.diffuse_texture);
    h(m.emission);
    h(m.emission_texture);
    h(m.normal_texture);
    h(m.normal_scale);
    h(m.alpha_mode);
    h(m.alpha);
    h(m.alpha_cutoff);
    h(m.alpha_from_diffuse_texture);
    h(m.alpha_texture);
    h(m.double_sided);
    h(m.pbr.has_value());
    if (m.pbr) {
      const PbrParams& p = *m.pbr;
      h(p.base_color);
      h(p.metallic);
      h(p.roughness);
      h(p.transmission);
      h(p.ior);
      h(p.thickness);
      h(p.attenuation_color);
      h(p.attenuation_distance);
      h(p.metallic_roughness_texture);
      h(p.transmission_texture);
    }
  }
  for (const Texture& t : scene.textures) {
    h(t.kind);
    h(t.file);
    if (t.embedded) h(*t.embedded);
    if (!t.file.empty()) hash_file(h, t.file);  // an edited image changes the render
    h(t.wrap_s);
    h(t.wrap_t);
    h(t.filter);
    h(t.mipmap);
    h(t.srgb);
    h(t.uv_matrix);
    h(t.flip_v);
    h(t.uv_set);
    h(t.checker_a);
    h(t.checker_b);
    h(t.checker_size);
    h(t.checker_space);
  }
  for (const Light& l : scene.lights) {
    h(l.type);
    h(l.position);
    h(l.direction);
    h(l.radiance);
    h(l.attenuation);
    h(l.cos_inner);
    h(l.cos_outer);
    h(l.spot_falloff);
    h(l.range);
  }
  const Camera& c = scene.camera;
  h(c.type);
  h(c.eye);
  h(c.forward);
  h(c.right);
  h(c.up);
  h(c.fov_y_deg);
  h(c.ortho_height);
  const RenderSettings& s = scene.settings;
  h(s.max_depth);
  h(s.min_contribution);
  h(s.max_rays_per_sample);
  h(s.spp);
  h(s.background);
  h(s.ambient);
  h(s.transmissive_shadows);
  h(s.fog.mode);
  h(s.fog.start);
  h(s.fog.end);
  h(s.fog.density);
  h(s.fog.base);
  h(s.fog.falloff);
  h(s.fog.color);
  h(s.error_color);
  h(s.spd_ray_tree);
  h(s.environment.texture);
  h(s.environment.rotation_deg);
  h(s.environment.intensity);
  h(scene.image.width);
  h(scene.image.height);
  h(scene.origin);

  h(options.accel);
  h(options.accel_options.describe());
  h(options.cost);
  h(options.seed);
  h(options.tile_size);
  h(options.aa);
  h(options.adaptive.threshold);
  h(options.adaptive.depth);
  for (bool on : options.plan.enabled) h(on);
  return h.value();
}

std::string fingerprint_hex(uint64_t fingerprint) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fingerprint));
  return buf;
}

}  // namespace whitted
