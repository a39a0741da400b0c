#include "lab/ray_sets.h"

#include "render/optics.h"

namespace whitted {

uint64_t SplitMix64::next() {
  s_ += 0x9E3779B97F4A7C15ull;
  uint64_t z = s_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

SceneFrame scene_frame(const Scene& scene) {
  std::vector<Aabb> boxes;
  std::vector<Vec3> centres;
  const Geometry& g = scene.geometry;
  SceneFrame f{DVec3(INFINITY), DVec3(-INFINITY)};
  // Triangles by their referenced vertices (BENCH_RAYS.md), other primitives by their boxes.
  for (const glm::uvec3& t : g.tri_indices)
    for (int k = 0; k < 3; ++k) {
      f.lo = glm::min(f.lo, DVec3(g.positions[t[k]]));
      f.hi = glm::max(f.hi, DVec3(g.positions[t[k]]));
    }
  g.bounds(boxes, centres);
  for (uint32_t i = g.sphere_begin(); i < g.bounded_count(); ++i) {
    f.lo = glm::min(f.lo, DVec3(boxes[i].lo));
    f.hi = glm::max(f.hi, DVec3(boxes[i].hi));
  }
  if (!(f.lo.x <= f.hi.x)) f.lo = f.hi = DVec3(0.0);
  f.lo += scene.origin;
  f.hi += scene.origin;
  return f;
}

RaySet standard_camera_rays(const Scene& scene, int size) {
  const SceneFrame frame = scene_frame(scene);
  const DVec3 c = frame.centre();
  const double r = frame.radius();
  const double fov = 45.0 * kPi / 180.0;
  const double dist = r / std::sin(fov / 2);
  const DVec3 eye = c + dist * glm::normalize(DVec3(0.3, 0.3, 1.0));
  const DVec3 f = glm::normalize(c - eye);
  const DVec3 right = glm::normalize(glm::cross(f, DVec3(0, 1, 0)));
  const DVec3 u = glm::cross(right, f);
  const double th = std::tan(fov / 2), aspect = 1.0;
  RaySet set{"camera", false, {}};
  set.rays.reserve(static_cast<size_t>(size) * size);
  const Vec3 org(eye - scene.origin);
  constexpr int kTile = 16;
  for (int ty = 0; ty < size; ty += kTile)
    for (int tx = 0; tx < size; tx += kTile)
      for (int y = ty; y < std::min(ty + kTile, size); ++y)
        for (int x = tx; x < std::min(tx + kTile, size); ++x) {
          const double px = (2 * (x + 0.5) / size - 1) * th * aspect;
          const double py = (1 - 2 * (y + 0.5) / size) * th;
          set.rays.push_back({org, Vec3(glm::normalize(f + px * right + py * u)), 0.f, kInfinity});
        }
  return set;
}

RaySet random_rays(const Scene& scene, size_t count, uint64_t seed) {
  const SceneFrame frame = scene_frame(scene);
  const DVec3 ext = frame.hi - frame.lo;
  SplitMix64 rng(seed);
  RaySet set{"random", false, {}};
  set.rays.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    const double u0 = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform(),
                 u4 = rng.uniform();
    const DVec3 org = frame.lo + DVec3(u0, u1, u2) * ext;
    const double z = 1 - 2 * u3, phi = 2 * kPi * u4, s = std::sqrt(std::max(0.0, 1 - z * z));
    set.rays.push_back(
        {Vec3(org - scene.origin), Vec3(s * std::cos(phi), s * std::sin(phi), z), 0.f, kInfinity});
  }
  return set;
}

void rays_from_hits(const Scene& scene, const SceneIntersector& intersector, const RaySet& camera,
                    RaySet& shadow, RaySet& secondary) {
  const SceneFrame frame = scene_frame(scene);
  const double r = frame.radius();
  const DVec3 light = frame.centre() + r * DVec3(0.4, 1.2, 0.6) - scene.origin;
  const Geometry& g = scene.geometry;
  shadow = {"shadow", true, {}};
  secondary = {"secondary", false, {}};
  for (const Ray& ray : camera.rays) {
    Hit hit{ray.tmax};
    if (!intersector.intersect(ray, hit)) continue;
    const Vec3 p = ray.org + hit.t * ray.dir;  // in float, as BENCH_RAYS.md says
    DVec3 n;
    if (g.kind(hit.prim) == PrimKind::kTriangle) {
      const glm::uvec3 t = g.tri_indices[hit.prim];
      const DVec3 v0(g.positions[t.x]), v1(g.positions[t.y]), v2(g.positions[t.z]);
      n = glm::normalize(glm::cross(v1 - v0, v2 - v0));
    } else {
      n = DVec3(g.surface(ray, hit).n_outward);
    }
    if (glm::dot(n, DVec3(ray.dir)) > 0) n = -n;
    const Vec3 o(DVec3(p) + 1e-4 * r * n);
    shadow.rays.push_back({o, Vec3(light - DVec3(o)), 0.f, 1.f});
    secondary.rays.push_back({o, reflect(-ray.dir, Vec3(n)), 0.f, kInfinity});
  }
}

RaySet scene_camera_rays(const Scene& scene, int width, int height) {
  RaySet set{"camera", false, {}};
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      set.rays.push_back(scene.camera.generate((x + 0.5f) / width, (y + 0.5f) / height, aspect));
  return set;
}

}  // namespace whitted
