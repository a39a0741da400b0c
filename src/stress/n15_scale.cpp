// N15 (exact scale invariance) and N16 (thin shells) of NUMERICS.md H8: what
// happens to the spawn policies when a scene is very large or very small.

#include "geometry/offset.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/builder.h"
#include "stress/stress_util.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <functional>

namespace whitted {

namespace {

constexpr Numerics kVariants[] = {Numerics::kRobust, Numerics::kRtg6, Numerics::kTextbook};

std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// ---------------------------------------------------------------------------
// N15: the same scene at S = 2^k. Multiplying by a power of two only changes
// exponents, so as long as nothing under- or overflows, every relative bound
// scales with the data and the image must not change by a single bit.

Material matte(Color c) {
  Material m;
  m.diffuse = m.ambient = c;
  return m;
}

Material mirror() {
  Material m = matte(Color(0.05f));
  m.specular = Color(0.5f);
  m.shininess = 60.f;
  m.reflective = Color(0.85f);
  return m;
}

Material dielectric(float ior, Color tint) {
  Material m = matte(Color(0.f));
  m.specular = Color(0.6f);
  m.shininess = 90.f;
  m.transmissive = tint;
  m.ior = ior;
  m.fresnel = true;
  return m;
}

/// Floor plane, a mirror sphere, a glass sphere, a glass icosphere, a matte
/// sphere and a mirror wall made of two large triangles, under two directional
/// lights (distance-free, so the shading itself does not depend on the scale).
/// Every length, the camera's included, is multiplied by `s` in double.
Scene scaled_scene(double s, Numerics numerics, ImageSize size) {
  SceneBuilder b("N15 scene");
  Material floor = matte(Color(0.55f, 0.5f, 0.45f));
  floor.reflective = Color(0.2f);
  const uint32_t m_floor = b.add_material(floor);
  const uint32_t m_mirror = b.add_material(mirror());
  const uint32_t m_glass = b.add_material(dielectric(1.5f, Color(0.9f)));
  const uint32_t m_water = b.add_material(dielectric(1.33f, Color(0.7f, 0.85f, 0.9f)));
  Material red = matte(Color(0.7f, 0.15f, 0.1f));
  red.specular = Color(0.4f);
  const uint32_t m_red = b.add_material(red);

  b.add_plane(s * DVec3(0.0), DVec3(0.0, 1.0, 0.0), m_floor);
  b.add_sphere(s * DVec3(-1.6, 0.8, -0.2), s * 0.8, m_mirror);
  b.add_sphere(s * DVec3(0.1, 0.6, 1.2), s * 0.6, m_glass);
  b.add_sphere(s * DVec3(-0.4, 0.35, -1.6), s * 0.35, m_red);

  const TestMesh ico = icosphere(2);
  std::vector<DVec3> ball;
  for (const DVec3& v : ico.vertices) ball.push_back(s * (DVec3(1.5, 0.85, -0.3) + 0.85 * v));
  const uint32_t water[] = {m_water};
  b.add_mesh(ball, ico.triangles, {}, water);

  const DVec3 wall[] = {s * DVec3(-4.0, 0.0, -3.0), s * DVec3(4.0, 0.0, -3.0),
                        s * DVec3(4.0, 3.5, -3.6), s * DVec3(-4.0, 3.5, -3.6)};
  const glm::uvec3 wall_tris[] = {{0, 1, 2}, {0, 2, 3}};
  const uint32_t wall_mat[] = {m_mirror};
  b.add_mesh(wall, wall_tris, {}, wall_mat);

  LightSpec key;
  key.light.type = LightType::kDirectional;
  key.light.radiance = Color(0.9f, 0.85f, 0.8f);
  key.direction = DVec3(-0.4, -1.0, -0.3);
  b.add_light(key);
  LightSpec fill = key;
  fill.light.radiance = Color(0.25f, 0.3f, 0.4f);
  fill.direction = DVec3(0.7, -0.6, 0.5);
  b.add_light(fill);

  CameraSpec cam;
  cam.eye = s * DVec3(0.3, 1.6, 6.0);
  cam.look_at = s * DVec3(0.0, 0.6, -0.5);
  cam.fov_y_deg = 42.0;
  b.set_camera(cam);

  Scene scene = b.finish();
  scene.geometry.numerics = numerics;
  scene.settings.max_depth = 6;
  scene.settings.background = Color(0.15f, 0.2f, 0.3f);
  scene.settings.ambient = Color(0.05f);
  scene.image = size;
  return scene;
}

bool same_pixel(const Film& a, const Film& b, size_t pixel) {
  for (size_t c = 0; c < 3; ++c)
    if (std::bit_cast<uint32_t>(a.rgb[3 * pixel + c]) !=
        std::bit_cast<uint32_t>(b.rgb[3 * pixel + c]))
      return false;
  return true;
}

/// The k image with every pixel that differs from k = 0 painted magenta.
void write_marked(const std::string& path, const Film& film, const Film& reference) {
  Film marked = film;
  for (size_t i = 0; i < marked.rgb.size() / 3; ++i)
    if (!same_pixel(film, reference, i)) {
      marked.rgb[3 * i] = marked.rgb[3 * i + 2] = 1.f;
      marked.rgb[3 * i + 1] = 0.f;
    }
  write_image(path, marked, ImageMetadata{});
}

}  // namespace

void stress_n15(StressContext& ctx) {
  const ImageSize size = ctx.pick(ImageSize{64, 48}, ImageSize{512, 384});
  const int exponents[] = {-40, -20, 20, 40};
  for (Numerics numerics : kVariants) {
    const std::string variant = numerics_name(numerics);
    const Film reference = render(scaled_scene(1.0, numerics, size), RenderOptions{}).film;
    if (!ctx.image_dir.empty())
      write_marked(ctx.image_dir + "/n15_" + variant + "_k0.png", reference, reference);
    WorstCase worst;
    std::string per_k;
    size_t nonfinite = 0;  // channels: a NaN points at a broken normal or offset
    for (int k : exponents) {
      const Film film =
          render(scaled_scene(std::ldexp(1.0, k), numerics, size), RenderOptions{}).film;
      size_t differing = 0;
      for (size_t i = 0; i < film.rgb.size() / 3; ++i) differing += !same_pixel(film, reference, i);
      for (float v : film.rgb) nonfinite += !std::isfinite(v);
      worst.add(static_cast<double>(differing), "k=" + std::to_string(k));
      if (!per_k.empty()) per_k += ' ';
      per_k += std::to_string(k);
      per_k += ':';
      per_k += std::to_string(differing);
      if (!ctx.image_dir.empty())
        write_marked(ctx.image_dir + "/n15_" + variant + "_k" + std::to_string(k) + ".png", film,
                     reference);
    }
    const std::string sizes = std::to_string(size.width) + "x" + std::to_string(size.height);
    ctx.report(
        "N15", variant, "bvh", "pixels != k=0 (sum over k)", worst.count, 0.0,
        numerics == Numerics::kRobust,
        sizes + ", per k " + per_k + (worst.count > 0 ? "; " + worst.detail() : "") +
            (nonfinite > 0 ? "; " + std::to_string(nonfinite) + " non-finite channels" : ""));
  }
}

// ---------------------------------------------------------------------------
// N16: a ray crosses the outer of two concentric shells, radii r and r (1 + delta),
// and its continuation, spawned by the variant's own policy, must find the
// inner one: an absolute offset larger than the gap tunnels through it, one
// smaller than the hit point's error hits the outer shell again.

namespace {

constexpr uint32_t kInner = 0, kOuter = 1;  // object ids

/// Inner shell of radius `r`, outer of radius r (1 + delta), both about the
/// origin. The mesh shells are one icosphere scaled twice, so the gap between
/// corresponding facets is exactly delta relative (a tessellation's facets sit
/// inside its sphere, so inscribing it in r (1 + delta) would not be).
Geometry shells(const TestMesh* mesh, double r, double delta, Numerics numerics) {
  Geometry g;
  g.numerics = numerics;
  const double radii[] = {r, r * (1.0 + delta)};
  for (uint32_t shell : {kInner, kOuter}) {
    if (mesh == nullptr) {
      g.sphere_centre.push_back(Vec3(0.f));
      g.sphere_radius.push_back(static_cast<float>(radii[shell]));
      g.sphere_material.push_back(0);
      g.sphere_object.push_back(shell);
      continue;
    }
    const uint32_t base = static_cast<uint32_t>(g.positions.size());
    for (const DVec3& v : mesh->vertices) g.positions.push_back(Vec3(radii[shell] * v));
    for (const glm::uvec3& t : mesh->triangles) {
      g.tri_indices.push_back(t + glm::uvec3(base));
      g.tri_material.push_back(0);
      g.tri_object.push_back(shell);
    }
  }
  return g;
}

/// The continuation of `ray` through the surface point `s`, as the integrator
/// spawns it for Geometry::numerics.
Ray continuation(Numerics numerics, const SurfaceInfo& s, Vec3 dir) {
  return spawn_ray(numerics, s.p, s.p_error, s.n_outward, dir);
}

/// Camera rays: origins 4 r from the centre, aimed inside the ball of 0.9 r,
/// so every one passes well inside the inner shell (and its facets).
std::vector<Ray> camera_rays(double r, size_t count) {
  StressRng rng(16);
  std::vector<Ray> rays(count);
  for (Ray& ray : rays) {
    const DVec3 eye = 4.0 * r * rng.unit_vector();
    const DVec3 target = rng.in_ball(0.9 * r);
    ray.org = Vec3(eye);
    ray.dir = glm::normalize(Vec3(target) - ray.org);
  }
  return rays;
}

/// How many rays hit the outer shell from outside and then, continued, the
/// inner shell from outside (the far side of the inner shell means the
/// continuation skipped the near one).
size_t rays_finding_inner(const Geometry& g, const std::vector<Ray>& rays) {
  const SceneIntersector scene(g, build_accelerator("bvh", g));
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, rays.size()), size_t{0},
      [&](const tbb::blocked_range<size_t>& range, size_t found) {
        for (size_t i = range.begin(); i != range.end(); ++i) {
          const Ray& ray = rays[i];
          Hit first{ray.tmax};
          if (!scene.intersect(ray, first)) continue;
          const SurfaceInfo s = g.surface(ray, first);
          if (s.object != kOuter || glm::dot(ray.dir, s.n_outward) >= 0.f) continue;
          const Ray next = continuation(g.numerics, s, ray.dir);
          Hit second{next.tmax};
          if (!scene.intersect(next, second)) continue;
          const SurfaceInfo s2 = g.surface(next, second);
          found += s2.object == kInner && glm::dot(next.dir, s2.n_outward) < 0.f;
        }
        return found;
      },
      std::plus<size_t>());
}

}  // namespace

