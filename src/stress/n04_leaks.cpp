// N4, N5, N17, N18 (NUMERICS.md H2, H9, H10): rays that must hit a closed
// mesh, structures that must agree with brute force, degenerate triangles that
// must neither hit nor poison a build, and axis-aligned rays on split planes.

#include "geometry/textbook.h"
#include "lab/oracle.h"
#include "stress/stress_util.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

namespace whitted {

namespace {

struct RaySet {
  std::string name;
  std::vector<Ray> rays;
};

/// The three sets of N4 from interior points within 0.5 S of the centre:
/// uniform directions, and directions aimed exactly at (float) vertices and at
/// edge midpoints computed in float: random directions almost never find a leak.
std::vector<RaySet> leak_rays(const TestMesh& mesh, const Geometry& g, const Placement& p,
                              DVec3 rebase, size_t n_random, size_t n_aimed, uint64_t seed) {
  StressRng rng(seed);
  const auto edges = mesh.edges();
  auto origin = [&] { return Vec3(p.apply(rng.in_ball(0.5)) - rebase); };
  std::vector<RaySet> sets(3);
  sets[0].name = "random";
  sets[1].name = "vertex";
  sets[2].name = "edge";
  for (size_t i = 0; i < n_random; ++i) sets[0].rays.push_back({origin(), Vec3(rng.unit_vector())});
  for (size_t i = 0; i < n_aimed; ++i) {
    const Vec3 o = origin();
    const Vec3 v = g.positions[rng.next() % g.positions.size()];
    sets[1].rays.push_back({o, v - o});
  }
  for (size_t i = 0; i < n_aimed; ++i) {
    const Vec3 o = origin();
    const auto [a, b] = edges[rng.next() % edges.size()];
    const Vec3 mid = 0.5f * (g.positions[a] + g.positions[b]);
    sets[2].rays.push_back({o, mid - o});
  }
  return sets;
}

template <class F>
size_t count_parallel(size_t n, F&& fails) {
  std::atomic<size_t> count{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const auto& r) {
    size_t local = 0;
    for (size_t i = r.begin(); i != r.end(); ++i) local += fails(i) ? 1 : 0;
    count += local;
  });
  return count.load();
}

/// Rays with no hit when brute-forced with Moller-Trumbore + a barycentric epsilon.
size_t mt_eps_misses(const Geometry& g, const std::vector<Ray>& rays, size_t limit) {
  return count_parallel(std::min(limit, rays.size()), [&](size_t i) {
    TriangleHit th;
    for (const glm::uvec3& t : g.tri_indices)
      if (intersect_triangle_mt(rays[i], g.positions[t.x], g.positions[t.y], g.positions[t.z], 0.f,
                                kInfinity, th, 1e-6f))
        return false;
    return true;
  });
}

struct LeakCounts {
  WorstCase misses;
  size_t rays = 0;
};

}  // namespace

