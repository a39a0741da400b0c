#pragma once
// `whitted sweep`: one scene rendered over a grid of quality knobs (NUMERICS.md
// 2.3), each setting timed (median of repeats) and measured against a
// reference, and the settings on the time/error Pareto frontier marked.

#include "geometry/numerics.h"
#include "image/metrics.h"
#include "scene/scene.h"

#include <string>
#include <vector>

namespace whitted {

/// One point of the grid. Negative depth / cutoff: the scene's own.
struct SweepSetting {
  std::string aa = "uniform";  ///< none | uniform | adaptive
  int spp = 4;                 ///< uniform
  float threshold = 0.3f;      ///< adaptive
  int aa_depth = 3;            ///< adaptive
  int max_depth = -1;
  double cutoff = -1.0;  ///< min_contribution
  std::string accel = "bvh";
  Numerics numerics = Numerics::kRobust;

  std::string aa_label() const;  ///< "none", "uniform:16", "adaptive:0.1:3"
  std::string label() const;     ///< every knob, for the CSV and the plot
};

/// Knob axes as the command line gives them: "aa=none,uniform:16,adaptive:0.1:3",
/// "depth=1,2,5", "cutoff=0,0.01", "accel=bvh,kdtree", "numerics=robust,textbook".
struct SweepAxis {
  std::string name;
  std::vector<std::string> values;
};
SweepAxis parse_axis(const std::string& text);  ///< throws InputError naming the knob

/// `axes` mode: each axis varied alone around `base` (the default setting);
/// `product` mode: every combination. No axes: the default sweep.
std::vector<SweepSetting> sweep_settings(const std::vector<SweepAxis>& axes, bool product);

enum class SweepMetric { kFlip, kRmse, kRelMse };
SweepMetric parse_sweep_metric(const std::string& name);  ///< flip | rmse | relmse
const char* sweep_metric_name(SweepMetric m);
double metric_of(const ErrorMetrics& e, SweepMetric m);

struct SweepResult {
  SweepSetting setting;
  double build_s = 0;
  double render_s = 0;      ///< median over the repeats
  double render_min_s = 0;  ///< fastest repeat
  uint64_t camera_rays = 0, rays = 0;
  ErrorMetrics error;
  bool frontier = false;  ///< on the time/error Pareto frontier
  bool robust = true;     ///< robust numerics and no non-finite pixel: may enter the frontier
};

/// The NUMERICS.md 2.1 reference: robust numerics, depth 32, no cutoff, 16 x 16
/// stratified samples. Linear RGB.
std::vector<float> render_reference(const Scene& scene, int threads);

/// Renders `scene` with `s` `repeats` times and measures it against `reference`.
SweepResult run_sweep_setting(const Scene& scene, const SweepSetting& s,
                              const std::vector<float>& reference, int repeats, int threads);

/// Marks the frontier: robust settings no other robust setting beats on both
/// time and error (ties on time go to the lower error).
void mark_frontier(std::vector<SweepResult>& results, SweepMetric metric);

/// The fastest frontier setting whose error is at most `target`, or null.
const SweepResult* fastest_within(const std::vector<SweepResult>& results, SweepMetric metric,
                                  double target);

std::string sweep_csv(const std::string& scene, const std::vector<SweepResult>& results);

}  // namespace whitted
