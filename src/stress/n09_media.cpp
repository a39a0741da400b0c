// N9 and N10 (NUMERICS.md H5): a white furnace of nested lossless dielectrics,
// where every pixel must come back 1 except for the weight the tracer drops,
// and contact leaks, where no path may get to the far side of a table plane.

#include "geometry/offset.h"
#include "image/image_io.h"
#include "render/optics.h"
#include "render/plan.h"
#include "render/renderer.h"
#include "render/whitted_integrator.h"
#include "scene/builder.h"
#include "stress/stress_util.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace whitted {

namespace {

constexpr Numerics kVariants[] = {Numerics::kRobust, Numerics::kRtg6, Numerics::kTextbook};

std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

Material dielectric(float ior) {
  Material m;
  m.diffuse = m.specular = m.reflective = Color(0.f);
  m.ambient = Color(0.f);
  m.transmissive = Color(1.f);
  m.fresnel = true;
  m.ior = ior;
  return m;
}

// ---------------------------------------------------------------------------
// N9: the transparent white furnace.

constexpr int kDepth = 64;
constexpr float kCutoff = 1e-6f;
/// The cutoff of the re-trace that estimates the weight kCutoff drops.
constexpr float kFineCutoff = 1e-8f;
constexpr double kExplained = 1e-4;   ///< |pixel - 1| <= this + dropped weight
constexpr double kClose = 1e-3;       ///< ... and 99.9% of the pixels within this
constexpr double kCloseShare = 1e-3;  ///< the share of an image allowed beyond kClose

struct Ball {
  DVec3 centre;
  double radius;
  float ior;
};

/// Each ball is its own object: the medium stack pushes its index on entry and
/// removes that object on exit, so an air cavity is a ball of index 1 inside
/// the glass and a liquid core a ball of 1.33 inside the cavity.
struct FurnaceCase {
  std::string name;
  std::vector<Ball> balls;
};

std::vector<FurnaceCase> furnace_cases() {
  constexpr double kSlack = 1e-6;  // times S, like every length
  const Ball glass{DVec3(0.0), 1.0, 1.5f}, cavity{DVec3(0.0), 0.9, 1.f};
  auto core = [](double r) { return Ball{DVec3(0.0), r, 1.33f}; };
  return {{"solid", {glass}},
          {"shell", {glass, cavity}},
          {"core-touch", {glass, cavity, core(0.9)}},
          {"core-overlap", {glass, cavity, core(0.9 + kSlack)}},
          {"core-gap", {glass, cavity, core(0.9 - kSlack)}},
          {"bubble", {Ball{DVec3(0.0), 1.0, 1.33f}, Ball{DVec3(0.3, 0.25, 0.2), 0.3, 1.f}}}};
}

/// The furnace in two channels. The integrator adds ka x ambient x weight at
/// every hit and background x weight for every ray that escapes, so with
/// background (1, 0, 0), ambient (0, 1, 0) and ka = 1, red is the furnace
/// itself (L = 1, no ambient) and green sums the weight of every ray that hit
/// something. The Fresnel weights are grey, so both channels share one ray tree.
Scene furnace_scene(const FurnaceCase& fc, const Placement& p, Numerics numerics, ImageSize size,
                    int depth, float cutoff) {
  SceneBuilder b("N9 " + fc.name);
  for (const Ball& ball : fc.balls) {
    Material m = dielectric(ball.ior);
    m.ambient = Color(1.f);
    b.add_sphere(p.apply(ball.centre), p.scale * ball.radius, b.add_material(m));
  }
  CameraSpec cam;
  cam.eye = p.apply(DVec3(0.3, 0.4, 5.0));
  cam.look_at = p.apply(DVec3(0.0));
  b.set_camera(cam);
  Scene scene = b.finish();
  scene.geometry.numerics = numerics;
  scene.settings.max_depth = depth;
  scene.settings.min_contribution = cutoff;
  // The furnace measures the whole ray tree on the robust path (the drop is
  // measured against depth and cutoff alone), so no ray budget there. The
  // baselines keep the product's default budget: their acne re-hits are false
  // hits since media have priorities (a ray re-entering the object it is in
  // changes no medium), which cost no depth, so their trees no longer die at
  // depth 64 and would run for minutes; they fail either way.
  scene.settings.max_rays_per_sample =
      numerics == Numerics::kRobust ? INT64_MAX : RenderSettings{}.max_rays_per_sample;
  scene.settings.background = Color(1.f, 0.f, 0.f);
  scene.settings.ambient = Color(0.f, 1.f, 0.f);
  scene.image = size;
  return scene;
}

/// The product's integrator on single pixels, tracing the camera ray render()
/// traces at one sample per pixel: for the few pixels whose dropped weight
/// needs a closer look. (Any structure returns list's closest hits, N5.)
class PixelTracer {
 public:
  explicit PixelTracer(Scene scene)
      : scene_(std::move(scene)),
        plan_(make_plan(scene_, "bvh")),
        intersector_(scene_.geometry, build_accelerator("bvh", scene_.geometry)),
        integrator_(scene_, intersector_, plan_) {}
  PixelTracer(const PixelTracer&) = delete;
  PixelTracer& operator=(const PixelTracer&) = delete;

