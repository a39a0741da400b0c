#include "scene/polygon.h"

#include <cmath>

namespace whitted {

namespace {

using P2 = glm::dvec2;

double cross2(P2 a, P2 b, P2 c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/// p inside or on triangle abc (counter-clockwise).
bool in_triangle(P2 p, P2 a, P2 b, P2 c) {
  return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

void fan(const std::vector<uint32_t>& ring, std::vector<glm::uvec3>& out) {
  for (size_t i = 1; i + 1 < ring.size(); ++i) out.emplace_back(ring[0], ring[i], ring[i + 1]);
}

}  // namespace

void triangulate_polygon(std::span<const DVec3> corners, std::vector<glm::uvec3>& out) {
  const size_t n = corners.size();
  std::vector<uint32_t> ring(n);
  for (size_t i = 0; i < n; ++i) ring[i] = static_cast<uint32_t>(i);
  if (n < 3) return;
  if (n == 3 || n > kMaxEarClipCorners) return fan(ring, out);
  // Newell's normal: the polygon's orientation even when it is not convex.
  DVec3 normal(0.0);
  for (size_t i = 0; i < n; ++i) {
    const DVec3 a = corners[i], b = corners[(i + 1) % n];
    normal +=
        DVec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  const DVec3 m = glm::abs(normal);
  const int axis = m.x >= m.y && m.x >= m.z ? 0 : (m.y >= m.z ? 1 : 2);
  if (!(m[axis] > 0)) return fan(ring, out);
  // Drop the dominant axis, keeping the winding counter-clockwise in 2D.
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double flip = normal[axis] > 0 ? 1.0 : -1.0;
  std::vector<P2> p(n);
  for (size_t i = 0; i < n; ++i) p[i] = P2(corners[i][u], flip * corners[i][v]);

  while (ring.size() > 3) {
    const size_t k = ring.size();
    bool clipped = false;
    // From the second corner on, so that a convex polygon comes out as the fan
    // from its first corner (the triangles files made by a fan have had).
    for (size_t step = 0; step < k && !clipped; ++step) {
      const size_t i = (step + 1) % k;
      const uint32_t a = ring[(i + k - 1) % k], b = ring[i], c = ring[(i + 1) % k];
      if (!(cross2(p[a], p[b], p[c]) > 0)) continue;  // reflex or degenerate corner
      bool empty = true;
      for (size_t j = 0; j < k && empty; ++j) {
        const uint32_t q = ring[j];
        if (q == a || q == b || q == c) continue;
        // A corner at the same place as an ear's vertex (a polygon touching
        // itself) does not block it.
        if (p[q] == p[a] || p[q] == p[b] || p[q] == p[c]) continue;
        empty = !in_triangle(p[q], p[a], p[b], p[c]);
      }
      if (!empty) continue;
      out.emplace_back(a, b, c);
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) return fan(ring, out);
  }
  out.emplace_back(ring[0], ring[1], ring[2]);
}

}  // namespace whitted
