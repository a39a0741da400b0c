#pragma once
// Which arithmetic the primitive tests and ray spawning use. The robust paths
// are the default and the product; the others exist so the stress suite
// (NUMERICS.md) can show what the robust paths prevent, on the same scenes.

#include <cstdint>
#include <optional>
#include <string>

namespace whitted {

enum class Numerics : uint8_t {
  kRobust,    ///< watertight triangles, RTG7 spheres, pbrt-v4 error-bound offsets
  kRtg6,      ///< the same tests, Ray Tracing Gems ch. 6 integer-ulp offsets
  kTextbook,  ///< Moller-Trumbore, the naive sphere, a fixed epsilon of kTextbookEpsilon
};

/// The fixed t_min of the textbook variant (NUMERICS.md 2.3 "fixed 1e-4").
inline constexpr float kTextbookEpsilon = 1e-4f;

inline const char* numerics_name(Numerics n) {
  switch (n) {
    case Numerics::kRobust:
      return "robust";
    case Numerics::kRtg6:
      return "rtg6";
    case Numerics::kTextbook:
      return "textbook";
  }
  return "robust";
}

inline std::optional<Numerics> parse_numerics(const std::string& s) {
  if (s == "robust") return Numerics::kRobust;
  if (s == "rtg6") return Numerics::kRtg6;
  if (s == "textbook") return Numerics::kTextbook;
  return std::nullopt;
}

}  // namespace whitted