  struct Sample {
    Color c;
    uint64_t rays;
  };
  Sample trace(int x, int y) const {
    const int w = scene_.image.width, h = scene_.image.height;
    const float aspect = static_cast<float>(w) / static_cast<float>(h);
    const Ray ray = scene_.camera.generate((x + 0.5f) / w, (y + 0.5f) / h, aspect);
    TraceContext ctx;
    const Color c = integrator_.trace_camera(ray, ctx);
    return {c, ctx.counters.total()};
  }

 private:
  Scene scene_;
  RenderPlan plan_;
  SceneIntersector intersector_;
  WhittedIntegrator<false> integrator_;
};

/// Beyond this many rays at kCutoff a pixel is not re-traced at kFineCutoff
/// (the tree grows some 10x) and counts as unexplained. The robust trees of the
/// furnaces that conserve energy stay below 4,000 rays; trees trapped by total
/// internal reflection and textbook trees that re-hit their own surface reach
/// 30,000 to 50,000, and their re-trace would dominate the run.
constexpr uint64_t kRetraceRays = 20000;

struct FurnaceStats {
  WorstCase unexplained;  ///< pixels with |p - 1| > kExplained + dropped
  int worst_far = -1;     ///< most pixels off by more than kClose in one image
  std::string worst_far_at;
  Film worst_far_film{0, 0};
  double max_dev = 0.0, max_depth_drop = 0.0, max_cut_drop = 0.0;
  size_t retraced = 0, too_big = 0, not_reproduced = 0;
  std::string structure;
};

/// One image of the furnace. The weight a pixel drops is measured, not assumed.
/// At the depth limit exactly: the rays that hit at depth 64 stop there, and
/// their weight is green(max depth 64) - green(max depth 63). At the cutoff, by
/// re-tracing the pixel with a 100x smaller cutoff: what the cut subtrees then
/// return to the background and, if that is not enough, what they lose at the
/// depth limit. What they cut in turn is left out, so the estimate is low and
/// the test only stricter. The cutoff is looked at only where the depth limit
/// alone does not explain the pixel.
void furnace_image(const FurnaceCase& fc, const Placement& p, Numerics numerics, ImageSize size,
                   FurnaceStats& stats) {
  Scene scene = furnace_scene(fc, p, numerics, size, kDepth, kCutoff);
  const RenderResult deep = render(scene, RenderOptions{});
  stats.structure = deep.plan.accel;
  scene.settings.max_depth = kDepth - 1;
  const Film shallow = render(scene, RenderOptions{}).film;
  const size_t n = static_cast<size_t>(size.width) * size.height;
  std::vector<double> dev(n), dropped(n);
  std::vector<size_t> retrace;
  for (size_t i = 0; i < n; ++i) {
    const Color c =
        deep.film.at(static_cast<int>(i % size.width), static_cast<int>(i / size.width));
    const Color c63 =
        shallow.at(static_cast<int>(i % size.width), static_cast<int>(i / size.width));
    dev[i] = std::abs(double(c.r) - 1.0);
    dropped[i] = double(c.g) - double(c63.g);
    stats.max_depth_drop = std::max(stats.max_depth_drop, dropped[i]);
    if (dev[i] > kExplained + dropped[i]) retrace.push_back(i);
  }
  if (!retrace.empty()) {
    const PixelTracer same(furnace_scene(fc, p, numerics, size, kDepth, kCutoff));
    const PixelTracer fine(furnace_scene(fc, p, numerics, size, kDepth, kFineCutoff));
    const PixelTracer fine63(furnace_scene(fc, p, numerics, size, kDepth - 1, kFineCutoff));
    enum Outcome : char { kEstimated, kTooBig, kNotReproduced };
    std::vector<double> cut(retrace.size(), 0.0);
    std::vector<char> outcome(retrace.size(), kEstimated);
    tbb::parallel_for(size_t{0}, retrace.size(), [&](size_t k) {
      const size_t i = retrace[k];
      const int x = static_cast<int>(i % size.width), y = static_cast<int>(i / size.width);
      const float escaped = deep.film.at(x, y).r;
      const PixelTracer::Sample again = same.trace(x, y);
      // The re-trace must reproduce the rendered pixel bit for bit first.
      if (std::bit_cast<uint32_t>(again.c.r) != std::bit_cast<uint32_t>(escaped)) {
        outcome[k] = kNotReproduced;
        return;
      }
      if (again.rays > kRetraceRays) {
        outcome[k] = kTooBig;
        return;
      }
      const Color f = fine.trace(x, y).c;
      cut[k] = double(f.r) - double(escaped);
      if (dev[i] <= kExplained + dropped[i] + cut[k]) return;
      // The subtrees' own depth drops, net of those the render already counted.
      const double fine_depth_drop = double(f.g) - double(fine63.trace(x, y).c.g);
      cut[k] += std::max(0.0, fine_depth_drop - dropped[i]);
    });
    for (size_t k = 0; k < retrace.size(); ++k) {
      if (outcome[k] == kEstimated) dropped[retrace[k]] += cut[k];
      stats.max_cut_drop = std::max(stats.max_cut_drop, cut[k]);
      stats.too_big += outcome[k] == kTooBig;
      stats.not_reproduced += outcome[k] == kNotReproduced;
    }
    stats.retraced += retrace.size();
  }
  int unexplained = 0, far = 0;
  for (size_t i = 0; i < n; ++i) {
    unexplained += dev[i] > kExplained + dropped[i];
    far += dev[i] > kClose;
    stats.max_dev = std::max(stats.max_dev, dev[i]);
  }
  stats.unexplained.add(unexplained, p.label());
  if (far > stats.worst_far) {
    stats.worst_far = far;
    stats.worst_far_at = p.label();
    stats.worst_far_film = deep.film;
  }
}

/// The furnace (red) with the pixels off by more than kClose painted magenta.
void write_furnace(const std::string& path, const Film& film) {
  Film out = film;
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x) {
      const float r = film.at(x, y).r;
      out.set(x, y, std::abs(r - 1.f) > kClose ? Color(1.f, 0.f, 1.f) : Color(r));
    }
  write_image(path, out, ImageMetadata{});
}

}  // namespace