void stress_n4(StressContext& ctx) {
  struct MeshCase {
    std::string name;
    TestMesh mesh;
  };
  const int ico_level = ctx.pick(4, 6), cube_n = ctx.pick(16, 64);
  const std::vector<MeshCase> meshes = {
      {"icosphere-" + std::to_string(ico_level), icosphere(ico_level)},
      {"cube-sphere-" + std::to_string(cube_n), cube_sphere(cube_n)}};
  const size_t n_random = ctx.pick<size_t>(1000, 1000000), n_aimed = ctx.pick<size_t>(1500, 100000);
  const size_t mt_eps_limit = ctx.pick<size_t>(1000, 5000);
  const size_t brute_force_rays = ctx.pick<size_t>(1000000, 2000);
  const std::vector<std::string> structures = stress_structures(true);

  // variant -> structure -> counts, in report order.
  std::vector<std::pair<std::string, std::string>> order;
  std::map<std::pair<std::string, std::string>, LeakCounts> counts;
  auto add = [&](const std::string& variant, const std::string& structure, size_t misses,
                 size_t rays, const std::string& where) {
    auto key = std::make_pair(variant, structure);
    if (!counts.count(key)) order.push_back(key);
    counts[key].misses.add(double(misses), where);
    counts[key].rays += rays;
  };

  uint64_t seed = 1;
  for (const MeshCase& mc : meshes) {
    for (const Placement& p : placement_grid(!ctx.full())) {
      // The product's path: the floating origin (here the mesh centre) is taken
      // off in double before the float conversion, as the scene builder does.
      // Without it, meshes far out at small S are destroyed by the conversion.
      for (bool rebase : {true, false}) {
        const DVec3 origin = rebase ? p.apply(DVec3(0.0)) : DVec3(0.0);
        Geometry g = mesh_geometry(mc.mesh, p, rebase, origin);
        const auto sets = leak_rays(mc.mesh, g, p, origin, n_random, n_aimed, seed++);
        const std::string robust = rebase ? "robust" : "robust-no-rebase";
        const bool counts_for_required = rebase || representable(p);
        for (const RaySet& set : sets) {
          const std::string where = mc.name + " " + p.label() + " " + set.name;
          // Brute force (list) takes the first brute_force_rays of each set only.
          auto rays_for = [&](const std::string& s) {
            return s == "list" ? std::min(set.rays.size(), brute_force_rays) : set.rays.size();
          };
          for (const std::string& s : structures) {
            if (!rebase && s != "bvh") continue;  // the float input, not traversal, is at stake
            const SceneIntersector is(g, build_stress_structure(s, g));
            const size_t n = rays_for(s);
            const size_t m = count_parallel(n, [&](size_t i) {
              Hit h{kInfinity};
              return !is.intersect(set.rays[i], h);
            });
            const std::string variant =
                s.starts_with("embree") ? s
                                        : (counts_for_required ? robust : robust + "(input lost)");
            add(variant, s.starts_with("embree") ? "embree" : s, m, n, where);
          }
          if (!rebase) continue;
          g.numerics = Numerics::kTextbook;
          for (const char* s : {"list", "bvh"}) {
            const SceneIntersector is(g, build_stress_structure(s, g));
            const size_t n = rays_for(s);
            const size_t m = count_parallel(n, [&](size_t i) {
              Hit h{kInfinity};
              return !is.intersect(set.rays[i], h);
            });
            add("textbook(MT)", s, m, n, where);
          }
          g.numerics = Numerics::kRobust;
          add("MT+1e-6", "list", mt_eps_misses(g, set.rays, mt_eps_limit),
              std::min(mt_eps_limit, set.rays.size()), where);
        }
      }
    }
  }
  for (const auto& key : order) {
    const LeakCounts& c = counts[key];
    const bool required = key.first == "robust" || key.first == "robust-no-rebase";
    ctx.report("N4", key.first, key.second, "rays with no hit", c.misses.count, 0.0, required,
               std::to_string(c.rays) + " rays; " + c.misses.detail());
  }
}

namespace {

struct Answer {
  bool hit = false;
  uint32_t prim = kNoPrimitive;
  float t = 0.f;
  bool operator==(const Answer&) const = default;
};

Answer closest(const SceneIntersector& is, const Ray& r) {
  Hit h{kInfinity};
  if (!is.intersect(r, h)) return {};
  return {true, h.prim, h.t};
}

/// A triangle soup of `n` small random triangles in the unit cube.
Geometry triangle_soup(size_t n, uint64_t seed) {
  StressRng rng(seed);
  Geometry g;
  const double size = 1.5 / std::cbrt(double(n));
  g.positions.reserve(3 * n + 1);
  for (size_t i = 0; i < n; ++i) {
    const DVec3 c(rng.uniform(), rng.uniform(), rng.uniform());
    for (int k = 0; k < 3; ++k) g.positions.push_back(Vec3(c + size * rng.unit_vector()));
    const uint32_t b = static_cast<uint32_t>(3 * i);
    g.tri_indices.push_back({b, b + 1, b + 2});
  }
  g.tri_material.assign(n, 0);
  g.tri_object.assign(n, 0);
  return g;
}

struct NamedStructure {
  std::string name;
  std::string options;  ///< AccelOptions entries, comma-separated
  std::string kind;
};

std::vector<NamedStructure> n5_structures() {
  return {{"bvh", "", "bvh"},
          {"bvh bins=4 leaf=1", "bvh.bins=4,bvh.max_leaf_size=1", "bvh"},
          {"bvh bins=32", "bvh.bins=32", "bvh"},
          {"bvh4", "", "bvh4"},
          {"kdtree", "", "kdtree"},
          {"octree", "", "octree"},
          {"grid", "", "grid"}};
}

Accelerator build_named(const NamedStructure& s, const Geometry& g) {
  AccelOptions o;
  size_t start = 0;
  while (start < s.options.size()) {
    size_t end = s.options.find(',', start);
    if (end == std::string::npos) end = s.options.size();
    o.set(s.options.substr(start, end - start));
    start = end + 1;
  }
  return build_accelerator(s.kind, g, o);
}

}  // namespace

