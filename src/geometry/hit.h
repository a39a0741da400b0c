#pragma once
// The closest-hit record every accelerator fills in.

#include <cstdint>
#include <limits>

namespace whitted {

inline constexpr uint32_t kNoPrimitive = std::numeric_limits<uint32_t>::max();

struct Hit {
  float t;
  uint32_t prim = kNoPrimitive;
  float b1 = 0.f;  ///< triangle barycentric of vertex 1
  float b2 = 0.f;  ///< triangle barycentric of vertex 2
  /// An object whose primitives the query must not return (the medium
  /// interface query of render/interfaces.h asks for another object's surface
  /// at the same place: the neighbour triangle at a mesh edge is no answer); it
  /// survives record(), so it holds for the whole traversal. kNoPrimitive: none.
  uint32_t skip_object = kNoPrimitive;

  bool found() const { return prim != kNoPrimitive; }

  /// The tie rule every structure shares: a nearer t wins, and at equal t the
  /// lower primitive id, so "identical to list" is well defined.
  bool is_closer(float t_new, uint32_t prim_new) const {
    return t_new < t || (t_new == t && prim_new < prim);
  }
  void record(float t_new, uint32_t prim_new, float b1_new, float b2_new) {
    t = t_new;
    prim = prim_new;
    b1 = b1_new;
    b2 = b2_new;
  }
};

}  // namespace whitted