/// The spec's second check, each ray's medium stack against a double-precision
/// point-in-solid test, needs the media of every ray, which the integrator keeps
/// to itself; it is not done here (and not imitated with a copy of its logic).
void stress_n9(StressContext& ctx) {
  const ImageSize size = ctx.pick(ImageSize{32, 32}, ImageSize{128, 128});
  const std::vector<Placement> grid = placement_grid(!ctx.full());
  const double pixels = double(size.width) * size.height;
  const std::string sizes = std::to_string(size.width) + "x" + std::to_string(size.height) + " x " +
                            std::to_string(grid.size()) + " (S,O)";
  for (Numerics numerics : kVariants) {
    const std::string variant = numerics_name(numerics);
    const bool required = numerics == Numerics::kRobust;
    for (const FurnaceCase& fc : furnace_cases()) {
      // A 1e-6 S gap is below the hit points' own error bound at this camera
      // distance (about 2e-6 S), so no offset resolves it: the spawned ray can
      // land in the core without meeting its surface. Leaving the core is then
      // a false hit and passes straight through (the medium stack's rule), so
      // no energy is lost at an interface, but the longer trees lose some at
      // the depth limit and cutoff beyond what the re-trace estimates. N16
      // measures the gap offsets do resolve (1e-5 relative); here it is
      // reported, not required.
      const bool case_required = required && fc.name != "core-gap";
      FurnaceStats stats;
      for (const Placement& p : grid) furnace_image(fc, p, numerics, size, stats);
      const std::string structure = fc.name + "/" + stats.structure;
      std::string dropped = "max dropped: depth " + format_g(stats.max_depth_drop) + ", cutoff " +
                            format_g(stats.max_cut_drop) + " (" + std::to_string(stats.retraced) +
                            " px re-traced";
      if (stats.too_big)
        dropped +=
            ", " + std::to_string(stats.too_big) + " of them too big, counted as unexplained";
      if (stats.not_reproduced)
        dropped += ", " + std::to_string(stats.not_reproduced) + " NOT reproduced";
      dropped += ")";
      ctx.report("N9", variant, structure, "px |p-1| > 1e-4 + dropped", stats.unexplained.count,
                 0.0, case_required,
                 sizes + "; " + dropped +
                     (stats.unexplained.count > 0 ? "; " + stats.unexplained.detail() : ""));
      ctx.report("N9", variant, structure, "px |p-1| > 1e-3 (worst image)", stats.worst_far,
                 kCloseShare * pixels, case_required,
                 "max |p-1| " + format_g(stats.max_dev) +
                     (stats.worst_far > 0 ? "; worst " + stats.worst_far_at : ""));
      if (!ctx.image_dir.empty())
        write_furnace(ctx.image_dir + "/n9_" + variant + "_" + fc.name + ".png",
                      stats.worst_far_film);
    }
  }
}

