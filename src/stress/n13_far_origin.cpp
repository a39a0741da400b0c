// N13 and N14 (NUMERICS.md H7): scenes far from the origin. N13 re-runs the
// robustness cores at O = 1e5, 1e6 and 1e7; N14 renders one scene at growing
// offsets, with and without the floating-origin rebase, against O = 0.

#include "image/flip.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/builder.h"
#include "stress/stress_cores.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace whitted {

void stress_n13(StressContext& ctx) {
  const double far[] = {1e5, 1e6, 1e7};
  // N1 and N2 with every shape moved out by O (the coordinates' own random
  // spread, 10^U(-8,8), stays on top).
  for (double o : far) {
    char label[32];
    std::snprintf(label, sizeof label, "N1@O=%g", o);
    for (StressRow& r :
         triangle_reintersection(ctx.pick(60, 300), ctx.pick(60, 300), o, 131, "N13")) {
      r.detail = std::string(label) + ": " + r.detail;
      ctx.add(std::move(r));
    }
    std::snprintf(label, sizeof label, "N2@O=%g", o);
    for (StressRow& r :
         convex_reintersection(ctx.pick(30, 200), ctx.pick(50, 300), o, 132, "N13")) {
      r.detail = std::string(label) + ": " + r.detail;
      ctx.add(std::move(r));
    }
  }
  // N3 at the far offsets, S = 1 and 1e3.
  std::vector<Placement> placements;
  for (double s : {1.0, 1e3})
    for (double o : far) placements.push_back({s, o});
  for (StressRow& r : acne_image(ctx.pick(96, 256), placements, ctx.image_dir, "N13")) {
    r.detail = "N3@far: " + r.detail;
    ctx.add(std::move(r));
  }
  // N4, N5, N9 and N10 run over the whole (S, O) grid, far offsets included,
  // in their own rows.
}

namespace {

/// No surface renders exactly this colour: a pixel equal to it saw no geometry.
constexpr Color kBackground{0.3f, 0.5f, 0.9f};

bool is_background(const std::vector<float>& rgb, size_t i) {
  return rgb[3 * i] == kBackground.r && rgb[3 * i + 1] == kBackground.g &&
         rgb[3 * i + 2] == kBackground.b;
}

double relative_mse(const std::vector<float>& ref, const std::vector<float>& test) {
  double sum = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    const double d = double(test[i]) - ref[i];
    sum += d * d / ((ref[i] + 0.01) * (ref[i] + 0.01));
  }
  return ref.empty() ? 0.0 : sum / double(ref.size());
}

