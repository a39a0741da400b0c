#pragma once
// The double-precision oracle of NUMERICS.md §0: each primitive test redone in
// double on the same float inputs, with a verdict of HIT, MISS or AMBIGUOUS,
// where AMBIGUOUS means the float tests could go either way (the ray passes
// within their rounding error of an edge, a vertex or a silhouette, meets the
// surface within rounding of its tmin or tmax, or two hits tie). It decides
// whose answer is right when two tracers disagree.

#include "scene/geometry.h"

#include <string>

namespace whitted {

enum class OracleVerdict { kMiss, kHit, kAmbiguous };
const char* verdict_word(OracleVerdict v);

struct OracleAnswer {
  OracleVerdict verdict = OracleVerdict::kMiss;
  uint32_t prim = kNoPrimitive;  ///< the closest hit (for kHit)
  double t = 0.0;
  std::string why;  ///< for kAmbiguous: edge, silhouette, tmin, tmax, tie, grazing
};

/// One primitive against ray.[tmin, tmax].
OracleAnswer oracle_primitive(const Geometry& g, uint32_t prim, const Ray& ray);

/// The closest hit over every primitive (brute force, bounded and unbounded).
OracleAnswer oracle_closest(const Geometry& g, const Ray& ray);

/// Whether anything lies in (tmin, tmax): the shadow-ray question.
OracleAnswer oracle_occluded(const Geometry& g, const Ray& ray);

}  // namespace whitted
