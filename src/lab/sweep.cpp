#include "lab/sweep.h"

#include "accel/accelerator.h"
#include "core/error.h"
#include "render/reference.h"
#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

namespace whitted {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

double parse_number(const std::string& knob, const std::string& v) {
  try {
    size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size() && std::isfinite(x) && x >= 0) return x;
  } catch (const std::exception&) {
  }
  throw InputError("--knobs " + knob + ": '" + v + "' is not a non-negative number");
}

int parse_int(const std::string& knob, const std::string& v, int lo, int hi) {
  const double x = parse_number(knob, v);
  if (x != std::floor(x) || x < lo || x > hi)
    throw InputError("--knobs " + knob + ": '" + v + "' is not an integer in [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return int(x);
}

/// Applies one knob value to a setting.
void apply(SweepSetting& s, const std::string& knob, const std::string& v) {
  if (knob == "aa") {
    std::vector<std::string> parts;
    std::stringstream ss(v);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    if (parts.size() == 1 && parts[0] == "none") {
      s.aa = "none";
    } else if (parts.size() == 2 && parts[0] == "uniform") {
      s.aa = "uniform";
      s.spp = parse_int("aa", parts[1], 1, 1 << 16);
    } else if (parts.size() == 3 && parts[0] == "adaptive") {
      s.aa = "adaptive";
      s.threshold = float(parse_number("aa", parts[1]));
      s.aa_depth = parse_int("aa", parts[2], 0, kMaxAaDepth);
    } else {
      throw InputError("--knobs aa: '" + v +
                       "' (expected none, uniform:SPP or adaptive:THRESHOLD:DEPTH)");
    }
  } else if (knob == "depth") {
    s.max_depth = parse_int(knob, v, 1, 256);
  } else if (knob == "cutoff") {
    s.cutoff = parse_number(knob, v);
  } else if (knob == "accel") {
    if (v.find(',') != std::string::npos || parse_accelerator_list(v).size() != 1)
      throw InputError("--knobs accel: '" + v + "' is not one structure");
    s.accel = v;
  } else if (knob == "numerics") {
    const std::optional<Numerics> n = parse_numerics(v);
    if (!n) throw InputError("--knobs numerics: '" + v + "' (expected robust, rtg6 or textbook)");
    s.numerics = *n;
  } else {
    throw InputError("--knobs: unknown knob '" + knob +
                     "' (expected aa, depth, cutoff, accel or numerics)");
  }
}

}  // namespace

std::string SweepSetting::aa_label() const {
  if (aa == "none") return "none";
  if (aa == "uniform") return "uniform:" + std::to_string(spp);
  return "adaptive:" + number(threshold) + ":" + std::to_string(aa_depth);
}

std::string SweepSetting::label() const {
  std::string l = aa_label();
  if (max_depth >= 0) l += " depth=" + std::to_string(max_depth);
  if (cutoff >= 0) l += " cutoff=" + number(cutoff);
  l += " " + accel;
  if (numerics != Numerics::kRobust) l += std::string(" ") + numerics_name(numerics);
  return l;
}

SweepAxis parse_axis(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError("--knobs '" + text + "': expected NAME=VALUE[,VALUE...]");
  SweepAxis axis{text.substr(0, eq), {}};
  std::stringstream ss(text.substr(eq + 1));
  for (std::string v; std::getline(ss, v, ',');) {
    SweepSetting probe;
    apply(probe, axis.name, v);  // validates now, before any rendering
    axis.values.push_back(v);
  }
  return axis;
}

std::vector<SweepSetting> sweep_settings(const std::vector<SweepAxis>& given, bool product) {
  std::vector<SweepAxis> axes = given;
  if (axes.empty()) {
    // NUMERICS.md 2.3's image-side knobs, each around the default, plus the
    // structures (which must change the time only).
    SweepAxis aa{"aa", {"none", "uniform:4", "uniform:16", "uniform:64"}};
    for (const char* t : {"0.3", "0.1", "0.03"})
      for (int d = 1; d <= 4; ++d)
        aa.values.push_back(std::string("adaptive:") + t + ":" + std::to_string(d));
    axes = {aa,
            {"depth", {"1", "2", "3", "5", "8", "16"}},
            {"cutoff", {"0.1", "0.01", "0.0039", "0.0001", "1e-06", "0"}},
            {"accel", {"bvh", "bvh4", "kdtree", "octree", "grid"}}};
  }
  std::vector<SweepSetting> out;
  if (product) {
    out.push_back({});
    for (const SweepAxis& a : axes) {
      std::vector<SweepSetting> next;
      for (const SweepSetting& s : out)
        for (const std::string& v : a.values) {
          SweepSetting t = s;
          apply(t, a.name, v);
          next.push_back(t);
        }
      out = std::move(next);
    }
  } else {
    out.push_back({});
    for (const SweepAxis& a : axes)
      for (const std::string& v : a.values) {
        SweepSetting t;
        apply(t, a.name, v);
        out.push_back(t);
      }
  }
  // The same setting twice (the default on every axis) is rendered once.
  std::set<std::string> seen;
  std::vector<SweepSetting> unique;
  for (const SweepSetting& s : out)
    if (seen.insert(s.label()).second) unique.push_back(s);
  return unique;
}

SweepMetric parse_sweep_metric(const std::string& name) {
  if (name == "flip") return SweepMetric::kFlip;
  if (name == "rmse") return SweepMetric::kRmse;
  if (name == "relmse") return SweepMetric::kRelMse;
  throw InputError("--metric: '" + name + "' (expected flip, rmse or relmse)");
}