// ---------------------------------------------------------------------------
// N10: contact leaks.

namespace {

constexpr int kBounces = 8;

enum class ContactShape : uint8_t { kSphere, kGlass, kBox };

struct ContactCase {
  const char* name;
  ContactShape shape;
  double bottom;  ///< height of the object's lowest point above the table (times S)
};

constexpr ContactCase kContactCases[] = {
    {"sphere-on-plane", ContactShape::kSphere, 0.0},
    {"glass-on-table", ContactShape::kGlass, 0.0},  // its bottom face lies in the table
    {"box-1e-4-above", ContactShape::kBox, 1e-4},   // POV-Ray issue #125
};

/// A closed prism of `sides` sides about the y axis between heights y0 and y1,
/// every face wound outwards (a cylinder glass, or a box with 4 sides).
TestMesh prism(int sides, double radius, double phase, double y0, double y1) {
  TestMesh m;
  for (double y : {y0, y1})
    for (int i = 0; i < sides; ++i) {
      const double a = phase + 2.0 * kPi * i / sides;
      m.vertices.push_back({radius * std::cos(a), y, radius * std::sin(a)});
    }
  const uint32_t n = static_cast<uint32_t>(sides);
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
    if (i > 0 && j > 0) {
      m.triangles.push_back({0, i, j});
      m.triangles.push_back({n, n + i, n + j});
    }
  }
  // The solid is convex: face each triangle away from its centre.
  const DVec3 centre(0.0, 0.5 * (y0 + y1), 0.0);
  for (glm::uvec3& t : m.triangles) {
    const DVec3 a = m.vertices[t.x], b = m.vertices[t.y], c = m.vertices[t.z];
    if (glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0 - centre) < 0.0) std::swap(t.y, t.z);
  }
  return m;
}

Scene contact_scene(const ContactCase& cc, const Placement& p, Numerics numerics) {
  SceneBuilder b(std::string("N10 ") + cc.name);
  Material mirror;
  mirror.diffuse = mirror.ambient = Color(0.f);
  mirror.reflective = Color(1.f);
  b.add_plane(p.apply(DVec3(0.0)), DVec3(0.0, 1.0, 0.0), b.add_material(mirror));
  const uint32_t glass = b.add_material(dielectric(1.5f));
  const double y0 = cc.bottom;
  if (cc.shape == ContactShape::kSphere) {
    b.add_sphere(p.apply(DVec3(0.0, y0 + 1.0, 0.0)), p.scale * 1.0, glass);
  } else {
    const TestMesh m = cc.shape == ContactShape::kGlass
                           ? prism(24, 0.5, 0.0, y0, y0 + 1.0)
                           : prism(4, std::sqrt(0.5), kPi / 4, y0, y0 + 1.0);
    std::vector<DVec3> world;
    for (const DVec3& v : m.vertices) world.push_back(p.apply(v));
    const uint32_t mats[] = {glass};
    b.add_mesh(world, m.triangles, {}, mats);
  }
  CameraSpec cam;
  cam.eye = p.apply(DVec3(0.3, 2.0, 4.0));
  cam.look_at = p.apply(DVec3(0.0, 0.5, 0.0));
  b.set_camera(cam);
  Scene scene = b.finish();
  scene.geometry.numerics = numerics;
  return scene;
}

