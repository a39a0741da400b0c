// N19 (coincident interfaces): media that touch. Rays walk straight through
// pairs of solids that share a face (glass/water, glass/glass), a liquid in a
// glass with an air gap of 1e-6 S, and an ice cube floating half inside water
// (higher priority), at every (S, O) of the grid, in both object orders, and
// each crossing's medium is compared with the one the geometry says comes
// next. The robust path (render/interfaces.h: a second query over the hit's
// error bound) must get every ray right; the same walk without that query is
// the baseline that shows why it is needed.

#include "geometry/offset.h"
#include "render/interfaces.h"
#include "scene/builder.h"
#include "stress/stress_util.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace whitted {

namespace {

struct Box {
  const char* medium;  ///< material name; also what the walk reports
  DVec3 lo, hi;
  float ior;
  int priority;
};

/// One family of rays through one arrangement: where they start, where they
/// aim (both boxes in local units, sampled uniformly), and the media each ray
/// must report after its real crossings ("air?" may be absent: a gap thinner
/// than the error bound is one interface).
struct Case {
  const char* name;
  std::vector<Box> boxes;
  DVec3 from_lo, from_hi, to_lo, to_hi;
  std::vector<std::string> expected;
};

std::vector<Case> cases() {
  const double gap = 1e-6;
  return {
      {"glass/water",
       {{"glass", DVec3(-1, -4, -4), DVec3(0, 4, 4), 1.5f, 0},
        {"water", DVec3(0, -4, -4), DVec3(1, 4, 4), 1.33f, 0}},
       DVec3(-2, -1, -1),
       DVec3(-2, 1, 1),
       DVec3(0, -1, -1),
       DVec3(0, 1, 1),
       {"glass", "water", "air"}},
      {"glass/glass",
       {{"glass", DVec3(-1, -4, -4), DVec3(0, 4, 4), 1.5f, 0},
        {"glass-b", DVec3(0, -4, -4), DVec3(1, 4, 4), 1.5f, 0}},
       DVec3(-2, -1, -1),
       DVec3(-2, 1, 1),
       DVec3(0, -1, -1),
       DVec3(0, 1, 1),
       {"glass", "glass-b", "air"}},
      {"air gap 1e-6 S",
       {{"glass", DVec3(-1, -4, -4), DVec3(0, 4, 4), 1.5f, 0},
        {"liquid", DVec3(gap, -4, -4), DVec3(1 + gap, 4, 4), 1.33f, 0}},
       DVec3(-2, -1, -1),
       DVec3(-2, 1, 1),
       DVec3(0, -1, -1),
       DVec3(0, 1, 1),
       {"glass", "air?", "liquid", "air"}},
      {"ice in water",
       {{"water", DVec3(-2, -2, -2), DVec3(2, 1, 2), 1.33f, 0},
        {"ice", DVec3(-0.5, 0.5, -0.5), DVec3(0.5, 1.5, 0.5), 1.31f, 1}},
       DVec3(-0.3, -3, -0.3),
       DVec3(0.3, -3, 0.3),
       DVec3(-0.3, 1, -0.3),
       DVec3(0.3, 1, 0.3),
       {"water", "ice", "air"}},
      {"ice above water",
       {{"water", DVec3(-2, -2, -2), DVec3(2, 1, 2), 1.33f, 0},
        {"ice", DVec3(-0.5, 0.5, -0.5), DVec3(0.5, 1.5, 0.5), 1.31f, 1}},
       DVec3(-3, 1.15, -0.3),
       DVec3(-3, 1.35, 0.3),
       DVec3(0, 1.15, -0.3),
       DVec3(0, 1.35, 0.3),
       {"ice", "air"}},
  };
}

/// A rotation of the unit frame, from two random unit vectors (double).
DMat3 random_rotation(StressRng& rng) {
  const DVec3 a = rng.unit_vector();
  DVec3 b = rng.unit_vector();
  b = glm::normalize(b - glm::dot(a, b) * a);
  return DMat3(a, b, glm::cross(a, b));
}

/// The boxes, each a closed 12-triangle mesh with its own object and material,
/// rotated by `rot`, then placed; no floating origin, so far offsets stay far.
Scene case_scene(const Case& c, bool reversed, const DMat3& rot, const Placement& p) {
  SceneBuilder b("N19");
  b.set_floating_origin(false);
  for (size_t k = 0; k < c.boxes.size(); ++k) {
    const Box& box = c.boxes[reversed ? c.boxes.size() - 1 - k : k];
    Material m = default_material();
    m.name = box.medium;
    m.diffuse = m.ambient = Color(0.f);
    m.transmissive = Color(1.f);
    m.fresnel = true;
    m.ior = box.ior;
    m.priority = box.priority;
    const uint32_t material = b.add_material(m);
    std::vector<DVec3> v;
    for (int i = 0; i < 8; ++i) {
      const DVec3 local(i & 1 ? box.hi.x : box.lo.x, i & 2 ? box.hi.y : box.lo.y,
                        i & 4 ? box.hi.z : box.lo.z);
      v.push_back(p.apply(rot * local));
    }
    static const uint32_t kQuads[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                          {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
    const DVec3 centre = p.apply(rot * ((box.lo + box.hi) / 2.0));
    std::vector<glm::uvec3> tris;
    for (const auto& q : kQuads)
      for (int t = 0; t < 2; ++t) {
        glm::uvec3 tri(q[0], q[1 + t], q[2 + t]);
        const DVec3 n = glm::cross(v[tri.y] - v[tri.x], v[tri.z] - v[tri.x]);
        if (glm::dot(n, v[tri.x] - centre) < 0) std::swap(tri.y, tri.z);
        tris.push_back(tri);
      }
    const uint32_t mats[1] = {material};
    b.add_mesh(v, tris, {}, mats);
  }
  CameraSpec cam;
  cam.eye = p.apply(DVec3(0, 0, 10));
  cam.look_at = p.apply(DVec3(0.0));
  b.set_camera(cam);
  return b.finish();
}

std::string medium_name(const Scene& s, const MediumStack& m) {
  const int i = m.current();
  if (i < 0) return "air";
  return s.materials[m.current_material()].name;
}

/// The media after each real crossing of a straight walk, as the integrator
/// walks: false hits passed on the same ray, real crossings spawned past both
/// surfaces; "stack" appended when media are left over at the end.
std::vector<std::string> walk(const Scene& s, const InterfaceResolver& resolver,
                              const SceneIntersector& isect, Ray r) {
  std::vector<std::string> seen;
  MediumStack media;
  const Numerics numerics = s.geometry.numerics;
  for (int k = 0; k < 16; ++k) {
    Hit hit{r.tmax};
    if (!isect.intersect(r, hit)) break;
    const SurfaceInfo si = s.geometry.surface(r, hit);
    const Crossing c = resolver.resolve(r, hit, si, media);
    media = c.after;
    if (!c.real) {
      r.tmin = c.t_far;
      continue;
    }
    seen.push_back(medium_name(s, media));
    r = spawn_ray(numerics, c.surface.p, c.surface.p_error, c.surface.n_outward, r.dir);
  }
  if (media.size() > 0) seen.push_back("stack");
  return seen;
}

bool matches(const std::vector<std::string>& seen, const std::vector<std::string>& expected) {
  size_t i = 0;
  for (const std::string& e : expected) {
    const bool optional = e.back() == '?';
    const std::string name = optional ? e.substr(0, e.size() - 1) : e;
    if (i < seen.size() && seen[i] == name) {
      ++i;
    } else if (!optional) {
      return false;
    }
  }
  return i == seen.size();
}

}  // namespace

void stress_n19(StressContext& ctx) {
  const int rays = ctx.pick(64, 400);
  const std::vector<Placement> grid = placement_grid(!ctx.full());
  for (const Case& c : cases()) {
    for (const std::string& structure : stress_structures(true)) {
      WorstCase robust, baseline;
      uint64_t walked = 0;
      int skipped = 0;
      for (const Placement& p : grid) {
        if (!representable(p)) {
          ++skipped;
          continue;
        }
        StressRng rng(1900 + static_cast<uint64_t>(p.scale * 7 + p.offset));
        const DMat3 rot = random_rotation(rng);
        for (bool reversed : {false, true}) {
          const Scene s = case_scene(c, reversed, rot, p);
          const SceneIntersector isect(s.geometry, build_stress_structure(structure, s.geometry));
          const InterfaceResolver with_query(isect, s.materials, true);
          const InterfaceResolver without(isect, s.materials, false);
          double wrong = 0, wrong_baseline = 0;
          StressRng ray_rng(77 + static_cast<uint64_t>(reversed));
          for (int i = 0; i < rays; ++i) {
            auto lerp = [&](DVec3 lo, DVec3 hi) {
              return DVec3(ray_rng.uniform(lo.x, hi.x), ray_rng.uniform(lo.y, hi.y),
                           ray_rng.uniform(lo.z, hi.z));
            };
            const DVec3 from = p.apply(rot * lerp(c.from_lo, c.from_hi));
            const DVec3 to = p.apply(rot * lerp(c.to_lo, c.to_hi));
            const Ray r{Vec3(from), Vec3(glm::normalize(to - from)), 0.f, kInfinity};
            const std::vector<std::string> got = walk(s, with_query, isect, r);
            wrong += !matches(got, c.expected);
            wrong_baseline += !matches(walk(s, without, isect, r), c.expected);
            ++walked;
          }
          const std::string label = p.label() + (reversed ? " reversed" : "");
          robust.add(wrong, label);
          baseline.add(wrong_baseline, label);
        }
      }
      char sizes[96];
      std::snprintf(sizes, sizeof sizes, "%s: %llu rays, %d placements not representable", c.name,
                    static_cast<unsigned long long>(walked), skipped);
      const std::string where = robust.detail().empty() ? "" : ", " + robust.detail();
      // Embree's own arithmetic decides its hits: reported, not required (as N4).
      ctx.report("N19", "robust", structure, "rays with a wrong medium", robust.count, 0,
                 !structure.starts_with("embree"), sizes + where);
      const std::string bwhere = baseline.detail().empty() ? "" : ", " + baseline.detail();
      ctx.report("N19", "no-second-query", structure, "rays with a wrong medium", baseline.count, 0,
                 false, sizes + bwhere);
    }
  }
}

}  // namespace whitted
