// bvh4's traversal: four child boxes per SSE pass (the x86-64 baseline).

#include <xmmintrin.h>

#include "accel/wide_traverse.h"

namespace whitted {
namespace {

template <>
struct Lanes<4> {
  struct Ray {
    __m128 ox, oy, oz, ix, iy, iz, t_min, slack;
    int near_x, near_y, near_z;  ///< offset of the near plane's array from lo_*: 0 or 4
    Ray(const whitted::Ray& r, const PreparedRay& rb)
        : ox(_mm_set1_ps(r.org.x)),
          oy(_mm_set1_ps(r.org.y)),
          oz(_mm_set1_ps(r.org.z)),
          ix(_mm_set1_ps(rb.inv_dir.x)),
          iy(_mm_set1_ps(rb.inv_dir.y)),
          iz(_mm_set1_ps(rb.inv_dir.z)),
          t_min(_mm_set1_ps(r.tmin)),
          slack(_mm_set1_ps(kConservativeSlack)),
          near_x(rb.neg[0] ? 4 : 0),
          near_y(rb.neg[1] ? 4 : 0),
          near_z(rb.neg[2] ? 4 : 0) {}
  };

  static unsigned hits(const WideNode<4>& n, const Ray& r, float limit_t, float* t) {
    // lo_x, hi_x are adjacent: the near plane is lo unless the direction is negative.
    const __m128 nx = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.lo_x + r.near_x), r.ox), r.ix);
    const __m128 fx = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.lo_x + (4 - r.near_x)), r.ox), r.ix);
    const __m128 ny = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.lo_y + r.near_y), r.oy), r.iy);
    const __m128 fy = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.lo_y + (4 - r.near_y)), r.oy), r.iy);
    const __m128 nz = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.lo_z + r.near_z), r.oz), r.iz);
    const __m128 fz = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.lo_z + (4 - r.near_z)), r.oz), r.iz);
    // _mm_max_ps(a, b) is a > b ? a : b and returns b for a NaN: exactly the
    // scalar "nx > tmin ? nx : tmin", so a NaN slab leaves the interval alone.
    __m128 enter = _mm_max_ps(nx, r.t_min);
    enter = _mm_max_ps(ny, enter);
    enter = _mm_max_ps(nz, enter);
    const __m128 limit = _mm_set1_ps(limit_t);
    __m128 exit = _mm_min_ps(fx, limit);
    exit = _mm_min_ps(fy, exit);
    exit = _mm_min_ps(fz, exit);
    // Stretch only the slabs' own far bounds, as intersect_box does.
    const __m128 stretched = _mm_cmpneq_ps(exit, limit);
    exit =
        _mm_or_ps(_mm_and_ps(stretched, _mm_mul_ps(exit, r.slack)), _mm_andnot_ps(stretched, exit));
    _mm_store_ps(t, enter);
    return static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(enter, exit)));
  }
};

}  // namespace
}  // namespace whitted

namespace whitted {

template <bool kAnyHit, bool kCount>
bool traverse_bvh4(const WideView<4>& view, const Ray& ray, Hit& hit, TraversalStats* stats) {
  return wide_traverse<4, kAnyHit, kCount>(view, ray, hit, stats);
}

template bool traverse_bvh4<false, false>(const WideView<4>&, const Ray&, Hit&, TraversalStats*);
template bool traverse_bvh4<true, false>(const WideView<4>&, const Ray&, Hit&, TraversalStats*);
template bool traverse_bvh4<false, true>(const WideView<4>&, const Ray&, Hit&, TraversalStats*);
template bool traverse_bvh4<true, true>(const WideView<4>&, const Ray&, Hit&, TraversalStats*);

unsigned traverse_bvh4_packet(const WideView<4>& view, const Ray* rays, Hit* hits,
                              unsigned active) {
  return wide_traverse_packet<4>(view, rays, hits, active);
}

}  // namespace whitted