void stress_n5(StressContext& ctx) {
  struct Case {
    std::string name;
    Geometry g;
    std::vector<Ray> rays;
    size_t brute_force_rays;  ///< rays checked against list; the rest against bvh
  };
  std::vector<Case> cases;
  {
    const TestMesh mesh = icosphere(ctx.pick(4, 6));
    for (const Placement& p : {Placement{1.0, 0.0}, Placement{1e3, 1e5}, Placement{0x1p-20, 1e7}}) {
      const DVec3 origin = p.apply(DVec3(0.0));
      Case c{"icosphere " + p.label(), mesh_geometry(mesh, p, true, origin), {}, 0};
      for (const RaySet& set : leak_rays(mesh, c.g, p, origin, ctx.pick<size_t>(1000, 100000),
                                         ctx.pick<size_t>(2000, 100000), 77))
        c.rays.insert(c.rays.end(), set.rays.begin(), set.rays.end());
      c.brute_force_rays = c.rays.size();
      cases.push_back(std::move(c));
    }
  }
  {
    const size_t n = ctx.pick<size_t>(20000, 1000000);
    Case c{"soup-" + std::to_string(n), triangle_soup(n, 5), {}, ctx.pick<size_t>(4000, 2000)};
    StressRng rng(6);
    for (size_t i = 0; i < ctx.pick<size_t>(4000, 1000000); ++i) {
      const Vec3 o(DVec3(rng.uniform(-0.5, 1.5), rng.uniform(-0.5, 1.5), rng.uniform(-0.5, 1.5)));
      c.rays.push_back({o, c.g.positions[rng.next() % c.g.positions.size()] - o});
    }
    cases.push_back(std::move(c));
  }
  // Brute force once per case: the closest hit and two shadow answers per ray.
  struct Reference {
    Answer closest;
    bool occluded[2];
  };
  auto shadow_ray = [](const Ray& ray, const Answer& want, int k) {
    // Up to the closest hit's distance and beyond it.
    const float tmax = want.hit ? (k ? 2.f * want.t : want.t) : (k ? 10.f : 1.f);
    return Ray{ray.org, ray.dir, 0.f, tmax};
  };
  std::vector<std::vector<Reference>> refs(cases.size());
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& c = cases[ci];
    const SceneIntersector list(c.g, build_accelerator("list", c.g));
    const SceneIntersector bvh(c.g, build_accelerator("bvh", c.g));
    refs[ci].resize(c.rays.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, c.rays.size(), 64), [&](const auto& r) {
      for (size_t i = r.begin(); i != r.end(); ++i) {
        const SceneIntersector& ref = i < c.brute_force_rays ? list : bvh;
        Reference& out = refs[ci][i];
        out.closest = closest(ref, c.rays[i]);
        for (int k = 0; k < 2; ++k)
          out.occluded[k] = ref.occluded(shadow_ray(c.rays[i], out.closest, k));
      }
    });
  }
  for (const NamedStructure& s : n5_structures()) {
    WorstCase closest_misses, closest_diffs, occluded_diffs;
    size_t rays = 0;
    for (size_t ci = 0; ci < cases.size(); ++ci) {
      const Case& c = cases[ci];
      const SceneIntersector is(c.g, build_named(s, c.g));
      std::atomic<size_t> misses{0}, diffs{0}, occ{0};
      tbb::parallel_for(tbb::blocked_range<size_t>(0, c.rays.size(), 64), [&](const auto& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
          const Reference& want = refs[ci][i];
          const Answer got = closest(is, c.rays[i]);
          if (want.closest.hit && !got.hit) ++misses;
          if (!(want.closest == got)) ++diffs;
          for (int k = 0; k < 2; ++k)
            if (want.occluded[k] != is.occluded(shadow_ray(c.rays[i], want.closest, k))) ++occ;
        }
      });
      closest_misses.add(double(misses), c.name);
      closest_diffs.add(double(diffs), c.name);
      occluded_diffs.add(double(occ), c.name);
      rays += c.rays.size();
    }
    const std::string d = std::to_string(rays) + " rays (" +
                          std::to_string(cases.back().brute_force_rays) +
                          " of the soup's against brute force, the rest against bvh); ";
    ctx.report("N5", "robust", s.name, "brute-force hits missed", closest_misses.count, 0, true,
               d + closest_misses.detail());
    ctx.report("N5", "robust", s.name, "closest hits != brute force", closest_diffs.count, 0, true,
               d + closest_diffs.detail());
    ctx.report("N5", "robust", s.name, "shadow answers != brute force", occluded_diffs.count, 0,
               true, d + occluded_diffs.detail());
  }
}