/// Paths start above the table: half from outside, aimed at the region where
/// object and table meet, half from inside the object, aimed at its underside
/// (the sphere's log-uniformly down to 1e-5 from the contact point, where the
/// gap to the table is far below any offset).
std::vector<std::pair<DVec3, DVec3>> contact_rays(const ContactCase& cc, size_t count,
                                                  uint64_t seed) {
  StressRng rng(seed);
  std::vector<std::pair<DVec3, DVec3>> rays;  // origin, target (unit coordinates)
  const double y0 = cc.bottom;
  for (size_t i = 0; i < count; ++i) {
    DVec3 from, to;
    if (i % 2 == 0) {
      DVec3 u = rng.unit_vector();
      u.y = 0.2 + std::abs(u.y);
      from = DVec3(0.0, 0.5, 0.0) + 3.0 * glm::normalize(u);
      to = {rng.uniform(-0.6, 0.6), y0 + rng.uniform(0.0, 0.6), rng.uniform(-0.6, 0.6)};
    } else if (cc.shape == ContactShape::kSphere) {
      from = DVec3(0.0, y0 + 1.0, 0.0) + rng.in_ball(0.7);
      const double rho = rng.log_uniform(-5.0, -0.3), phi = rng.uniform(0.0, 2.0 * kPi);
      to = {rho * std::cos(phi), y0 + 1.0 - std::sqrt(1.0 - rho * rho), rho * std::sin(phi)};
    } else {
      from = {rng.uniform(-0.3, 0.3), y0 + rng.uniform(0.2, 0.8), rng.uniform(-0.3, 0.3)};
      const double r = 0.48 * std::sqrt(rng.uniform()), phi = rng.uniform(0.0, 2.0 * kPi);
      to = {r * std::cos(phi), y0, r * std::sin(phi)};  // inside the glass's and the box's base
    }
    rays.push_back({from, to});
  }
  return rays;
}

/// The continuation of a path through surface point s in direction w, as the
/// integrator spawns it.
Ray spawn(Numerics numerics, const SurfaceInfo& s, Vec3 w) {
  return spawn_ray(numerics, s.p, s.p_error, s.n_outward, w);
}

/// Where a path first got below the table, and whether the point it was spawned
/// from (the last hit before the crossing) was within 8 times its own error
/// bound of the table: there float cannot tell the two surfaces apart, so no
/// offset can keep the path on the right side (NUMERICS.md 0 treats such
/// AMBIGUOUS cases as reported, not failed; N9 exempts points within 8 pError).
struct LeakResult {
  enum Kind : uint8_t { kNone, kHitBelow, kSpawnedBelow, kEscapedDown } kind = kNone;
  bool ambiguous = false;
};

/// Follows one path for up to kBounces hits: mirror reflection at the table,
/// refraction at the glass (reflection under total internal reflection and, to
/// vary the paths, one time in four). The table is a mirror and everything else
/// lies above it, so no vertex of a path may ever be below it: neither a hit
/// point farther below than its own error bound, nor a spawned origin at all,
/// nor the far end of a ray that leaves downwards without hitting anything
/// (the table is infinite).
LeakResult follow(const Geometry& g, const SceneIntersector& is, Ray ray, StressRng& rng) {
  const double table = g.plane_point[0].y;  // the table's normal is exactly +y
  bool near_table = false;  // the last hit was on the object, within 8 pError of the table
  for (int bounce = 0; bounce < kBounces; ++bounce) {
    Hit hit{ray.tmax};
    if (!is.intersect(ray, hit))
      return {ray.dir.y < 0.f ? LeakResult::kEscapedDown : LeakResult::kNone, near_table};
    const SurfaceInfo s = g.surface(ray, hit);
    const bool on_table = g.kind(hit.prim) == PrimKind::kPlane;
    const double height = double(s.p.y) - table, error = s.p_error.y;
    if (height < -error) return {LeakResult::kHitBelow, near_table};
    // A continuation from the table itself has no excuse to end up below it.
    near_table = !on_table && std::abs(height) <= 8.0 * error;
    const Vec3 wo = -glm::normalize(ray.dir);
    const bool entering = glm::dot(ray.dir, s.n_outward) < 0.f;
    const Vec3 n = entering ? s.n_outward : -s.n_outward;
    Vec3 w = reflect(wo, n);
    if (!on_table) {
      const std::optional<Vec3> t = refract(wo, n, entering ? 1.f / 1.5f : 1.5f);
      if (t && glm::dot(*t, n) < 0.f && rng.uniform() >= 0.25) w = *t;
    }
    ray = spawn(g.numerics, s, w);
    // The textbook origin is the hit point itself, known only to its error bound.
    const double slack = g.numerics == Numerics::kTextbook ? error : 0.0;
    if (double(ray.org.y) - table < -slack) return {LeakResult::kSpawnedBelow, near_table};
  }
  return {};
}