const char* sweep_metric_name(SweepMetric m) {
  switch (m) {
    case SweepMetric::kFlip:
      return "FLIP mean";
    case SweepMetric::kRmse:
      return "RMSE";
    case SweepMetric::kRelMse:
      return "relMSE";
  }
  return "?";
}

double metric_of(const ErrorMetrics& e, SweepMetric m) {
  switch (m) {
    case SweepMetric::kFlip:
      return e.flip_mean;
    case SweepMetric::kRmse:
      return e.rmse;
    case SweepMetric::kRelMse:
      return e.rel_mse;
  }
  return e.flip_mean;
}

namespace {

RenderOptions options_for(const SweepSetting& s, int threads) {
  RenderOptions o;
  o.accel = s.accel;
  o.threads = threads;
  if (s.aa == "adaptive") {
    o.aa = RenderOptions::Aa::kAdaptive;
    o.adaptive = {s.threshold, s.aa_depth};
  }
  return o;
}

Scene scene_for(const Scene& base, const SweepSetting& s) {
  Scene scene = base;
  scene.settings.spp = s.aa == "uniform" ? s.spp : 1;
  if (s.max_depth >= 0) scene.settings.max_depth = s.max_depth;
  if (s.cutoff >= 0) scene.settings.min_contribution = float(s.cutoff);
  scene.geometry.numerics = s.numerics;
  return scene;
}

}  // namespace

std::vector<float> render_reference(const Scene& base, int threads) {
  Scene scene = base;
  use_reference_settings(scene);
  RenderOptions o;
  o.threads = threads;
  return render(scene, o).film.rgb;
}

SweepResult run_sweep_setting(const Scene& base, const SweepSetting& s,
                              const std::vector<float>& reference, int repeats, int threads) {
  const Scene scene = scene_for(base, s);
  const RenderOptions options = options_for(s, threads);
  SweepResult r;
  r.setting = s;
  std::vector<double> times;
  std::vector<float> image;
  for (int i = 0; i < std::max(1, repeats); ++i) {
    RenderResult rr = render(scene, options);
    times.push_back(rr.render_s);
    if (i == 0) {
      r.build_s = rr.build_s;
      r.camera_rays = rr.counters.of(RayKind::kCamera);
      r.rays = rr.counters.total();
      image = std::move(rr.film.rgb);
    }
  }
  std::sort(times.begin(), times.end());
  r.render_s = times[times.size() / 2];
  r.render_min_s = times.front();
  r.error = error_metrics(reference, image, base.image.width, base.image.height);
  r.robust = s.numerics == Numerics::kRobust && r.error.nonfinite == 0;
  return r;
}

void mark_frontier(std::vector<SweepResult>& results, SweepMetric metric) {
  std::vector<size_t> order;
  for (size_t i = 0; i < results.size(); ++i) {
    results[i].frontier = false;
    if (results[i].robust) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (results[a].render_s != results[b].render_s)
      return results[a].render_s < results[b].render_s;
    return metric_of(results[a].error, metric) < metric_of(results[b].error, metric);
  });
  double best = std::numeric_limits<double>::infinity();
  for (size_t i : order) {
    const double e = metric_of(results[i].error, metric);
    if (e < best) {
      results[i].frontier = true;
      best = e;
    }
  }
}

const SweepResult* fastest_within(const std::vector<SweepResult>& results, SweepMetric metric,
                                  double target) {
  const SweepResult* best = nullptr;
  for (const SweepResult& r : results)
    if (r.frontier && metric_of(r.error, metric) <= target &&
        (!best || r.render_s < best->render_s))
      best = &r;
  return best;
}

std::string sweep_csv(const std::string& scene, const std::vector<SweepResult>& results) {
  std::ostringstream o;
  o << "scene,config,aa,spp,aa_threshold,aa_depth,max_depth,cutoff,accel,numerics,build_s,"
       "render_s,render_min_s,camera_rays,rays,mrays_s,mse,rmse,relmse,psnr,flip_mean,flip_p25,"
       "flip_p50,flip_p75,nonfinite_pixels,robust,frontier\n";
  for (const SweepResult& r : results) {
    const SweepSetting& s = r.setting;
    o << '"' << scene << "\",\"" << s.label() << "\"," << s.aa << ','
      << (s.aa == "uniform" ? s.spp : 1) << ',' << (s.aa == "adaptive" ? number(s.threshold) : "")
      << ',' << (s.aa == "adaptive" ? std::to_string(s.aa_depth) : "") << ','
      << (s.max_depth >= 0 ? std::to_string(s.max_depth) : "scene") << ','
      << (s.cutoff >= 0 ? number(s.cutoff) : "scene") << ',' << s.accel << ','
      << numerics_name(s.numerics) << ',' << number(r.build_s) << ',' << number(r.render_s) << ','
      << number(r.render_min_s) << ',' << r.camera_rays << ',' << r.rays << ','
      << number(r.render_s > 0 ? double(r.rays) / r.render_s * 1e-6 : 0) << ','
      << number(r.error.mse) << ',' << number(r.error.rmse) << ',' << number(r.error.rel_mse) << ','
      << number(r.error.psnr) << ',' << number(r.error.flip_mean) << ',' << number(r.error.flip_q1)
      << ',' << number(r.error.flip_median) << ',' << number(r.error.flip_q3) << ','
      << r.error.nonfinite << ',' << (r.robust ? 1 : 0) << ',' << (r.frontier ? 1 : 0) << '\n';
  }
  return o.str();
}

}  // namespace whitted
