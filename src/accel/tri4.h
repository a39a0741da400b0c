#pragma once
// Leaf blocks of four primitives for the wide BVH: the vertices of up to four
// triangles SoA, tested together by the same watertight arithmetic as
// intersect_triangle (Woop et al. 2013) lane by lane. The vector pass only
// rejects: every lane it keeps is decided by the scalar test, so answers,
// distances and barycentrics are bit for bit those of every other structure.
// (Embree's Triangle4 and tinybvh's 4-wide leaves store the same layout.)

#include "core/prepared_ray.h"

#include <xmmintrin.h>

#include <cstdint>

namespace whitted {

/// 160 bytes: x, y, z of each vertex for four lanes, then the primitive ids.
/// A lane holding a sphere or quadric has zero vertices (degenerate, so the
/// vector pass rejects it) and is tested by its own routine; an empty lane has
/// prim == kEmptyLane.
struct alignas(32) Tri4Block {
  static constexpr uint32_t kEmptyLane = 0xFFFFFFFFu;
  float v[3][3][4];  ///< [vertex][axis][lane]
  uint32_t prim[4];
};
static_assert(sizeof(Tri4Block) == 160);

/// Lanes of `block` whose triangle the ray's line might cross: bit i is
/// cleared only when the watertight test's edge functions certainly differ in
/// sign for lane i, so a cleared bit is a lane intersect_triangle rejects too.
/// Distances are left to the scalar test, which then decides each kept lane.
inline unsigned tri4_candidates(const Tri4Block& b, const PreparedRay& r) {
  // The transformed vertices are the scalar test's floats exactly (same
  // operations in the same order; no fused multiply-add, see src/CMakeLists.txt).
  const int k[3] = {r.kx, r.ky, r.kz};
  const __m128 ox = _mm_set1_ps(r.org_perm.x), oy = _mm_set1_ps(r.org_perm.y),
               oz = _mm_set1_ps(r.org_perm.z);
  const __m128 sx = _mm_set1_ps(r.sx), sy = _mm_set1_ps(r.sy);
  __m128 x[3], y[3];
  for (int i = 0; i < 3; ++i) {
    const __m128 z = _mm_sub_ps(_mm_load_ps(b.v[i][k[2]]), oz);
    x[i] = _mm_add_ps(_mm_sub_ps(_mm_load_ps(b.v[i][k[0]]), ox), _mm_mul_ps(sx, z));
    y[i] = _mm_add_ps(_mm_sub_ps(_mm_load_ps(b.v[i][k[1]]), oy), _mm_mul_ps(sy, z));
  }
  // The scalar test forms each edge function in double, where its sign is
  // exact. Here it is formed in float with a bound on its error: gamma(3) of the
  // products' magnitudes, plus an absolute term for products that flush to
  // zero (FTZ/DAZ). Only a sign outside the bound is certain.
  const __m128 rel = _mm_set1_ps(3 * 0x1p-24f / (1 - 3 * 0x1p-24f));
  const __m128 abs_err = _mm_set1_ps(0x1p-124f);
  const __m128 sign = _mm_set1_ps(-0.f);
  __m128 certain_neg = _mm_setzero_ps(), certain_pos = _mm_setzero_ps();
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, c = (i + 2) % 3;  // e_i = edge(p_a, p_c)
    const __m128 p = _mm_mul_ps(x[a], y[c]);
    const __m128 q = _mm_mul_ps(y[a], x[c]);
    const __m128 e = _mm_sub_ps(p, q);
    const __m128 err = _mm_add_ps(
        _mm_mul_ps(rel, _mm_add_ps(_mm_andnot_ps(sign, p), _mm_andnot_ps(sign, q))), abs_err);
    certain_neg = _mm_or_ps(certain_neg, _mm_cmplt_ps(e, _mm_xor_ps(err, sign)));
    certain_pos = _mm_or_ps(certain_pos, _mm_cmpgt_ps(e, err));
  }
  // A NaN edge compares false both ways: kept, as the scalar test decides NaNs.
  return static_cast<unsigned>(_mm_movemask_ps(_mm_and_ps(certain_neg, certain_pos))) ^ 0xFu;
}

}  // namespace whitted
