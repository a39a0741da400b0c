#include "render/whitted_integrator.h"

#include "geometry/offset.h"
#include "render/fog.h"
#include "render/optics.h"

namespace whitted {

namespace {

/// Colour x intensity x distance falloff x spot cone of `light` at point p;
/// sets the unit direction towards the light and its distance.
Color light_arriving(const Light& light, Vec3 p, Vec3& to_light, float& dist) {
  if (light.type == LightType::kDirectional) {
    to_light = -light.direction;
    dist = kInfinity;
    return light.radiance;
  }
  Vec3 d = light.position - p;
  dist = glm::length(d);
  if (!(dist > 0.f)) return Color(0.f);
  to_light = d / dist;
  const Vec3 a = light.attenuation;
  Color L = light.radiance / (a.x + a.y * dist + a.z * dist * dist);
  if (light.type == LightType::kSpot) {
    float cos_theta = glm::dot(-to_light, light.direction);
    float lo = light.cos_outer, hi = light.cos_inner;
    float s;
    if (light.spot_falloff == SpotFalloff::kLinearSquared) {
      float x = std::clamp((cos_theta - lo) / std::max(1e-3f, hi - lo), 0.f, 1.f);
      s = x * x;
    } else if (hi <= lo) {
      s = cos_theta >= lo ? 1.f : 0.f;
    } else {
      float x = std::clamp((cos_theta - lo) / (hi - lo), 0.f, 1.f);
      s = x * x * (3.f - 2.f * x);
    }
    L *= s;
  }
  if (light.range < kInfinity) {
    const float q = dist / light.range;
    L *= std::clamp(1.f - q * q * q * q, 0.f, 1.f);
  }
  return L;
}

/// The share of light left after `length` in a medium absorbing `sigma` per
/// unit, channel by channel: a channel that does not absorb keeps everything
/// even over an infinite length, and a segment of no length keeps everything
/// even where sigma is infinite (a glTF attenuation distance of 1e-38), so
/// inf x 0 never makes a NaN.
Color beer_lambert(Color sigma, float length) {
  Color kept(1.f);
  if (!(length > 0.f)) return kept;
  for (int c = 0; c < 3; ++c)
    if (sigma[c] > 0.f) kept[c] = std::exp(-sigma[c] * length);
  return kept;
}

}  // namespace

template <bool kCount>
WhittedIntegrator<kCount>::WhittedIntegrator(const Scene& scene,
                                             const SceneIntersector& intersector,
                                             const RenderPlan& plan, const TextureSampler* textures,
                                             float pixel_spread)
    : scene_(scene),
      intersector_(intersector),
      plan_(plan),
      textures_(textures),
      numerics_(intersector.geometry().numerics),
      resolver_(intersector, scene.materials, plan.interfaces),
      fog_base_(static_cast<float>(scene.settings.fog.base - scene.origin.y)),
      spawn_tmin_(whitted::spawn_tmin(numerics_)) {
  if (scene.camera.type == CameraType::kPerspective)
    cone_angle_ = pixel_spread;
  else
    cone_width_ = pixel_spread;
  walk_ =
      plan.has_fog || !plan.switches.on(Skip::kFog) || (plan.interfaces && resolver_.any_overlap());
  if (scene.camera.type == CameraType::kPerspective && plan.has_transmissive)
    camera_media_ = media_at(intersector, scene.materials, scene.camera.eye);
  const bool vertex_colors = !intersector.geometry().vertex_colors.empty();
  for (const Material& m : scene.materials) {
    any_cutout_ = any_cutout_ || m.has_cutout();
    any_see_through_ = any_see_through_ || m.has_cutout() || !m.double_sided;
    base_.push_back(ShadingCoefficients::of(m));
    const bool maps =
        m.diffuse_texture >= 0 || m.emission_texture >= 0 || m.normal_texture >= 0 ||
        (m.pbr && (m.pbr->metallic_roughness_texture >= 0 || m.pbr->transmission_texture >= 0));
    varies_.push_back((maps && textures) || vertex_colors);
  }
}

template <bool kCount>
glm::vec4 WhittedIntegrator<kCount>::texture_at(int32_t index, const Ray& ray, const Hit& hit,
                                                const SurfaceInfo& s, float travelled) const {
  const Texture& t = scene_.textures[static_cast<size_t>(index)];
  const TexCoord tc = intersector_.geometry().texcoord(hit, s, t.uv_set);
  const float length = travelled + hit.t * glm::length(ray.dir);
  // The cone's cross-section, stretched by the slant of the surface (capped at 8x).
  const float cos_theta = std::abs(glm::dot(glm::normalize(ray.dir), s.n_outward));
  const float footprint = (cone_width_ + cone_angle_ * length) / std::max(cos_theta, 0.125f);
  const DVec3 world = DVec3(s.p) + scene_.origin;
  return textures_->lookup_rgba(static_cast<uint32_t>(index), tc.uv, footprint * tc.uv_per_length,
                                world);
}

template <bool kCount>
ShadingCoefficients WhittedIntegrator<kCount>::coefficients_at(const Material& m, const Ray& ray,
                                                               const Hit& hit, SurfaceInfo& s,
                                                               float travelled, Color& emission,
                                                               Color* albedo) const {
  emission = m.emission;
  const Geometry& g = intersector_.geometry();
  const bool textured = textures_ != nullptr;
  if (m.emission_texture >= 0 && textured && m.is_emissive())
    emission *= Color(texture_at(m.emission_texture, ray, hit, s, travelled));
  if (m.normal_texture >= 0 && textured) {
    Vec3 t;
    float sign;
    const int uv_set = scene_.textures[static_cast<size_t>(m.normal_texture)].uv_set;
    if (g.tangent_frame(hit, s.n_shading, uv_set, t, sign)) {
      const glm::vec4 tex = texture_at(m.normal_texture, ray, hit, s, travelled);
      const Vec3 b = glm::cross(s.n_shading, t) * sign;
      const Vec3 local((2.f * tex.r - 1.f) * m.normal_scale, (2.f * tex.g - 1.f) * m.normal_scale,
                       2.f * tex.b - 1.f);
      const Vec3 n = t * local.x + b * local.y + s.n_shading * local.z;
      const float len = glm::length(n);
      // A map may not turn the normal to the far side of the surface.
      if (len > 0.f && std::isfinite(len) && glm::dot(n, s.n_outward) > 0.f) s.n_shading = n / len;
    }
  }
  const bool has_colors = !g.vertex_colors.empty() && g.kind(hit.prim) == PrimKind::kTriangle;
  const bool base_texture = m.diffuse_texture >= 0 && textured;
  if (m.pbr) {
    const PbrParams& base = *m.pbr;
    if (!base_texture && !has_colors && base.metallic_roughness_texture < 0 &&
        base.transmission_texture < 0) {
      if (albedo) *albedo = base.base_color;
      return ShadingCoefficients::of(m);
    }
    PbrParams p = base;
    if (base_texture) p.base_color *= Color(texture_at(m.diffuse_texture, ray, hit, s, travelled));
    if (has_colors) p.base_color *= Color(g.vertex_color(hit));
    if (albedo) *albedo = p.base_color;
    if (base.metallic_roughness_texture >= 0 && textured) {
      const glm::vec4 mr = texture_at(base.metallic_roughness_texture, ray, hit, s, travelled);
      p.roughness *= mr.g;
      p.metallic *= mr.b;
    }
    if (base.transmission_texture >= 0 && textured)
      p.transmission *= texture_at(base.transmission_texture, ray, hit, s, travelled).r;
    return pbr_shading(p);
  }
  ShadingCoefficients c = ShadingCoefficients::of(m);
  if (base_texture) {
    const Color tex(texture_at(m.diffuse_texture, ray, hit, s, travelled));
    c.diffuse *= tex;
    c.ambient *= tex;
  }
  if (has_colors) {
    const Color vc(g.vertex_color(hit));
    c.diffuse *= vc;
    c.ambient *= vc;
  }
  if (albedo) *albedo = c.diffuse;
  return c;
}

template <bool kCount>
float WhittedIntegrator<kCount>::coverage_at(const Material& m, const Ray& ray, const Hit& hit,
                                             const SurfaceInfo& s, float travelled) const {
  float a = m.alpha;
  if (textures_) {
    if (m.alpha_from_diffuse_texture && m.diffuse_texture >= 0)
      a *= texture_at(m.diffuse_texture, ray, hit, s, travelled).a;
    if (m.alpha_texture >= 0) a *= texture_at(m.alpha_texture, ray, hit, s, travelled).r;
  }
  const Geometry& g = intersector_.geometry();
  if (!g.vertex_colors.empty()) a *= g.vertex_color(hit).a;
  return std::clamp(a, 0.f, 1.f);
}

template <bool kCount>
Color WhittedIntegrator<kCount>::miss(const Ray& ray) const {
  const RenderSettings::Environment& env = scene_.settings.environment;
  if (env.texture < 0 || !textures_) return scene_.settings.background;
  const Vec3 d = glm::normalize(ray.dir);
  const float u = 0.5f + std::atan2(d.x, -d.z) / (2.f * kPi) + env.rotation_deg / 360.f;
  const float v = std::acos(std::clamp(d.y, -1.f, 1.f)) / kPi;
  // One sample's cone across the image's width of 2 pi radians (orthographic: the finest level).
  const float width = cone_angle_ / (2.f * kPi);
  return env.intensity * Color(textures_->lookup_rgba(static_cast<uint32_t>(env.texture),
                                                      Vec2(u, v), width, DVec3(0.0)));
}

template <bool kCount>
Color WhittedIntegrator<kCount>::trace_camera(const Ray& ray, TraceContext& ctx) const {
  Hit hit{ray.tmax};
  const bool found = intersect(ray, hit, ctx);
  return shade_camera(ray, hit, found, ctx);
}

template <bool kCount>
Color WhittedIntegrator<kCount>::shade_camera(const Ray& ray, const Hit& hit, bool found,
                                              TraceContext& ctx) const {
  ctx.counters.count(RayKind::kCamera);
  ctx.counters.reached(1);
  ctx.rays_left = scene_.settings.max_rays_per_sample;
  ctx.over_budget = false;
  Color c(0.f);
  if (walk_ || camera_media_.size() > 0) {
    c = walk(ray, hit, found, 1, Color(1.f), 0.f, camera_media_, true, ctx);
  } else if (any_see_through_) {
    c = shade_layers(ray, hit, found, 1, Color(1.f), 0.f, {}, true, ctx);
  } else {
    if (!found) return miss(ray);
    ++ctx.counters.camera_hits;
    c = shade(ray, hit, 1, Color(1.f), 0.f, MediumStack{}, ctx);
  }
  ctx.counters.samples_cut += ctx.over_budget;
  return c;
}

template <bool kCount>
Color WhittedIntegrator<kCount>::trace(const Ray& ray, int depth, Color weight, float travelled,
                                       const MediumStack& media, TraceContext& ctx) const {
  Hit hit{ray.tmax};
  const bool found = intersect(ray, hit, ctx);
  if (walk_) return walk(ray, hit, found, depth, weight, travelled, media, false, ctx);
  if (any_see_through_)
    return shade_layers(ray, hit, found, depth, weight, travelled, media, false, ctx);
  // Inside an absorbing medium the segment to the next surface is attenuated (Beer-Lambert).
  Color absorbed(1.f);
  if (media.size() > 0) {
    const Color sigma = scene_.materials[media.current_material()].absorption;
    if (max_component(sigma) > 0.f) {
      if (!found) return Color(0.f);  // an open mesh: the ray never leaves the medium
      absorbed = beer_lambert(sigma, hit.t * glm::length(ray.dir));
    }
  }
  if (!found) return miss(ray);
  return absorbed * shade(ray, hit, depth, weight * absorbed, travelled, media, ctx);
}

template <bool kCount>
Color WhittedIntegrator<kCount>::shade_layers(const Ray& ray, Hit hit, bool found, int depth,
                                              Color weight, float travelled,
                                              const MediumStack& media, bool cull_back,
                                              TraceContext& ctx) const {
  const Color sigma =
      media.size() > 0 ? scene_.materials[media.current_material()].absorption : Color(0.f);
  const bool absorbing = max_component(sigma) > 0.f;
  Color out(0.f), through(1.f);  // what the passed layers let on
  Ray r = ray;
  bool counted = false;
  // A bounded number of layers: beyond them the surface counts as opaque.
  for (int layer = 0; found; ++layer) {
    const Color absorbed =
        absorbing ? beer_lambert(sigma, hit.t * glm::length(ray.dir)) : Color(1.f);
    const SurfaceInfo s = intersector_.geometry().surface(ray, hit);
    const Material& m = scene_.materials[s.material];
    float a = 1.f;
    if (cull_back && !m.double_sided && glm::dot(ray.dir, s.n_outward) > 0.f)
      a = 0.f;
    else if (m.has_cutout() && layer < 64) {
      a = coverage_at(m, ray, hit, s, travelled);
      if (m.alpha_mode == AlphaMode::kMask) a = a >= m.alpha_cutoff ? 1.f : 0.f;
    }
    if (a > 0.f) {
      if (depth == 1 && !counted) ++ctx.counters.camera_hits;
      counted = true;
      const Color w = through * a * absorbed;
      out += w * shade(ray, hit, depth, weight * w, travelled, media, ctx);
      if (a >= 1.f) return out;
      through *= 1.f - a;
    }
    r.tmin = hit.t;  // on past this surface, along the same ray
    hit = Hit{ray.tmax};
    found = intersect(r, hit, ctx);
  }
  if (absorbing) return out;  // an open mesh: the ray never leaves the medium
  return out + through * miss(ray);
}

template <bool kCount>
Color WhittedIntegrator<kCount>::walk(const Ray& ray, Hit hit, bool found, int depth, Color weight,
                                      float travelled, MediumStack media, bool cull_back,
                                      TraceContext& ctx) const {
  // A false hit never changes the medium the ray travels in, so one medium
  // holds for the whole walk: absorbed from the origin inside it, fogged in air.
  const Color sigma =
      media.size() > 0 ? scene_.materials[media.current_material()].absorption : Color(0.f);
  const bool absorbing = max_component(sigma) > 0.f;
  const bool fogged = plan_.has_fog && media.current_object() == kAir;
  const RenderSettings::Fog& fog = scene_.settings.fog;
  const float len = glm::length(ray.dir);
  Color out(0.f), through(1.f);  // what the passed layers and the fog let on
  float fog_kept = 1.f;          // the fog's share kept from the origin to the last layer
  Ray r = ray;
  bool counted = false;
  for (int layer = 0;; ++layer) {
    if (fogged) {
      // Measured from the origin, so that a segment cut by passed layers keeps
      // the same share as one that is not (linear fog is not multiplicative).
      const float kept =
          fog_keep(fog, fog_base_, ray.org, ray.dir / len, found ? hit.t * len : kInfinity);
      const float f = fog_kept > 0.f ? std::min(kept / fog_kept, 1.f) : 0.f;
      out += through * (1.f - f) * fog.color;
      through *= f;
      fog_kept = kept;
    }
    if (!found) return absorbing ? out : out + through * miss(ray);  // open mesh: never leaves
    const Color absorbed = absorbing ? beer_lambert(sigma, hit.t * len) : Color(1.f);
    const Material& m = scene_.materials[intersector_.geometry().material_of(hit.prim)];
    // Beyond 64 layers a surface counts as opaque, as in shade_layers.
    const bool medium = plan_.interfaces && m.is_medium() && layer < 64 &&
                        resolver_.overlaps(intersector_.geometry().object_of(hit.prim));
    const bool cutout = m.has_cutout() && layer < 64;
    if (!medium && !cutout && (!cull_back || m.double_sided)) {
      // The common case: a surface shaded whole (its surface computed once, in shade).
      if (depth == 1 && !counted) ++ctx.counters.camera_hits;
      const Color w = through * absorbed;
      return out + w * shade(ray, hit, depth, weight * w, travelled, media, ctx);
    }
    const SurfaceInfo s = intersector_.geometry().surface(r, hit);
    float a = 1.f;
    if (cull_back && !m.double_sided && glm::dot(ray.dir, s.n_outward) > 0.f) {
      a = 0.f;
    } else if (cutout) {
      a = coverage_at(m, ray, hit, s, travelled);
      if (m.alpha_mode == AlphaMode::kMask) a = a >= m.alpha_cutoff ? 1.f : 0.f;
    }
    float t_next = hit.t;  // where the walk goes on from, past what it passed here
    if (a > 0.f && medium) {
      const Crossing c = resolver_.resolve(r, hit, s, media, &ctx.counters.interface_queries);
      if (c.real) {
        if (depth == 1 && !counted) ++ctx.counters.camera_hits;
        const Color w = through * absorbed;
        return out + w * shade(ray, c.hit, depth, weight * w, travelled, media, ctx, &c);
      }
      // No interface: on through the lower-priority medium, as if missed.
      ++ctx.counters.false_hits;
      media = c.after;
      t_next = c.t_far;
    } else if (a > 0.f) {
      if (depth == 1 && !counted) ++ctx.counters.camera_hits;
      counted = true;
      const Color w = through * a * absorbed;
      out += w * shade(ray, hit, depth, weight * w, travelled, media, ctx);
      if (a >= 1.f) return out;
      through *= 1.f - a;
    }
    r.tmin = t_next;  // on past this surface, along the same ray
    hit = Hit{ray.tmax};
    found = intersect(r, hit, ctx);
  }
}

template <bool kCount>
bool WhittedIntegrator<kCount>::shadow_occluded(const Ray& ray, size_t light,
                                                TraceContext& ctx) const {
  // The cost image measures traversals, so it never takes the cache's shortcut.
  if (kCount || !ctx.shadow_cache || light >= ShadowCache::kLights) return occluded(ray, ctx);
  uint32_t& cached = ctx.shadow_cache->occluder[light];
  if (cached != kNoPrimitive && intersector_.occludes(cached, ray)) {
    ++ctx.counters.shadow_cache_hits;
    return true;
  }
  uint32_t by = kNoPrimitive;
  if (!intersector_.occluded_by(ray, by)) return false;
  if (by != kNoPrimitive) cached = by;
  return true;
}

template <bool kCount>
Color WhittedIntegrator<kCount>::transmittance(Vec3 origin, Vec3 dir, float dist, size_t light,
                                               const MediumStack& media, TraceContext& ctx) const {
  ctx.counters.count(RayKind::kShadow);
  Ray r{origin, dir, spawn_tmin(), dist};
  const bool transmissive = scene_.settings.transmissive_shadows;
  if (!transmissive && !any_cutout_)
    return shadow_occluded(r, light, ctx) ? Color(0.f) : Color(1.f);
  const Geometry& g = intersector_.geometry();
  if (!transmissive) {
    // Any hit first: only when it lands on a cut-out surface is the ray walked.
    uint32_t by = kNoPrimitive;
    const bool blocked = kCount ? occluded(r, ctx) : intersector_.occluded_by(r, by);
    if (!blocked) return Color(1.f);
    if (by != kNoPrimitive && !scene_.materials[g.material_of(by)].has_cutout()) return Color(0.f);
  }
  // Walk through transmissive occluders, attenuating by each interface's kt
  // and by the media between them (Beer-Lambert), and through cut-outs
  // (blended: by 1 - alpha). Media are tracked as for camera rays: a surface
  // that is no interface (a lower-priority medium inside a higher one) passes.
  Color T(1.f);
  MediumStack inside = media;
  // Beer-Lambert over a segment that ends at `t` along r: from r's origin, as a
  // false hit changes neither the ray nor the medium it travels in.
  auto absorb = [&](float t) {
    if (!transmissive || inside.size() == 0) return;
    const Color sigma = scene_.materials[inside.current_material()].absorption;
    if (max_component(sigma) > 0.f) T *= beer_lambert(sigma, t);
  };
  for (int crossings = 0; crossings < 64; ++crossings) {
    Hit hit{r.tmax};
    if (!intersect(r, hit, ctx)) {
      absorb(r.tmax);
      return T;
    }
    SurfaceInfo s = g.surface(r, hit);
    const Material& m = scene_.materials[s.material];
    bool passes = false;
    if (m.has_cutout()) {
      const float a = coverage_at(m, r, hit, s, 0.f);
      if (m.alpha_mode == AlphaMode::kMask) {
        passes = a < m.alpha_cutoff;
      } else if (a < 1.f) {
        T *= 1.f - a;
        passes = true;
      }
    }
    if (!passes) {
      if (!transmissive || !m.is_transmissive()) return Color(0.f);
      if (m.is_medium()) {
        const Crossing c = resolver_.resolve(r, hit, s, inside, &ctx.counters.interface_queries);
        const Material& at = scene_.materials[c.surface.material];
        if (!at.is_transmissive()) return Color(0.f);  // an opaque surface at the same place
        if (!c.real) {
          inside = c.after;
          r.tmin = c.t_far;
          continue;
        }
        absorb(c.hit.t);
        inside = c.after;
        T *= at.transmissive;
        s = c.surface;
      } else {
        absorb(hit.t);
        T *= m.transmissive;
      }
    } else {
      absorb(hit.t);
    }
    if (max_component(T) <= 0.f) return Color(0.f);
    Vec3 o = spawn_origin(s, s.n_outward, dir);
    float travelled = glm::length(o - r.org);
    r = Ray{o, dir, spawn_tmin(), r.tmax - travelled};
    if (!(r.tmax > 0.f)) return T;
  }
  return Color(0.f);
}

template <bool kCount>
void WhittedIntegrator<kCount>::spawn(Vec3 origin, Vec3 dir, RayKind kind, int depth, Color k,
                                      Color weight, float travelled, const MediumStack& media,
                                      TraceContext& ctx, Color& out) const {
  // Callers decide whether a ray is spawned at all (k > 0, or the SPD ray tree).
  const Color w = weight * k;
  if (max_component(w) < scene_.settings.min_contribution) return;
  if (ctx.rays_left <= 0) {  // the sample's budget is spent: cut like a small contribution
    ctx.over_budget = true;
    return;
  }
  --ctx.rays_left;
  ctx.counters.count(kind);
  ctx.counters.reached(depth + 1);
  out += k * trace(Ray{origin, dir, spawn_tmin(), kInfinity}, depth + 1, w, travelled, media, ctx);
}

template <bool kCount>
Color WhittedIntegrator<kCount>::shade(const Ray& ray, const Hit& hit, int depth, Color weight,
                                       float travelled, const MediumStack& media, TraceContext& ctx,
                                       const Crossing* crossing) const {
  // At a coincident interface the surface's error bound covers both surfaces,
  // so every ray spawned here starts past the two.
  SurfaceInfo s = crossing ? crossing->surface : intersector_.geometry().surface(ray, hit);
  const Material& mat = scene_.materials[s.material];
  FirstHit* first = depth == 1 && ctx.first_hit && !ctx.first_hit->hit ? ctx.first_hit : nullptr;
  // Most materials are the same at every hit: their coefficients are read, not copied.
  Color emission = mat.emission;
  Color albedo = mat.pbr ? mat.pbr->base_color : mat.diffuse;
  ShadingCoefficients varied;
  const bool varies = varies_[s.material];
  if (varies)
    varied = coefficients_at(mat, ray, hit, s, travelled, emission, first ? &albedo : nullptr);
  const ShadingCoefficients& m = varies ? varied : base_[s.material];
  if (first) *first = {true, hit.t * glm::length(ray.dir), s.n_shading, albedo, s.object, s.p};
  const Color kd = m.diffuse, ka = m.ambient;
  const Vec3 wo = -glm::normalize(ray.dir);
  const bool entering = glm::dot(ray.dir, s.n_outward) < 0.f;
  // Both normals face the incoming ray: planes and triangles are two-sided.
  const Vec3 n = entering ? s.n_outward : -s.n_outward;
  const Vec3 ns = entering ? s.n_shading : -s.n_shading;

  Color c = ka * scene_.settings.ambient + emission;

  if (plan_.shadow_rays) {
    for (size_t li = 0; li < scene_.lights.size(); ++li) {
      const Light& light = scene_.lights[li];
      Vec3 l;
      float dist;
      Color L = light_arriving(light, s.p, l, dist);
      if (!(max_component(L) > 0.f)) continue;
      const float ndl = glm::dot(ns, l);
      const bool behind = ndl <= 0.f || glm::dot(n, l) <= 0.f;
      // No light, and so no shadow ray, from behind (unless measuring the skip).
      if (behind && !plan_.back_light_shadow_rays) continue;
      Vec3 o = spawn_origin(s, n, l);
      float shadow_dist =
          light.type == LightType::kDirectional ? kInfinity : glm::length(light.position - o);
      Color T = transmittance(o, l, shadow_dist, plan_.shadow_cache ? li : ShadowCache::kLights,
                              media, ctx);
      if (behind) continue;
      if (!(max_component(T) > 0.f)) continue;
      float spec = 0.f;
      if (max_component(m.specular) > 0.f) {
        float cos_s = m.specular_model == SpecularModel::kBlinn
                          ? glm::dot(ns, glm::normalize(l + wo))
                          : glm::dot(reflect(l, ns), wo);
        spec = cos_s > 0.f ? std::pow(cos_s, m.shininess) : 0.f;
      }
      c += T * L * (kd * ndl + m.specular * spec);
    }
  }

  if (depth >= scene_.settings.max_depth) return c;
  const float next_travelled = travelled + hit.t * glm::length(ray.dir);
  Color kr = m.reflective;
  Color kt = m.transmissive;
  // zero_weight_*: the plan's skips switched off, so the paths run at every hit.
  const bool transmits = m.is_transmissive() || plan_.zero_weight_refraction;
  if (plan_.refraction && transmits && m.thin_walled) {
    // A thin wall: straight through, no medium entered, Fresnel on the way.
    const Vec3 t = -wo;
    if (m.fresnel) {
      const float F = fresnel_dielectric(std::abs(glm::dot(wo, ns)), 1.f / m.ior);
      kr += kt * F;
      kt *= 1.f - F;
    }
    if (max_component(kt) > 0.f || plan_.zero_weight_refraction) {
      Vec3 o = spawn_origin(s, n, t);
      spawn(o, t, RayKind::kRefraction, depth, kt, weight, next_travelled, media, ctx, c);
    }
  } else if (plan_.refraction && transmits) {
    // Indices on either side from the media stack; leaving pops this object.
    float n1, n2;
    MediumStack next;
    if (crossing) {
      n1 = crossing->n1;
      n2 = crossing->n2;
      next = crossing->after;
    } else if (entering) {
      n1 = media.current_ior();
      n2 = m.ior;
      next = media.entered(s.object, m.ior, s.material);
    } else {
      // Leaving an object the ray never entered, while inside others, is a
      // false hit (Schmidt & Budge): the ray tunnelled in through a gap below
      // the float resolution (a core 1e-6 inside its cavity, NUMERICS.md N9).
      // It is no interface: n1 = n2, straight through. With an empty stack the
      // camera may start inside the object, so its own index applies.
      const float own = media.ior_of(s.object, -1.f);
      n1 = own > 0.f ? own : (media.size() > 0 ? media.current_ior() : m.ior);
      next = media.left(s.object);
      n2 = next.current_ior();
    }
    const float eta = n1 / n2;
    const float cos_i = glm::dot(wo, ns);
    std::optional<Vec3> t = refract(wo, ns, eta);
    const bool through = t && glm::dot(*t, n) < 0.f;
    if (!through) {
      kr += kt;  // total internal reflection: the refracted share joins the mirror ray
      kt = Color(0.f);
    } else if (m.fresnel) {
      float F = fresnel_dielectric(cos_i, eta);
      kr += kt * F;
      kt *= 1.f - F;
    }
    if (through && (max_component(kt) > 0.f || plan_.zero_weight_refraction)) {
      Vec3 o = spawn_origin(s, n, *t);
      spawn(o, *t, RayKind::kRefraction, depth, kt, weight, next_travelled, next, ctx, c);
    }
  }
  if (plan_.reflection && (max_component(kr) > 0.f || plan_.zero_weight_reflection ||
                           (scene_.settings.spd_ray_tree && m.is_transmissive()))) {
    Vec3 r = reflect(wo, ns);
    if (glm::dot(r, n) <= 0.f) r = reflect(wo, n);  // a shading normal must not send it inside
    Vec3 o = spawn_origin(s, n, r);
    spawn(o, r, RayKind::kReflection, depth, kr, weight, next_travelled, media, ctx, c);
  }
  return c;
}

template class WhittedIntegrator<false>;
template class WhittedIntegrator<true>;

}  // namespace whitted
