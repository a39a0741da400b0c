#pragma once
// NUMERICS.md 2.1's reference render: robust numerics, depth 32, no
// contribution cutoff, 16 x 16 stratified samples per pixel. One definition for
// `whitted render --reference` and `whitted sweep`.

#include "scene/scene.h"

namespace whitted {

inline constexpr int kReferenceSpp = 256;
inline constexpr int kReferenceDepth = 32;

inline void use_reference_settings(Scene& scene) {
  scene.settings.spp = kReferenceSpp;
  scene.settings.max_depth = kReferenceDepth;
  scene.settings.min_contribution = 0.f;
  scene.geometry.numerics = Numerics::kRobust;
}

}  // namespace whitted