namespace {

/// A needle (area / perimeter^2 < 1e-12, NUMERICS.md N17) whose vertices are
/// exact floats near the unit sphere. Float coordinates near 1 are 2^-24 apart,
/// so an apex offset by a fraction of that from the long edge rounds onto it
/// (collinear, not a needle). Instead the long edge is (a, b) ulps in a plane
/// where both coordinates share the binade [0.5, 1) and the apex is the lattice
/// point with a y - b x = 1 (extended Euclid): the nearest a lattice point can
/// be to that line without lying on it, u^2 / L.
std::array<DVec3, 3> float_needle(StressRng& rng) {
  constexpr double u = 0x1p-24;
  for (;;) {
    const int i = int(rng.next() % 3), j = (i + 1 + int(rng.next() % 2)) % 3, k = 3 - i - j;
    DVec3 c(0.0);
    c[i] = std::round(rng.uniform(0.55, 0.68) * 4096.0) / 4096.0 * (rng.uniform() < 0.5 ? -1 : 1);
    c[j] = std::round(rng.uniform(0.55, 0.68) * 4096.0) / 4096.0 * (rng.uniform() < 0.5 ? -1 : 1);
    c[k] = std::round(rng.uniform(-0.4, 0.4) * 4096.0) / 4096.0;
    const double radius = glm::length(c);
    if (radius < 0.85 || radius > 1.0) continue;
    const int64_t a = int64_t(rng.uniform(0.5, 0.7) * 0.05 / u),
                  b = int64_t(rng.uniform(0.5, 0.7) * 0.05 / u);
    // Extended Euclid: x0, y0 with a y0 - b x0 = gcd(a, b); needs gcd 1.
    int64_t r0 = a, r1 = b, s0 = 1, s1 = 0, t0 = 0, t1 = 1;
    while (r1 != 0) {
      const int64_t q = r0 / r1;
      std::tie(r0, r1) = std::pair(r1, r0 - q * r1);
      std::tie(s0, s1) = std::pair(s1, s0 - q * s1);
      std::tie(t0, t1) = std::pair(t1, t0 - q * t1);
    }
    if (r0 != 1) continue;
    // s0 a + t0 b = 1, so (x, y) = (-t0, s0) has a y - b x = 1; slide it along
    // (a, b) to the middle of the edge.
    int64_t x = -t0, y = s0;
    const double along = (double(x) * double(a) + double(y) * double(b)) /
                         (double(a) * double(a) + double(b) * double(b));
    const int64_t shift = int64_t(std::llround(0.5 - along));
    x += shift * a;
    y += shift * b;
    DVec3 p1 = c, apex = c;
    p1[i] += double(a) * u;
    p1[j] += double(b) * u;
    apex[i] += double(x) * u;
    apex[j] += double(y) * u;
    const std::array<DVec3, 3> v = {c, p1, apex};
    bool exact = true;
    for (const DVec3& p : v) exact = exact && DVec3(Vec3(p)) == p;
    const DVec3 cross = glm::cross(v[1] - v[0], v[2] - v[0]);
    const double perimeter =
        glm::length(v[1] - v[0]) + glm::length(v[2] - v[1]) + glm::length(v[0] - v[2]);
    const double ratio = 0.5 * glm::length(cross) / (perimeter * perimeter);
    if (exact && ratio > 0 && ratio < 1e-12) return v;
  }
}

}  // namespace

