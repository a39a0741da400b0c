// bvh8's traversal: eight child boxes per AVX2 pass. Only the functions defined
// between the pragmas (the traversal loop and its box test, internal to this
// file) are built for AVX2; the headers above them and the member that calls
// them are built for the x86-64 baseline like the rest of the program, so no
// inline function shared with other files is built for AVX2, and
// WideBvh<8>::build refuses a CPU without it. No FMA: the triangle filter must
// compute what the scalar test does.

#include "accel/wide_bvh.h"

#include <immintrin.h>

// Every header wide_traverse.h uses, included before the pragmas: a header
// first included between them would have its inline functions built for AVX2.
#include <algorithm>
#include <cmath>
#include <new>
#include <utility>

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif

#include "accel/wide_traverse.h"

namespace whitted {
namespace {

template <>
struct Lanes<8> {
  struct Ray {
    __m256 ox, oy, oz, ix, iy, iz, t_min, slack;
    int near_x, near_y, near_z;  ///< offset of the near plane's array from lo_*: 0 or 8
    Ray(const whitted::Ray& r, const PreparedRay& rb)
        : ox(_mm256_set1_ps(r.org.x)),
          oy(_mm256_set1_ps(r.org.y)),
          oz(_mm256_set1_ps(r.org.z)),
          ix(_mm256_set1_ps(rb.inv_dir.x)),
          iy(_mm256_set1_ps(rb.inv_dir.y)),
          iz(_mm256_set1_ps(rb.inv_dir.z)),
          t_min(_mm256_set1_ps(r.tmin)),
          slack(_mm256_set1_ps(kConservativeSlack)),
          near_x(rb.neg[0] ? 8 : 0),
          near_y(rb.neg[1] ? 8 : 0),
          near_z(rb.neg[2] ? 8 : 0) {}
  };

  // The lane arithmetic of Lanes<4>::hits (bvh4.cpp), eight wide: max/min
  // return the second operand for a NaN, the far-bound stretch applies only to
  // a slab's own bound, and LE is ordered (a NaN lane is a miss).
  static unsigned hits(const WideNode<8>& n, const Ray& r, float limit_t, float* t) {
    const __m256 nx = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.lo_x + r.near_x), r.ox), r.ix);
    const __m256 fx =
        _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.lo_x + (8 - r.near_x)), r.ox), r.ix);
    const __m256 ny = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.lo_y + r.near_y), r.oy), r.iy);
    const __m256 fy =
        _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.lo_y + (8 - r.near_y)), r.oy), r.iy);
    const __m256 nz = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.lo_z + r.near_z), r.oz), r.iz);
    const __m256 fz =
        _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.lo_z + (8 - r.near_z)), r.oz), r.iz);
    __m256 enter = _mm256_max_ps(nx, r.t_min);
    enter = _mm256_max_ps(ny, enter);
    enter = _mm256_max_ps(nz, enter);
    const __m256 limit = _mm256_set1_ps(limit_t);
    __m256 exit = _mm256_min_ps(fx, limit);
    exit = _mm256_min_ps(fy, exit);
    exit = _mm256_min_ps(fz, exit);
    const __m256 stretched = _mm256_cmp_ps(exit, limit, _CMP_NEQ_UQ);
    exit = _mm256_blendv_ps(exit, _mm256_mul_ps(exit, r.slack), stretched);
    _mm256_store_ps(t, enter);
    return static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(enter, exit, _CMP_LE_OQ)));
  }
};

}  // namespace
}  // namespace whitted

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

namespace whitted {

template <bool kAnyHit, bool kCount>
bool traverse_bvh8(const WideView<8>& view, const Ray& ray, Hit& hit, TraversalStats* stats) {
  return wide_traverse<8, kAnyHit, kCount>(view, ray, hit, stats);
}

template bool traverse_bvh8<false, false>(const WideView<8>&, const Ray&, Hit&, TraversalStats*);
template bool traverse_bvh8<true, false>(const WideView<8>&, const Ray&, Hit&, TraversalStats*);
template bool traverse_bvh8<false, true>(const WideView<8>&, const Ray&, Hit&, TraversalStats*);
template bool traverse_bvh8<true, true>(const WideView<8>&, const Ray&, Hit&, TraversalStats*);

unsigned traverse_bvh8_packet(const WideView<8>& view, const Ray* rays, Hit* hits,
                              unsigned active) {
  return wide_traverse_packet<8>(view, rays, hits, active);
}

}  // namespace whitted