/// A Cornell-style box with a mirror sphere, a glass sphere and a mesh (an
/// octahedron), lit by a point light, placed at offset O along all axes.
Scene cornell_at(double offset, bool rebase, int size) {
  SceneBuilder b("n14");
  const DVec3 o(offset);
  Material white = default_material();
  white.diffuse = white.ambient = Color(0.75f);
  Material red = white, green = white, mirror = default_material(), glass = default_material();
  red.diffuse = red.ambient = Color(0.75f, 0.2f, 0.2f);
  green.diffuse = green.ambient = Color(0.2f, 0.75f, 0.2f);
  mirror.diffuse = mirror.ambient = Color(0.05f);
  mirror.reflective = Color(0.9f);
  glass.diffuse = glass.ambient = Color(0.f);
  glass.transmissive = Color(0.95f);
  glass.fresnel = true;
  const uint32_t mw = b.add_material(white), mr = b.add_material(red), mg = b.add_material(green),
                 mm = b.add_material(mirror), mt = b.add_material(glass);
  auto quad = [&](DVec3 a, DVec3 c, DVec3 d, DVec3 e, uint32_t m) {
    const DVec3 p[4] = {a + o, c + o, d + o, e + o};
    const glm::uvec3 idx[2] = {{0, 1, 2}, {0, 2, 3}};
    const uint32_t mats[1] = {m};
    b.new_object();
    b.add_mesh(p, idx, {}, mats);
  };
  quad({-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}, mw);    // floor
  quad({-1, 2, -1}, {-1, 2, 1}, {1, 2, 1}, {1, 2, -1}, mw);    // ceiling
  quad({-1, 0, -1}, {-1, 2, -1}, {1, 2, -1}, {1, 0, -1}, mw);  // back
  quad({-1, 0, -1}, {-1, 0, 1}, {-1, 2, 1}, {-1, 2, -1}, mr);  // left
  quad({1, 0, -1}, {1, 2, -1}, {1, 2, 1}, {1, 0, 1}, mg);      // right
  b.add_sphere(DVec3(-0.45, 0.35, -0.3) + o, 0.35, mm);
  b.add_sphere(DVec3(0.45, 0.35, 0.2) + o, 0.35, mt);
  {
    const DVec3 c = DVec3(0.0, 1.2, -0.4) + o;
    const DVec3 p[6] = {c + DVec3(0.25, 0, 0), c - DVec3(0.25, 0, 0), c + DVec3(0, 0.25, 0),
                        c - DVec3(0, 0.25, 0), c + DVec3(0, 0, 0.25), c - DVec3(0, 0, 0.25)};
    const glm::uvec3 idx[8] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                               {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    const uint32_t mats[1] = {mw};
    b.new_object();
    b.add_mesh(p, idx, {}, mats);
  }
  LightSpec light;
  light.light.type = LightType::kPoint;
  light.light.radiance = Color(1.f);
  light.position = DVec3(0, 1.9, 0) + o;
  b.add_light(light);
  CameraSpec cam;
  cam.eye = DVec3(0, 1, 3.4) + o;
  cam.look_at = DVec3(0, 1, 0) + o;
  cam.fov_y_deg = 40;
  b.set_camera(cam);
  b.set_floating_origin(rebase);
  Scene s = b.finish();
  s.image = {size, size};
  s.settings.max_depth = 6;
  s.settings.ambient = Color(0.05f);
  s.settings.background = kBackground;
  return s;
}

}  // namespace

void stress_n14(StressContext& ctx) {
  const int size = ctx.pick(96, 384);
  RenderOptions options;
  options.threads = 0;
  const RenderResult ref = render(cornell_at(0.0, true, size), options);
  const std::vector<float>& ref_rgb = ref.film.rgb;
  for (bool rebase : {true, false}) {
    for (double o : {1e3, 1e5, 1e6, 1e7}) {
      const RenderResult r = render(cornell_at(o, rebase, size), options);
      const std::vector<float>& rgb = r.film.rgb;
      const FlipResult flip = ldr_flip(ref_rgb, rgb, size, size);
      size_t mask_diff = 0;  // pixels where one image saw geometry and the other did not
      for (size_t i = 0; i < size_t(size) * size; ++i)
        mask_diff += is_background(ref_rgb, i) != is_background(rgb, i);
      char label[32];
      std::snprintf(label, sizeof label, "O=%g", o);
      if (!ctx.image_dir.empty()) {
        // The render, with pixels whose FLIP error against O = 0 exceeds 0.1 in red.
        std::vector<float> marked(rgb.size());
        for (size_t i = 0; i < size_t(size) * size; ++i)
          for (int k = 0; k < 3; ++k)
            marked[3 * i + k] = flip.error[i] > 0.1f ? (k == 0 ? 1.f : 0.f)
                                                     : std::min(1.f, std::sqrt(rgb[3 * i + k]));
        char name[96];
        std::snprintf(name, sizeof name, "N14-%s-O_%g.png", rebase ? "robust" : "robust-no-rebase",
                      o);
        write_raw_image((std::filesystem::path(ctx.image_dir) / name).string(), size, size, 3,
                        marked, {"R", "G", "B"});
      }
      char detail[96];
      std::snprintf(detail, sizeof detail, "%d^2, relMSE %.3g", size, relative_mse(ref_rgb, rgb));
      const std::string variant = rebase ? "robust" : "robust-no-rebase";
      ctx.report("N14", variant, label, "LDR-FLIP mean vs O=0", flip.mean, 1e-3, rebase, detail);
      ctx.report("N14", variant, label, "hit/miss mask differences", double(mask_diff), 0, rebase,
                 detail);
    }
  }
}

}  // namespace whitted