void stress_n17(StressContext& ctx) {
  const TestMesh clean = icosphere(ctx.pick(4, 6));
  const uint32_t n_clean = static_cast<uint32_t>(clean.triangles.size());
  TestMesh dirty = clean;
  StressRng rng(17);
  enum Kind { kZeroArea, kCollinear, kNeedle, kNaN, kInf, kHuge, kKinds };
  std::vector<int> kind_of;  // per injected triangle
  const uint32_t per_kind = std::max(1u, n_clean / 100);
  auto vertex = [&](DVec3 v) {
    dirty.vertices.push_back(v);
    return static_cast<uint32_t>(dirty.vertices.size() - 1);
  };
  // On a 2^-12 lattice, so c + 0.375 e is exact in float: collinear really is.
  auto snap = [](DVec3 v) { return glm::round(v * 4096.0) / 4096.0; };
  for (int k = 0; k < kKinds; ++k)
    for (uint32_t i = 0; i < per_kind; ++i) {
      // Near the surface, about three of the level-6 mesh's edges long: junk
      // where the rays go, not a second object across the interior.
      const DVec3 c = snap(rng.unit_vector() * rng.uniform(0.9, 1.0));
      const DVec3 e = snap(rng.unit_vector() * 0.05), f = rng.unit_vector() * 0.05;
      glm::uvec3 t;
      switch (k) {
        case kZeroArea: {
          const uint32_t a = rng.next() % clean.vertices.size();
          t = {a, a, static_cast<uint32_t>(rng.next() % clean.vertices.size())};
          break;
        }
        case kCollinear:
          t = {vertex(c), vertex(c + e), vertex(c + 0.375 * e)};  // exact in float
          break;
        case kNeedle: {
          const std::array<DVec3, 3> v = float_needle(rng);
          t = {vertex(v[0]), vertex(v[1]), vertex(v[2])};
          break;
        }
        case kNaN:
          t = {vertex(c), vertex(c + e), vertex(DVec3(NAN, c.y, c.z))};
          break;
        case kInf:
          t = {vertex(c), vertex(DVec3(c.x, INFINITY, c.z)), vertex(c + f)};
          break;
        default:
          t = {vertex(c), vertex(c + e), vertex(c + DVec3(2e18, 0.0, 0.0))};
          break;
      }
      dirty.triangles.push_back(t);
      kind_of.push_back(k);
    }
  const Geometry g_clean = mesh_geometry(clean, {});
  const Geometry g = mesh_geometry(dirty, {});
  std::vector<Ray> rays;
  for (const RaySet& set : leak_rays(clean, g_clean, {}, DVec3(0.0), ctx.pick<size_t>(2000, 100000),
                                     ctx.pick<size_t>(2000, 100000), 171))
    rays.insert(rays.end(), set.rays.begin(), set.rays.end());
  // Rays straight at the degenerate triangles' (finite) vertices and centroids.
  std::vector<Ray> at_bad;
  for (size_t i = 0; i < kind_of.size(); ++i) {
    const glm::uvec3 t = dirty.triangles[n_clean + i];
    for (int v = 0; v < 3; ++v) {
      const Vec3 target = g.positions[t[v]];
      if (!is_finite(target) || max_component(abs(target)) > 1e18f) continue;
      const Vec3 o(rng.in_ball(0.1));
      at_bad.push_back({o, target - o});
    }
  }
  // Which injected triangles the structures keep (each kind's count).
  std::vector<Aabb> boxes;
  std::vector<Vec3> centres;
  g.bounds(boxes, centres);
  size_t kept[kKinds] = {};
  for (size_t i = 0; i < kind_of.size(); ++i) {
    const Aabb& b = boxes[n_clean + i];
    kept[kind_of[i]] += b.finite() && !b.empty();
  }
  std::string kept_list;
  const char* kind_name[kKinds] = {"zero-area", "collinear", "needle", "NaN", "Inf", "huge"};
  for (int k = 0; k < kKinds; ++k)
    kept_list += std::string(k ? ", " : "") + kind_name[k] + " " + std::to_string(kept[k]);
  const std::string detail = std::to_string(per_kind) + " of each kind per " +
                             std::to_string(n_clean) + " triangles (kept: " + kept_list + "); " +
                             std::to_string(rays.size() + at_bad.size()) + " rays";
  for (const std::string& s : stress_structures(true)) {
    bool built = true;
    size_t bad_hits = 0, nan_out = 0, leaks = 0;
    double nodes_clean = 0, nodes_dirty = 0;
    try {
      const SceneIntersector is(g, build_stress_structure(s, g));
      const SceneIntersector is_clean(g_clean, build_stress_structure(s, g_clean));
      // Brute force (list) takes every 20th ray at full size.
      const size_t stride = s == "list" && ctx.full() ? 20 : 1;
      for (const std::vector<Ray>* set : {&rays, &at_bad})
        for (size_t ri = 0; ri < set->size(); ri += stride) {
          const Ray& r = (*set)[ri];
          Hit h{kInfinity};
          const bool found = is.intersect(r, h);
          if (set == &rays) {
            if (!found) ++leaks;
            if (!s.starts_with("embree")) {
              TraversalStats sd, sc;
              Hit a{kInfinity}, b{kInfinity};
              is.intersect(r, a, sd);
              is_clean.intersect(r, b, sc);
              nodes_dirty += double(sd.nodes);
              nodes_clean += double(sc.nodes);
            }
          }
          if (!found) continue;
          if (h.prim >= n_clean && kind_of[h.prim - n_clean] != kNeedle &&
              kind_of[h.prim - n_clean] != kHuge)
            ++bad_hits;
          const SurfaceInfo si = g.surface(r, h);
          if (!std::isfinite(h.t) || !std::isfinite(h.b1) || !std::isfinite(h.b2) ||
              !is_finite(si.n_outward) || !is_finite(si.p))
            ++nan_out;
        }
    } catch (const std::exception&) {
      built = false;
    }
    const std::string variant = s.starts_with("embree") ? s : "robust";
    const std::string structure = s.starts_with("embree") ? "embree" : s;
    const bool req = !s.starts_with("embree");
    ctx.report("N17", variant, structure, "build failed", built ? 0 : 1, 0, req, detail);
    ctx.report("N17", variant, structure, "hits on degenerate triangles", double(bad_hits), 0, req,
               "zero-area, collinear, NaN, Inf");
    ctx.report("N17", variant, structure, "NaN/Inf in t, uv, n or p", double(nan_out), 0, req);
    ctx.report("N17", variant, structure, "leaks (N4 rays with no hit)", double(leaks), 0, req);
    if (req)
      ctx.report("N17", variant, structure, "node visits vs clean mesh (x)",
                 nodes_clean > 0 ? nodes_dirty / nodes_clean : 1.0, 1.1, true,
                 "node visits per ray over the N4 rays");
  }
  // pbrt-v4's TEST(Triangle, BadCases): a nearly collinear triangle that must not be hit.
  {
    Geometry bad;
    bad.positions = {Vec3(-1113.45459f, -79.049614f, -56.2431908f),
                     Vec3(-1113.45459f, -87.0922699f, -56.2431908f),
                     Vec3(-1113.45459f, -79.2090149f, -56.2431908f)};
    bad.positions.reserve(4);
    bad.tri_indices = {{0, 1, 2}};
    bad.tri_material = {0};
    bad.tri_object = {0};
    // (pbrt-v4's third Ray argument, 0.9999, is the time; tMax is infinite.)
    const Ray r{Vec3(-1081.47925f, 99.9999542f, 87.7701111f),
                Vec3(-32.1072998f, -183.355865f, -144.607635f)};
    for (Numerics n : {Numerics::kRobust, Numerics::kTextbook}) {
      bad.numerics = n;
      const SceneIntersector is(bad, build_accelerator("list", bad));
      Hit h{r.tmax};
      const bool hit = is.intersect(r, h);
      ctx.report("N17", numerics_name(n), "list", "pbrt BadCases triangle hit", hit ? 1 : 0, 0,
                 n == Numerics::kRobust);
    }
  }
}

