// N3 (NUMERICS.md H1): shadow acne in an image. A unit sphere on a two-triangle
// ground lit by a directional light at 30 degrees; every pixel whose point is
// lit in exact arithmetic must get an unoccluded shadow ray.

#include "geometry/offset.h"
#include "image/image_io.h"
#include "stress/stress_cores.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <filesystem>

namespace whitted {

namespace {

struct AcneScene {
  Geometry g;
  DVec3 origin;  ///< world position of the float origin
  DVec3 centre;  ///< the sphere, world (double)
  double radius;
  DVec3 eye, forward, right, up;
};

AcneScene make_scene(const Placement& p, bool rebase) {
  AcneScene s;
  const DVec3 eye = p.apply(DVec3(0.0, 2.5, 7.0));
  s.origin = rebase ? eye : DVec3(0.0);
  s.centre = p.apply(DVec3(0.0, 1.0, 0.0));
  s.radius = p.scale;
  auto f = [&](DVec3 x) { return Vec3(p.apply(x) - s.origin); };
  s.g.positions = {f({-10, 0, -10}), f({10, 0, -10}), f({10, 0, 10}), f({-10, 0, 10})};
  s.g.positions.reserve(5);
  s.g.tri_indices = {{0, 1, 2}, {0, 2, 3}};
  s.g.tri_material = {0, 0};
  s.g.tri_object = {0, 0};
  s.g.sphere_centre = {Vec3(s.centre - s.origin)};
  s.g.sphere_radius = {float(s.radius)};
  s.g.sphere_material = {0};
  s.g.sphere_object = {1};
  // The truth is about the scene the tracer holds: the float-rounded sphere.
  s.centre = DVec3(s.g.sphere_centre[0]) + s.origin;
  s.radius = s.g.sphere_radius[0];
  s.eye = eye;
  s.forward = glm::normalize(p.apply(DVec3(0.0, 0.8, 0.0)) - eye);
  s.right = glm::normalize(glm::cross(s.forward, DVec3(0, 1, 0)));
  s.up = glm::cross(s.right, s.forward);
  return s;
}

/// Exact answer for the point the float tracer hit, in double: lit, in shadow,
/// or too close to the shadow's edge (or the terminator) to call.
enum class Truth { kLit, kShadow, kUnsure };

/// `slack`: how far the float point (and the shadow ray's offset origin) may be
/// from the exact one; shadow edges nearer than that cannot be called.
Truth truth_at(const AcneScene& s, DVec3 p_world, bool on_sphere, DVec3 l, double slack) {
  const double margin = 1e-3 + slack / s.radius;
  if (on_sphere) {
    const double ndl = glm::dot(glm::normalize(p_world - s.centre), l);
    return ndl > margin ? Truth::kLit : (ndl < -margin ? Truth::kShadow : Truth::kUnsure);
  }
  // Ground point: does p + u l pass the sphere? Distance of the line to the centre.
  const DVec3 f = s.centre - p_world;
  const double along = glm::dot(f, l);
  const double dist = glm::length(f - along * l);
  if (along <= 0) return Truth::kLit;
  if (dist > s.radius * (1 + margin)) return Truth::kLit;
  if (dist < s.radius * (1 - margin)) return Truth::kShadow;
  return Truth::kUnsure;
}

}  // namespace

std::vector<StressRow> acne_image(int size, const std::vector<Placement>& placements,
                                  const std::string& image_dir, const std::string& test) {
  const double elevation = 30.0 * kPi / 180.0;
  const DVec3 l = glm::normalize(
      DVec3(std::cos(elevation) * 0.6, std::sin(elevation), std::cos(elevation) * 0.8));
  struct Variant {
    std::string name;
    Numerics numerics;
    bool rebase;
  };
  const Variant variants[] = {{"robust", Numerics::kRobust, true},
                              {"robust-no-rebase", Numerics::kRobust, false},
                              {"rtg6", Numerics::kRtg6, true},
                              {"textbook", Numerics::kTextbook, true}};
  std::vector<StressRow> rows;
  for (const Variant& v : variants) {
    WorstCase acne, lost;
    size_t lit_total = 0;
    for (const Placement& p : placements) {
      AcneScene s = make_scene(p, v.rebase);
      s.g.numerics = v.numerics;
      const SceneIntersector is(s.g, build_accelerator("bvh", s.g));
      const Vec3 lf(l);
      std::vector<uint8_t> state(size_t(size) * size, 0);  // 0 miss/unsure, 1 lit, 2 shadow, 3 acne
      tbb::parallel_for(0, size, [&](int y) {
        for (int x = 0; x < size; ++x) {
          const double u = ((x + 0.5) / size * 2 - 1) * 0.45, w = (1 - (y + 0.5) / size * 2) * 0.45;
          const DVec3 dir = glm::normalize(s.forward + u * s.right + w * s.up);
          const Ray cam{Vec3(s.eye - s.origin), Vec3(dir)};
          Hit h{kInfinity};
          if (!is.intersect(cam, h)) continue;
          const SurfaceInfo si = s.g.surface(cam, h);
          const bool on_sphere = s.g.kind(h.prim) == PrimKind::kSphere;
          const double slack = 8.0 * glm::length(DVec3(si.p_error));
          const Truth t = truth_at(s, DVec3(si.p) + s.origin, on_sphere, l, slack);
          if (t != Truth::kLit) {
            state[size_t(y) * size + x] = t == Truth::kShadow ? 2 : 0;
            continue;
          }
          const Vec3 n = glm::dot(si.n_outward, cam.dir) < 0.f ? si.n_outward : -si.n_outward;
          const Ray shadow = spawn_ray(v.numerics, si.p, si.p_error, n, lf);
          state[size_t(y) * size + x] = is.occluded(shadow) ? 3 : 1;
        }
      });
      size_t bad = 0, lit = 0;
      for (uint8_t st : state) {
        bad += st == 3;
        lit += st == 1 || st == 3;
      }
      lit_total += lit;
      // Robust only where float still holds the scene, without the rebase.
      const bool counts = v.rebase || representable(p, 1e3);
      (counts ? acne : lost).add(double(bad), p.label());
      if (!image_dir.empty() && (bad > 0 || p.offset == 0.0)) {
        std::vector<float> px(state.size() * 3);
        for (size_t i = 0; i < state.size(); ++i) {
          const float c[4][3] = {
              {0, 0, 0.2f}, {0.8f, 0.8f, 0.8f}, {0.25f, 0.25f, 0.25f}, {1, 0, 0}};
          for (int k = 0; k < 3; ++k) px[3 * i + k] = c[state[i]][k];
        }
        std::string name = test + "-acne-" + v.name + "-" + p.label() + ".png";
        for (char& ch : name)
          if (ch == ' ' || ch == '=' || ch == '^') ch = '_';
        write_raw_image((std::filesystem::path(image_dir) / name).string(), size, size, 3, px,
                        {"R", "G", "B"});
      }
    }
    const bool required = v.numerics == Numerics::kRobust;
    rows.push_back({test, v.name, "bvh", "lit pixels shadowed (acne)", acne.count, 0.0, required,
                    std::to_string(size) + "^2, " + std::to_string(lit_total) + " lit pixels; " +
                        acne.detail()});
    if (lost.worst >= 0)
      rows.push_back({test, v.name + "(input lost)", "bvh", "lit pixels shadowed (acne)",
                      lost.count, 0.0, false,
                      "placements float cannot hold without a rebase; " + lost.detail()});
  }
  return rows;
}

void stress_n3(StressContext& ctx) {
  for (StressRow& r :
       acne_image(ctx.pick(128, 512), placement_grid(!ctx.full()), ctx.image_dir, "N3"))
    ctx.add(std::move(r));
}

}  // namespace whitted
