#include "accel/clip.h"

#include <array>
#include <cmath>

namespace whitted {

Aabb clip_to_cell(const Geometry& g, uint32_t prim, const Aabb& b, const Aabb& cell) {
  Aabb out;
  for (int a = 0; a < 3; ++a)
    if (b.lo[a] > cell.hi[a] || b.hi[a] < cell.lo[a]) return Aabb{};
  if (g.kind(prim) == PrimKind::kTriangle) {
    // A triangle clipped by six planes has at most 9 vertices: no allocation.
    // Only planes the triangle's box crosses can change it, and inside a
    // node most triangles cross one at most.
    const glm::uvec3 t = g.tri_indices[prim];
    std::array<DVec3, 12> buf_a{DVec3(g.positions[t.x]), DVec3(g.positions[t.y]),
                                DVec3(g.positions[t.z])},
        buf_b;
    DVec3* poly = buf_a.data();
    DVec3* next = buf_b.data();
    size_t count = 3;
    for (int a = 0; a < 3 && count > 0; ++a)
      for (int side = 0; side < 2 && count > 0; ++side) {
        const double plane = side ? cell.hi[a] : cell.lo[a];
        if (side ? b.hi[a] <= cell.hi[a] : b.lo[a] >= cell.lo[a]) continue;
        auto inside = [&](const DVec3& p) { return side ? p[a] <= plane : p[a] >= plane; };
        size_t m = 0;
        for (size_t i = 0; i < count; ++i) {
          const DVec3& p = poly[i];
          const DVec3& q = poly[(i + 1) % count];
          if (inside(p)) next[m++] = p;
          if (inside(p) != inside(q)) {
            const double s = (plane - p[a]) / (q[a] - p[a]);
            DVec3 x = p + s * (q - p);
            x[a] = plane;
            next[m++] = x;
          }
        }
        std::swap(poly, next);
        count = m;
      }
    for (size_t i = 0; i < count; ++i) out.extend(Vec3(poly[i]));
    if (out.empty()) return Aabb{};
  } else {
    out = b;
  }
  const Vec3 eps = 1e-6f * (out.extent() + abs(out.lo) + abs(out.hi));
  out.lo = glm::max(out.lo - eps, cell.lo);
  out.hi = glm::min(out.hi + eps, cell.hi);
  return out.empty() ? Aabb{} : out;
}

bool touches_cell(const Geometry& g, uint32_t prim, const Aabb& prim_box, const Aabb& cell) {
  const Vec3 eps = 1e-6f * (cell.extent() + abs(cell.lo) + abs(cell.hi));
  const Aabb wide{cell.lo - eps, cell.hi + eps};
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    if (prim_box.lo[a] > wide.hi[a] || prim_box.hi[a] < wide.lo[a]) return false;
    inside = inside && prim_box.lo[a] >= wide.lo[a] && prim_box.hi[a] <= wide.hi[a];
  }
  if (inside) return true;
  if (g.kind(prim) == PrimKind::kTriangle) {
    // Most cells in a large triangle's box miss its plane, and that test is
    // cheap: the box's projection radius on the normal (in double, far inside eps).
    const glm::uvec3 t = g.tri_indices[prim];
    const DVec3 p0(g.positions[t.x]), p1(g.positions[t.y]), p2(g.positions[t.z]);
    const DVec3 n = glm::cross(p1 - p0, p2 - p0);
    const DVec3 c = 0.5 * (DVec3(wide.lo) + DVec3(wide.hi));
    const DVec3 h = 0.5 * (DVec3(wide.hi) - DVec3(wide.lo));
    const double r = std::abs(n.x) * h.x + std::abs(n.y) * h.y + std::abs(n.z) * h.z;
    if (std::abs(glm::dot(n, c - p0)) > r * (1.0 + 1e-9)) return false;
  }
  return !clip_to_cell(g, prim, prim_box, wide).empty();
}

}  // namespace whitted
