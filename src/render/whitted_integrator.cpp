#include "render/whitted_integrator.h"

#include "geometry/offset.h"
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
      spawn_tmin_(whitted::spawn_tmin(numerics_)) {
  if (scene.camera.type == CameraType::kPerspective)
    cone_angle_ = pixel_spread;
  else
    cone_width_ = pixel_spread;
}

template <bool kCount>
Color WhittedIntegrator<kCount>::texture_at(const Material& m, const Ray& ray, const Hit& hit,
                                            const SurfaceInfo& s, float travelled) const {
  const TexCoord tc = intersector_.geometry().texcoord(hit, s);
  const float length = travelled + hit.t * glm::length(ray.dir);
  // The cone's cross-section, stretched by the slant of the surface (capped at 8x).
  const float cos_theta = std::abs(glm::dot(glm::normalize(ray.dir), s.n_outward));
  const float footprint = (cone_width_ + cone_angle_ * length) / std::max(cos_theta, 0.125f);
  const DVec3 world = DVec3(s.p) + scene_.origin;
  return textures_->lookup(static_cast<uint32_t>(m.diffuse_texture), tc.uv,
                           footprint * tc.uv_per_length, world);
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
  if (!found) return scene_.settings.background;
  ++ctx.counters.camera_hits;
  return shade(ray, hit, 1, Color(1.f), 0.f, MediumStack{}, ctx);
}

template <bool kCount>
Color WhittedIntegrator<kCount>::trace(const Ray& ray, int depth, Color weight, float travelled,
                                       const MediumStack& media, TraceContext& ctx) const {
  Hit hit{ray.tmax};
  const bool found = intersect(ray, hit, ctx);
  // Inside an absorbing medium the segment to the next surface is attenuated (Beer-Lambert).
  Color absorbed(1.f);
  if (media.size() > 0) {
    const Color sigma = scene_.materials[media.current_material()].absorption;
    if (max_component(sigma) > 0.f) {
      if (!found) return Color(0.f);  // an open mesh: the ray never leaves the medium
      absorbed = glm::exp(-sigma * (hit.t * glm::length(ray.dir)));
    }
  }
  if (!found) return scene_.settings.background;
  return absorbed * shade(ray, hit, depth, weight * absorbed, travelled, media, ctx);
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
                                               TraceContext& ctx) const {
  ctx.counters.count(RayKind::kShadow);
  Ray r{origin, dir, spawn_tmin(), dist};
  if (!scene_.settings.transmissive_shadows)
    return shadow_occluded(r, light, ctx) ? Color(0.f) : Color(1.f);
  // Walk through transmissive occluders, attenuating by each one's kt.
  Color T(1.f);
  for (int crossings = 0; crossings < 64; ++crossings) {
    Hit hit{r.tmax};
    if (!intersect(r, hit, ctx)) return T;
    const SurfaceInfo s = intersector_.geometry().surface(r, hit);
    const Material& m = scene_.materials[s.material];
    if (!m.is_transmissive()) return Color(0.f);
    T *= m.transmissive;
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
  ctx.counters.count(kind);
  ctx.counters.reached(depth + 1);
  out += k * trace(Ray{origin, dir, spawn_tmin(), kInfinity}, depth + 1, w, travelled, media, ctx);
}

template <bool kCount>
Color WhittedIntegrator<kCount>::shade(const Ray& ray, const Hit& hit, int depth, Color weight,
                                       float travelled, const MediumStack& media,
                                       TraceContext& ctx) const {
  const SurfaceInfo s = intersector_.geometry().surface(ray, hit);
  const Material& m = scene_.materials[s.material];
  Color kd = m.diffuse, ka = m.ambient;
  if (m.diffuse_texture >= 0 && textures_) {
    const Color tex = texture_at(m, ray, hit, s, travelled);
    kd *= tex;
    ka *= tex;
  }
  const Vec3 wo = -glm::normalize(ray.dir);
  const bool entering = glm::dot(ray.dir, s.n_outward) < 0.f;
  // Both normals face the incoming ray: planes and triangles are two-sided.
  const Vec3 n = entering ? s.n_outward : -s.n_outward;
  const Vec3 ns = entering ? s.n_shading : -s.n_shading;

  Color c = ka * scene_.settings.ambient;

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
      Color T =
          transmittance(o, l, shadow_dist, plan_.shadow_cache ? li : ShadowCache::kLights, ctx);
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
    if (entering) {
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
