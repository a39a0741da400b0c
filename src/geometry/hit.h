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

  bool found() const { return prim != kNoPrimitive; }

  /// The tie rule every structure shares: a nearer t wins, and at equal t the
  /// lower primitive id, so "identical to list" is well defined.
  bool is_closer(float t_new, uint32_t prim_new) const {
    return t_new < t || (t_new == t && prim_new < prim);
  }
};

}  // namespace whitted
