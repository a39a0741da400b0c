#include "stress/stress_util.h"

#include "core/rng.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace whitted {

uint64_t StressRng::next() {
  state_ += 0x9E3779B97F4A7C15ull;
  return mix64(state_);
}

double StressRng::uniform() {
  return static_cast<double>(next() >> 11) * 0x1p-53;
}

double StressRng::log_uniform(double lo_exp, double hi_exp) {
  return std::pow(10.0, uniform(lo_exp, hi_exp));
}

DVec3 StressRng::unit_vector() {
  const double z = uniform(-1.0, 1.0);
  const double phi = uniform(0.0, 2.0 * kPi);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

DVec3 StressRng::in_ball(double radius) {
  return unit_vector() * (radius * std::cbrt(uniform()));
}

std::string Placement::label() const {
  char buf[64];
  auto fmt = [](double v, char* out, size_t n) {
    const double l = std::log2(v);
    if (v != 1.0 && l == std::round(l) && std::abs(l) >= 10)
      std::snprintf(out, n, "2^%d", static_cast<int>(l));
    else
      std::snprintf(out, n, "%g", v);
  };
  char s[24], o[24];
  fmt(scale, s, sizeof s);
  std::snprintf(o, sizeof o, "%g", offset);
  std::snprintf(buf, sizeof buf, "S=%s O=%s", s, o);
  return buf;
}

std::vector<Placement> placement_grid(bool quick) {
  const double scales[] = {0x1p-20, 1e-3, 1.0, 1e3, 0x1p20};
  const double offsets[] = {0.0, 1e3, 1e5, 1e6, 1e7};
  std::vector<Placement> out;
  for (double s : scales)
    for (double o : offsets) {
      const bool corner_or_centre =
          ((s == scales[0] || s == scales[4] || s == 1.0) && (o == 0.0 || o == 1e7)) ||
          (s == 1.0 && o == 1e5);
      if (!quick || corner_or_centre) out.push_back({s, o});
    }
  return out;
}

bool representable(const Placement& p, double cells) {
  if (p.offset == 0.0) return true;
  const float o = static_cast<float>(p.offset);
  const double ulp = double(next_float_up(o)) - double(o);
  return p.scale >= cells * ulp;
}

std::vector<std::pair<uint32_t, uint32_t>> TestMesh::edges() const {
  std::map<std::pair<uint32_t, uint32_t>, int> seen;
  std::vector<std::pair<uint32_t, uint32_t>> out;
  for (const glm::uvec3& t : triangles)
    for (int e = 0; e < 3; ++e) {
      uint32_t a = t[e], b = t[(e + 1) % 3];
      if (a > b) std::swap(a, b);
      if (seen[{a, b}]++ == 0) out.push_back({a, b});
    }
  return out;
}

TestMesh icosphere(int level) {
  TestMesh m;
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  const double base[12][3] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                              {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                              {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (const auto& v : base) m.vertices.push_back(glm::normalize(DVec3(v[0], v[1], v[2])));
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back(glm::normalize(0.5 * (m.vertices[a] + m.vertices[b])));
      const uint32_t id = static_cast<uint32_t>(m.vertices.size() - 1);
      mid[key] = id;
      return id;
    };
    std::vector<glm::uvec3> next;
    next.reserve(m.triangles.size() * 4);
    for (const glm::uvec3& t : m.triangles) {
      const uint32_t a = midpoint(t.x, t.y), b = midpoint(t.y, t.z), c = midpoint(t.z, t.x);
      next.push_back({t.x, a, c});
      next.push_back({t.y, b, a});
      next.push_back({t.z, c, b});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
  return m;
}

TestMesh cube_sphere(int n) {
  TestMesh m;
  std::map<std::tuple<int, int, int>, uint32_t> index;  // welded by integer cube coordinates
  auto vertex = [&](int x, int y, int z) {
    auto key = std::make_tuple(x, y, z);
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const DVec3 c = DVec3(x, y, z) * (2.0 / n) - 1.0;
    m.vertices.push_back(glm::normalize(c));
    const uint32_t id = static_cast<uint32_t>(m.vertices.size() - 1);
    index[key] = id;
    return id;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto at = [&](int a, int b) {
            int p[3];
            p[axis] = side ? n : 0;
            p[(axis + 1) % 3] = a;
            p[(axis + 2) % 3] = b;
            return vertex(p[0], p[1], p[2]);
          };
          const uint32_t v00 = at(i, j), v10 = at(i + 1, j), v01 = at(i, j + 1),
                         v11 = at(i + 1, j + 1);
          m.triangles.push_back({v00, v10, v11});
          m.triangles.push_back({v00, v11, v01});
        }
  return m;
}

Geometry mesh_geometry(const TestMesh& mesh, const Placement& p, bool rebase, DVec3 rebase_origin) {
  Geometry g;
  // One spare element: Embree reads each vertex as 16 bytes.
  g.positions.reserve(mesh.vertices.size() + 1);
  for (const DVec3& v : mesh.vertices)
    g.positions.push_back(Vec3(p.apply(v) - (rebase ? rebase_origin : DVec3(0.0))));
  g.tri_indices = mesh.triangles;
  g.tri_material.assign(mesh.triangles.size(), 0);
  g.tri_object.assign(mesh.triangles.size(), 0);
  return g;
}

std::vector<std::string> stress_structures(bool with_embree) {
  std::vector<std::string> s = {"list", "bvh", "bvh4", "kdtree", "octree", "grid"};
  if (with_embree) {
    s.push_back("embree");
    s.push_back("embree-robust");
  }
  return s;
}

Accelerator build_stress_structure(const std::string& name, const Geometry& g) {
  AccelOptions options;
  if (name == "embree-robust") {
    options.set("embree.robust=true");
    options.set("embree.quality=high");
    return build_accelerator("embree", g, options);
  }
  return build_accelerator(name, g, options);
}

}  // namespace whitted
