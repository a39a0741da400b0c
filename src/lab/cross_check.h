#pragma once
// `whitted check`: every structure against brute force (must be identical: the
// same primitive tests, so the same hit, primitive and t bit for bit) and against
// Embree (different tests: agreement is measured, and each disagreement is
// classified).

#include "accel/accelerator.h"
#include "lab/ray_sets.h"

#include <map>
#include <string>
#include <vector>

namespace whitted {

struct RayAnswer {
  bool hit = false;
  uint32_t prim = kNoPrimitive;
  float t = 0.f;
};

struct Disagreement {
  std::string kind;  ///< ray set
  size_t index;      ///< ray index within it
  Ray ray;
  RayAnswer ours, theirs;
  std::string cause;  ///< edge/vertex graze, near-tangent, near-origin hit, tie at equal t, other
};

struct CheckResult {
  std::string accel;
  std::string versus;  ///< list or embree
  uint64_t rays = 0, agree = 0, disagree = 0;
  size_t stride = 1;  ///< every stride-th ray was compared (brute force on a big scene)
  std::map<std::string, uint64_t> disagree_by_kind;
  std::map<std::string, uint64_t> classified;
  double dt_ulps_p50 = 0, dt_ulps_p99 = 0,
         dt_ulps_max = 0;              ///< over rays hitting the same primitive
  std::vector<Disagreement> examples;  ///< the first few
  /// Against Embree, each disagreement is put to the double-precision oracle:
  /// those it calls AMBIGUOUS or decides for the in-house answer are excused.
  uint64_t oracle_rays = 0, excused = 0, in_house_wrong = 0;
  bool identical_required = false;
  bool passed = false;
};

struct CheckOptions {
  size_t rays = 200000;  ///< approximate total over all ray kinds
  uint64_t seed = 1;
  AccelOptions accel_options;
  /// Share of rays Embree must agree on, counting disagreements the oracle
  /// excuses as agreement; and none may be an in-house answer the oracle refutes.
  double embree_min_agreement = 0.9999;
  size_t max_oracle_rays = 20000;  ///< brute force in double per ray: a budget
  size_t max_examples = 20;
  /// Brute force costs rays x primitives tests; above this many the comparison
  /// against list uses an evenly strided subset of every ray set (reported).
  double list_test_budget = 5e8;
};

/// The ray sets check traces: camera rays from the scene's camera, shadow rays
/// to its lights (or the default light), mirror reflection and refraction
/// (ior 1.5) rays from the camera hits, and random rays.
std::vector<RaySet> check_ray_sets(const Scene& scene, const SceneIntersector& reference,
                                   const CheckOptions& options);

/// Compares `accel` against `versus` over the ray sets.
CheckResult cross_check(const Scene& scene, const std::vector<RaySet>& sets,
                        const std::string& accel, const std::string& versus,
                        const CheckOptions& options);

}  // namespace whitted