/// Height of the object's lowest float vertex (or sphere bottom) above the table.
double float_gap(const Geometry& g) {
  double lowest = INFINITY;
  for (const Vec3& v : g.positions) lowest = std::min(lowest, double(v.y));
  for (size_t i = 0; i < g.sphere_radius.size(); ++i)
    lowest = std::min(lowest, double(g.sphere_centre[i].y) - double(g.sphere_radius[i]));
  return lowest - double(g.plane_point[0].y);
}

}  // namespace

void stress_n10(StressContext& ctx) {
  const size_t count = ctx.pick<size_t>(2000, 100000);
  const std::vector<Placement> grid = placement_grid(!ctx.full());
  for (Numerics numerics : kVariants) {
    for (const ContactCase& cc : kContactCases) {
      WorstCase all, resolvable;
      size_t by_kind[4] = {};
      std::string gap_lost;
      uint64_t seed = 10;
      for (const Placement& p : grid) {
        const Scene scene = contact_scene(cc, p, numerics);
        const Geometry& g = scene.geometry;
        if (cc.bottom > 0.0 && float_gap(g) <= 0.0) {
          gap_lost += ' ';
          gap_lost += p.label();
        }
        const SceneIntersector is(g, build_accelerator("bvh", g));
        StressRng branch(seed);
        size_t here = 0, here_resolvable = 0;
        for (const auto& [from, to] : contact_rays(cc, count, seed++)) {
          const DVec3 o = p.apply(from) - scene.origin;
          const Vec3 dir(glm::normalize(p.apply(to) - p.apply(from)));
          const LeakResult leak = follow(g, is, Ray{Vec3(o), dir, 0.f, kInfinity}, branch);
          ++by_kind[leak.kind];
          here += leak.kind != LeakResult::kNone;
          here_resolvable += leak.kind != LeakResult::kNone && !leak.ambiguous;
        }
        all.add(double(here), p.label());
        resolvable.add(double(here_resolvable), p.label());
      }
      const std::string structure = std::string(cc.name) + "/bvh";
      const bool required = numerics == Numerics::kRobust;
      std::string detail = std::to_string(count) + " paths x " + std::to_string(grid.size()) +
                           " (S,O), <= " + std::to_string(kBounces) + " bounces";
      if (all.count > 0)
        detail += "; hit below " + std::to_string(by_kind[LeakResult::kHitBelow]) +
                  ", spawned below " + std::to_string(by_kind[LeakResult::kSpawnedBelow]) +
                  ", left downwards " + std::to_string(by_kind[LeakResult::kEscapedDown]) + "; " +
                  all.detail();
      if (!gap_lost.empty()) detail += "; no float gap at" + gap_lost;
      // Every robust leak starts from a hit within 8 pError of the table: at a
      // contact the real gap is below the hit point's own rounding, so no
      // offset can tell the sides apart there (the spec's N9 exempts the same
      // band). The required row counts the rest; the total is reported.
      ctx.report("N10", numerics_name(numerics), structure, "paths through the table (all)",
                 all.count, 0.0, false, detail);
      ctx.report("N10", numerics_name(numerics), structure,
                 "paths through, spawned > 8 pError off the table", resolvable.count, 0.0, required,
                 resolvable.detail());
    }
  }
}

}  // namespace whitted
