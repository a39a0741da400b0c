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

/// Lanes of `block` whose triangle the ray might hit: bit i is cleared only
/// when, for lane i, the watertight test's edge functions certainly differ in
/// sign or (with kDistance) its distance is certainly negative or beyond tmax,
/// so a cleared bit is a lane intersect_triangle rejects too. The scalar test
/// then decides each kept lane. The distance pass pays for shadow rays, which
/// leave a surface and meet its neighbouring triangles behind their origin:
/// +4 % on shadow rays (interleaved A/B, bunny and dragon); closest-hit rays
/// measured 3-4 % slower with it, so only any-hit traversals ask for it.
template <bool kDistance>
inline unsigned tri4_candidates(const Tri4Block& b, const PreparedRay& r, float tmax) {
  // The transformed vertices are the scalar test's floats exactly (same
  // operations in the same order; no fused multiply-add, see src/CMakeLists.txt).
  const int k[3] = {r.kx, r.ky, r.kz};
  const __m128 ox = _mm_set1_ps(r.org_perm.x), oy = _mm_set1_ps(r.org_perm.y),
               oz = _mm_set1_ps(r.org_perm.z);
  const __m128 sx = _mm_set1_ps(r.sx), sy = _mm_set1_ps(r.sy);
  __m128 x[3], y[3], z[3];
  for (int i = 0; i < 3; ++i) {
    z[i] = _mm_sub_ps(_mm_load_ps(b.v[i][k[2]]), oz);
    x[i] = _mm_add_ps(_mm_sub_ps(_mm_load_ps(b.v[i][k[0]]), ox), _mm_mul_ps(sx, z[i]));
    y[i] = _mm_add_ps(_mm_sub_ps(_mm_load_ps(b.v[i][k[1]]), oy), _mm_mul_ps(sy, z[i]));
  }
  // The scalar test forms each edge function in double, where its sign is
  // exact. Here it is formed in float with a bound on its error: gamma(3) of the
  // products' magnitudes, plus an absolute term for products that flush to
  // zero (FTZ/DAZ). Only a sign outside the bound is certain.
  const __m128 rel = _mm_set1_ps(3 * 0x1p-24f / (1 - 3 * 0x1p-24f));
  const __m128 abs_err = _mm_set1_ps(0x1p-124f);
  const __m128 sign = _mm_set1_ps(-0.f);
  __m128 certain_neg = _mm_setzero_ps(), certain_pos = _mm_setzero_ps();
  __m128 e[3], err[3];
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, c = (i + 2) % 3;  // e_i = edge(p_a, p_c)
    const __m128 p = _mm_mul_ps(x[a], y[c]);
    const __m128 q = _mm_mul_ps(y[a], x[c]);
    e[i] = _mm_sub_ps(p, q);
    err[i] = _mm_add_ps(_mm_mul_ps(rel, _mm_add_ps(_mm_andnot_ps(sign, p), _mm_andnot_ps(sign, q))),
                        abs_err);
    certain_neg = _mm_or_ps(certain_neg, _mm_cmplt_ps(e[i], _mm_xor_ps(err[i], sign)));
    certain_pos = _mm_or_ps(certain_pos, _mm_cmpgt_ps(e[i], err[i]));
  }
  // A NaN edge compares false both ways: kept, as the scalar test decides NaNs.
  const unsigned crosses =
      static_cast<unsigned>(_mm_movemask_ps(_mm_and_ps(certain_neg, certain_pos))) ^ 0xFu;
  if (!kDistance || crosses == 0) return crosses;
  // The distance: t = t_scaled / det with det = sum e_i and t_scaled = sum
  // e_i z_i (z_i scaled by sz as the scalar test does, the same floats). Both
  // are formed in float from the float edges; each bound covers the edges'
  // errors, the roundings here (gamma(3), gamma(4) leave a margin for the
  // scalar test's own double roundings) and the flush of tiny products.
  const __m128 szv = _mm_set1_ps(r.sz);
  const __m128 g3 = _mm_set1_ps(3 * 0x1p-24f / (1 - 3 * 0x1p-24f));
  const __m128 g4 = _mm_set1_ps(4 * 0x1p-24f / (1 - 4 * 0x1p-24f));
  __m128 det = _mm_setzero_ps(), det_abs = _mm_setzero_ps(), det_err = _mm_setzero_ps();
  __m128 ts = _mm_setzero_ps(), ts_abs = _mm_setzero_ps(), ts_err = _mm_setzero_ps();
  for (int i = 0; i < 3; ++i) {
    const __m128 zs = _mm_mul_ps(z[i], szv);
    const __m128 ez = _mm_mul_ps(e[i], zs);
    det = _mm_add_ps(det, e[i]);
    det_abs = _mm_add_ps(det_abs, _mm_andnot_ps(sign, e[i]));
    det_err = _mm_add_ps(det_err, err[i]);
    ts = _mm_add_ps(ts, ez);
    ts_abs = _mm_add_ps(ts_abs, _mm_andnot_ps(sign, ez));
    ts_err = _mm_add_ps(ts_err, _mm_mul_ps(err[i], _mm_andnot_ps(sign, zs)));
  }
  const __m128 det_bound = _mm_add_ps(_mm_mul_ps(g3, _mm_add_ps(det_abs, det_err)), det_err);
  const __m128 ts_bound = _mm_add_ps(_mm_add_ps(_mm_mul_ps(g4, _mm_add_ps(ts_abs, ts_err)),
                                                _mm_mul_ps(ts_err, _mm_set1_ps(1.001f))),
                                     _mm_set1_ps(0x1p-120f));
  const __m128 det_pos = _mm_cmpgt_ps(det, det_bound);
  const __m128 det_neg = _mm_cmplt_ps(det, _mm_xor_ps(det_bound, sign));
  const __m128 ts_hi = _mm_add_ps(ts, ts_bound), ts_lo = _mm_sub_ps(ts, ts_bound);
  // Behind the origin: t_scaled certainly of the other sign than det.
  __m128 out = _mm_or_ps(_mm_and_ps(det_pos, _mm_cmplt_ps(ts_hi, _mm_setzero_ps())),
                         _mm_and_ps(det_neg, _mm_cmpgt_ps(ts_lo, _mm_setzero_ps())));
  // Beyond tmax: |t_scaled| certainly above tmax |det| (an infinite tmax never
  // rejects; the factor covers the scalar test's next float up and this
  // product; a tmax near zero is left to the scalar test).
  const float far = tmax > 0x1p-100f ? tmax * (1.f + 0x1p-20f) : kInfinity;  // NaN: never
  const __m128 reach =
      _mm_mul_ps(_mm_set1_ps(far), _mm_add_ps(_mm_andnot_ps(sign, det), det_bound));
  out = _mm_or_ps(out, _mm_and_ps(det_pos, _mm_cmpgt_ps(ts_lo, reach)));
  out = _mm_or_ps(out, _mm_and_ps(det_neg, _mm_cmplt_ps(ts_hi, _mm_xor_ps(reach, sign))));
  return crosses & ~static_cast<unsigned>(_mm_movemask_ps(out));
}

}  // namespace whitted
