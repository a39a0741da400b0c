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
    if (hi <= lo) {
      s = cos_theta >= lo ? 1.f : 0.f;
    } else {
      float x = std::clamp((cos_theta - lo) / (hi - lo), 0.f, 1.f);
      s = x * x * (3.f - 2.f * x);
    }
    L *= s;
  }
  return L;
}

}  // namespace

template <bool kCount>
Color WhittedIntegrator<kCount>::trace_camera(const Ray& ray, TraceContext& ctx) const {
  ctx.counters.count(RayKind::kCamera);
  Hit hit{ray.tmax};
  if (!intersect(ray, hit, ctx)) return scene_.settings.background;
  ++ctx.counters.camera_hits;
  return shade(ray, hit, 1, Color(1.f), MediumStack{}, ctx);
}

template <bool kCount>
Color WhittedIntegrator<kCount>::trace(const Ray& ray, int depth, Color weight,
                                       const MediumStack& media, TraceContext& ctx) const {
  Hit hit{ray.tmax};
  if (!intersect(ray, hit, ctx)) return scene_.settings.background;
  return shade(ray, hit, depth, weight, media, ctx);
}

template <bool kCount>
Color WhittedIntegrator<kCount>::transmittance(Vec3 origin, Vec3 dir, float dist,
                                               TraceContext& ctx) const {
  ctx.counters.count(RayKind::kShadow);
  Ray r{origin, dir, 0.f, dist};
  if (!scene_.settings.transmissive_shadows) return occluded(r, ctx) ? Color(0.f) : Color(1.f);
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
    Vec3 o = offset_ray_origin(s.p, s.p_error, s.n_outward, dir);
    float travelled = glm::length(o - r.org);
    r = Ray{o, dir, 0.f, r.tmax - travelled};
    if (!(r.tmax > 0.f)) return T;
  }
  return Color(0.f);
}

template <bool kCount>
void WhittedIntegrator<kCount>::spawn(Vec3 origin, Vec3 dir, RayKind kind, int depth, Color k,
                                      Color weight, const MediumStack& media, TraceContext& ctx,
                                      Color& out) const {
  if (!(max_component(k) > 0.f)) return;
  const Color w = weight * k;
  if (max_component(w) < scene_.settings.min_contribution) return;
  ctx.counters.count(kind);
  out += k * trace(Ray{origin, dir, 0.f, kInfinity}, depth + 1, w, media, ctx);
}

template <bool kCount>
Color WhittedIntegrator<kCount>::shade(const Ray& ray, const Hit& hit, int depth, Color weight,
                                       const MediumStack& media, TraceContext& ctx) const {
  const SurfaceInfo s = intersector_.geometry().surface(ray, hit);
  const Material& m = scene_.materials[s.material];
  const Vec3 wo = -glm::normalize(ray.dir);
  const bool entering = glm::dot(ray.dir, s.n_outward) < 0.f;
  // Both normals face the incoming ray: planes and triangles are two-sided.
  const Vec3 n = entering ? s.n_outward : -s.n_outward;
  const Vec3 ns = entering ? s.n_shading : -s.n_shading;

  Color c = m.ambient * scene_.settings.ambient;

  if (plan_.shadow_rays) {
    for (const Light& light : scene_.lights) {
      Vec3 l;
      float dist;
      Color L = light_arriving(light, s.p, l, dist);
      if (!(max_component(L) > 0.f)) continue;
      const float ndl = glm::dot(ns, l);
      if (ndl <= 0.f || glm::dot(n, l) <= 0.f)
        continue;  // no light, and no shadow ray, from behind
      Vec3 o = offset_ray_origin(s.p, s.p_error, n, l);
      float shadow_dist =
          light.type == LightType::kDirectional ? kInfinity : glm::length(light.position - o);
      Color T = transmittance(o, l, shadow_dist, ctx);
      if (!(max_component(T) > 0.f)) continue;
      float spec = 0.f;
      if (max_component(m.specular) > 0.f) {
        float cos_s = m.specular_model == SpecularModel::kBlinn
                          ? glm::dot(ns, glm::normalize(l + wo))
                          : glm::dot(reflect(l, ns), wo);
        spec = cos_s > 0.f ? std::pow(cos_s, m.shininess) : 0.f;
      }
      c += T * L * (m.diffuse * ndl + m.specular * spec);
    }
  }

  if (depth >= scene_.settings.max_depth) return c;
  Color kr = m.reflective;
  Color kt = m.transmissive;
  if (plan_.refraction && m.is_transmissive()) {
    // Indices on either side from the media stack; leaving pops this object.
    float n1, n2;
    MediumStack next;
    if (entering) {
      n1 = media.current_ior();
      n2 = m.ior;
      next = media.entered(s.object, m.ior);
    } else {
      n1 = media.ior_of(s.object, m.ior);
      next = media.left(s.object);
      n2 = next.current_ior();
    }
    const float eta = n1 / n2;
    const float cos_i = glm::dot(wo, ns);
    std::optional<Vec3> t = refract(wo, ns, eta);
    if (!t || glm::dot(*t, n) >= 0.f) {
      kr += kt;  // total internal reflection: the refracted share joins the mirror ray
      kt = Color(0.f);
    } else if (m.fresnel) {
      float F = fresnel_dielectric(cos_i, eta);
      kr += kt * F;
      kt *= 1.f - F;
    }
    if (max_component(kt) > 0.f) {
      Vec3 o = offset_ray_origin(s.p, s.p_error, n, *t);
      spawn(o, *t, RayKind::kRefraction, depth, kt, weight, next, ctx, c);
    }
  }
  if (max_component(kr) > 0.f) {
    Vec3 r = reflect(wo, ns);
    if (glm::dot(r, n) <= 0.f) r = reflect(wo, n);  // a shading normal must not send it inside
    Vec3 o = offset_ray_origin(s.p, s.p_error, n, r);
    spawn(o, r, RayKind::kReflection, depth, kr, weight, media, ctx, c);
  }
  return c;
}

template class WhittedIntegrator<false>;
template class WhittedIntegrator<true>;

}  // namespace whitted