void stress_n16(StressContext& ctx) {
  const size_t count = ctx.pick<size_t>(2000, 100000);
  const double deltas[] = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7};
  const double scales[] = {1e-6, 1.0, 1e6};
  constexpr int kLevel = 4;
  const TestMesh ico = icosphere(kLevel);
  struct Shape {
    const char* name;
    const TestMesh* mesh;
    double threshold;
  };
  const Shape shapes[] = {{"sphere", nullptr, 1e-5}, {"icosphere", &ico, 1e-4}};
  for (const Shape& shape : shapes) {
    for (Numerics numerics : kVariants) {
      double worst_delta_min = 0.0;
      std::string per_s, worst_at;
      for (double scale : scales) {
        const std::vector<Ray> rays = camera_rays(scale, count);
        // delta_min: the end of the unbroken run of 100% from the thickest
        // shell down (1 when even 1e-2 loses rays).
        double delta_min = 1.0;
        std::string first_loss;
        for (double delta : deltas) {
          const size_t found = rays_finding_inner(shells(shape.mesh, scale, delta, numerics), rays);
          if (found != rays.size()) {
            first_loss = format_g(100.0 * double(found) / double(rays.size())) + "% at delta " +
                         format_g(delta);
            break;
          }
          delta_min = delta;
        }
        if (!per_s.empty()) per_s += ' ';
        per_s += format_g(scale);
        per_s += ':';
        per_s += format_g(delta_min);
        if (delta_min > worst_delta_min) {
          worst_delta_min = delta_min;
          worst_at = "S=" + format_g(scale) + (first_loss.empty() ? "" : ", " + first_loss);
        }
      }
      const std::string structure =
          shape.mesh ? std::string(shape.name) + std::to_string(kLevel) : shape.name;
      ctx.report("N16", numerics_name(numerics), structure + "/bvh", "delta_min (max over S)",
                 worst_delta_min, shape.threshold, numerics == Numerics::kRobust,
                 std::to_string(count) + " rays, by S " + per_s + "; worst " + worst_at);
    }
  }
}

}  // namespace whitted
