#pragma once
// What the stress tests share: a reproducible double-precision random source,
// the scale/offset grid of NUMERICS.md 0, the closed test meshes, and the
// structures every geometric test runs through.

#include "accel/accelerator.h"
#include "core/math.h"
#include "scene/geometry.h"
#include "stress/stress.h"

#include <string>
#include <vector>

namespace whitted {

/// splitmix64 in double: the same numbers on every machine and thread count.
class StressRng {
 public:
  explicit StressRng(uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ull + 1) {}
  uint64_t next();
  double uniform();  ///< [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double log_uniform(double lo_exp, double hi_exp);  ///< 10^U(lo_exp, hi_exp)
  DVec3 unit_vector();                               ///< uniform on the sphere
  DVec3 in_ball(double radius);                      ///< uniform in the ball

 private:
  uint64_t state_;
};

/// Uniform scale S then translation O on all three axes, applied in double and
/// rounded to float once, as a parser would.
struct Placement {
  double scale = 1.0;
  double offset = 0.0;
  DVec3 apply(DVec3 p) const { return scale * p + DVec3(offset); }
  Vec3 to_float(DVec3 p) const { return Vec3(apply(p)); }
  std::string label() const;
};

/// S in {2^-20, 1e-3, 1, 1e3, 2^20} x O in {0, 1e3, 1e5, 1e6, 1e7}; `quick` keeps
/// the corners and the centre of the grid (S and O at both extremes and 1).
std::vector<Placement> placement_grid(bool quick);

/// True when float still resolves the object at this placement (its size S
/// spans at least `cells` ulps of O): below that the float input itself is
/// gone and only the floating-origin rebase can help.
bool representable(const Placement& p, double cells = 64.0);

struct TestMesh {
  std::vector<DVec3> vertices;
  std::vector<glm::uvec3> triangles;
  std::vector<std::pair<uint32_t, uint32_t>> edges() const;  ///< each shared edge once
};

/// Unit icosphere subdivided `level` times (level 6: 40,962 vertices, 81,920 triangles).
TestMesh icosphere(int level);
/// Unit cube-sphere: each face an n x n grid projected to the sphere, seams welded.
TestMesh cube_sphere(int n);

/// A geometry holding the mesh placed by `p`; `rebase` subtracts `rebase_origin`
/// in double before the float conversion (the scene builder's floating origin).
Geometry mesh_geometry(const TestMesh& mesh, const Placement& p, bool rebase = false,
                       DVec3 rebase_origin = DVec3(0.0));

/// The in-house structures every geometric test covers, plus "embree" and
/// "embree-robust" (RTC_SCENE_FLAG_ROBUST) when `with_embree`.
std::vector<std::string> stress_structures(bool with_embree);
/// Builds one by the names above.
Accelerator build_stress_structure(const std::string& name, const Geometry& g);

/// "S=1e-3 O=1e5"-style label of the worst case, kept while counting.
struct WorstCase {
  double count = 0.0;
  double worst = -1.0;
  std::string where;
  void add(double value, const std::string& label) {
    count += value;
    if (value > worst) {
      worst = value;
      where = label;
    }
  }
  std::string detail() const { return worst > 0 ? "worst " + where : ""; }
};

}  // namespace whitted