void stress_n18(StressContext& ctx) {
  // Unit cubes on integer coordinates in an 8^3 lattice (about a third filled),
  // so every structure's split planes and cell walls fall on the same integers
  // the rays start on.
  const int n = 8;
  StressRng rng(18);
  TestMesh lattice;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) {
        if (rng.uniform() > 0.33) continue;
        const uint32_t b = static_cast<uint32_t>(lattice.vertices.size());
        for (int c = 0; c < 8; ++c)
          lattice.vertices.push_back(DVec3(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1)));
        const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                 {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
        for (const auto& f : faces) {
          lattice.triangles.push_back({b + f[0], b + f[1], b + f[2]});
          lattice.triangles.push_back({b + f[0], b + f[2], b + f[3]});
        }
      }
  const Geometry g = mesh_geometry(lattice, {});
  std::vector<Ray> rays;
  const float others[] = {0.f, -0.f, 1e-40f, -1e-40f};
  for (size_t i = 0; i < ctx.pick<size_t>(8000, 1000000); ++i) {
    const int axis = int(rng.next() % 3);
    Vec3 d;
    for (int a = 0; a < 3; ++a) d[a] = others[rng.next() % 4];
    d[axis] = rng.next() % 2 ? 1.f : -1.f;
    const bool half = rng.next() % 2;
    Vec3 o;
    for (int a = 0; a < 3; ++a)
      o[a] = float(int(rng.next() % (n + 3)) - 1) + (half && a != axis ? 0.5f : 0.f);
    rays.push_back({o, d});
  }
  const SceneIntersector list(g, build_accelerator("list", g));
  for (const std::string& s : stress_structures(true)) {
    if (s == "list") continue;
    const SceneIntersector is(g, build_stress_structure(s, g));
    const bool in_house = !s.starts_with("embree");
    std::atomic<size_t> diffs{0}, refuted{0}, nan_out{0}, long_walks{0};
    const int max_steps =
        s == "grid" ? std::get<Grid>(build_accelerator("grid", g)).max_steps() : 0;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 256), [&](const auto& r) {
      for (size_t i = r.begin(); i != r.end(); ++i) {
        const Ray& ray = rays[i];
        const Answer want = closest(list, ray);
        Hit h{kInfinity};
        TraversalStats st;
        const bool found = in_house ? is.intersect(ray, h, st) : is.intersect(ray, h);
        const Answer got = found ? Answer{true, h.prim, h.t} : Answer{};
        if (found && (!std::isfinite(h.t) || !std::isfinite(h.b1) || !std::isfinite(h.b2)))
          ++nan_out;
        if (max_steps && st.nodes > uint64_t(max_steps)) ++long_walks;
        if (want == got) continue;
        ++diffs;
        // A disagreement counts against the structure unless the oracle calls it a tie.
        const OracleAnswer o = oracle_closest(g, ray);
        if (o.verdict == OracleVerdict::kAmbiguous) continue;
        const bool got_right =
            o.verdict == OracleVerdict::kHit ? got.hit && got.prim == o.prim : !got.hit;
        if (!got_right) ++refuted;
      }
    });
    const std::string variant = in_house ? "robust" : s;
    const std::string structure = in_house ? s : "embree";
    const std::string d = std::to_string(rays.size()) + " axis-aligned rays";
    ctx.report("N18", variant, structure, "disagreements with brute force refuted by oracle",
               double(refuted), 0, in_house, d);
    if (in_house)
      ctx.report("N18", variant, structure, "answers != brute force (any)", double(diffs), 0, true,
                 d);
    ctx.report("N18", variant, structure, "NaN in t or uv", double(nan_out), 0, in_house);
    if (max_steps)
      ctx.report("N18", variant, structure, "DDA walks over Nx+Ny+Nz+3 cells", double(long_walks),
                 0, true, "bound " + std::to_string(max_steps));
    if (in_house) {
      size_t worst = 0;
      for (Vec3 d0 : {Vec3(0.f), Vec3(NAN, 0.f, 1.f), Vec3(1.f, NAN, NAN)}) {
        TraversalStats closest_stats, shadow_stats;
        Hit h{kInfinity};
        is.intersect({Vec3(4.f), d0}, h, closest_stats);
        is.occluded({Vec3(4.f), d0, 0.f, kInfinity}, shadow_stats);
        worst = std::max<size_t>({worst, closest_stats.nodes, shadow_stats.nodes});
      }
      ctx.report("N18", variant, structure, "node visits for a zero/NaN direction", double(worst),
                 1, true, "worst of intersect and occluded");
    }
  }
}

}  // namespace whitted
