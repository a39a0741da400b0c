#pragma once
// Vector types and the floating-point helpers the numerics rely on.

#include <glm/glm.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace whitted {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using DVec3 = glm::dvec3;
using DMat4 = glm::dmat4;
using DMat3 = glm::dmat3;
using Color = glm::vec3;

inline constexpr float kInfinity = std::numeric_limits<float>::infinity();
inline constexpr double kPi = 3.14159265358979323846;
/// Unit roundoff of float (half an ulp of 1), the epsilon of pbrt-v4's error analysis.
inline constexpr float kMachineEpsilon = std::numeric_limits<float>::epsilon() * 0.5f;

/// pbrt-v4 gamma(n) = n eps / (1 - n eps): a bound on the relative error of n roundings.
constexpr float gamma(int n) {
  return (n * kMachineEpsilon) / (1 - n * kMachineEpsilon);
}

inline float max_component(Vec3 v) {
  return std::fmax(v.x, std::fmax(v.y, v.z));
}
inline int max_dimension(Vec3 v) {
  return v.x > v.y ? (v.x > v.z ? 0 : 2) : (v.y > v.z ? 1 : 2);
}
inline Vec3 abs(Vec3 v) {
  return glm::abs(v);
}

/// The next representable float towards +infinity (pbrt-v4 NextFloatUp).
inline float next_float_up(float v) {
  if (std::isinf(v) && v > 0.f) return v;
  if (v == -0.f) v = 0.f;
  uint32_t bits = std::bit_cast<uint32_t>(v);
  bits = v >= 0 ? bits + 1 : bits - 1;
  return std::bit_cast<float>(bits);
}

/// The next representable float towards -infinity.
inline float next_float_down(float v) {
  if (std::isinf(v) && v < 0.f) return v;
  if (v == 0.f) v = -0.f;
  uint32_t bits = std::bit_cast<uint32_t>(v);
  bits = v > 0 ? bits - 1 : bits + 1;
  return std::bit_cast<float>(bits);
}

inline bool is_finite(Vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline bool is_finite(DVec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// Kahan's a*b - c*d with an error below 1.5 ulp (used where cancellation matters).
inline float difference_of_products(float a, float b, float c, float d) {
  float cd = c * d;
  float err = std::fma(-c, d, cd);
  float dop = std::fma(a, b, -cd);
  return dop + err;
}

}  // namespace whitted
