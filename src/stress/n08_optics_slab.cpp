// N8 (Fresnel/Snell unit sweep, NUMERICS.md H5), N11 (slab truth table) and
// N12 (conservative factor, H6): the pure functions under the integrator's
// refraction and under every traversal's box test, each against an exact
// evaluation on the same float inputs.

#include "core/aabb.h"
#include "render/optics.h"
#include "stress/stress_util.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace whitted {

namespace {

// 113-bit significand: products of two floats, and of a float with a sum of
// two floats of nearby exponents, are exact. Plain arithmetic only (libgcc), no
// libquadmath.
__extension__ typedef __float128 Quad;

template <class... A>
std::string strf(const char* format, A... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

/// x moved by k representable floats (k < 0: towards -inf).
float step_ulps(float x, int k) {
  for (; k > 0; --k) x = std::nextafter(x, kInfinity);
  for (; k < 0; ++k) x = std::nextafter(x, -kInfinity);
  return x;
}

/// The largest value seen and the inputs that gave it.
struct MaxAt {
  double value = 0.0;
  float a = 0.f, b = 0.f;
  void add(double v, float at_a, float at_b) {
    if (v > value || std::isnan(v)) {
      value = std::isnan(v) ? std::numeric_limits<double>::infinity() : v;
      a = at_a;
      b = at_b;
    }
  }
};

/// How many cases failed, the first one, and the count per eta of N8.
struct CountAt {
  double count = 0.0;
  float a = 0.f, b = 0.f;
  std::vector<std::pair<float, double>> by_a;
  void add(float at_a, float at_b) {
    if (count++ == 0) {
      a = at_a;
      b = at_b;
    }
    if (by_a.empty() || by_a.back().first != at_a) by_a.push_back({at_a, 0.0});
    ++by_a.back().second;
  }
};

// ===========================================================================
// N8: refract() and fresnel_dielectric() as shade() calls them: eta = n1/n2 in
// float, wo and n normalised floats, cos_i = dot(wo, ns) (which can exceed 1 or
// be negative for a shading normal), TIR when refract() returns nothing.

/// The etas of the spec, rounded as shade() computes n1 / n2.
const float kEtas[] = {1.f / 2.42f, 1.f / 1.5f, 1.f, 1.33f, 1.5f, 2.42f};

/// cos^2(theta_t) = (1 - eta^2) + eta^2 cos^2(theta_i) of the float inputs: both
/// terms are exact in 113 bits, so its sign (TIR or not) is exact.
Quad cos2_t_exact(float cos_i, float eta) {
  const Quad c = std::clamp(cos_i, 0.f, 1.f);  // fresnel_dielectric's clamp
  const Quad e2 = Quad(eta) * Quad(eta);
  return (Quad(1) - e2) + e2 * (c * c);
}

bool tir_exact(float cos_i, float eta) {
  return cos2_t_exact(cos_i, eta) <= 0;
}

/// The s/p average in double, cos_t from the exact cos^2(theta_t): the
/// independent evaluation R is checked against.
double fresnel_reference(float cos_i, float eta) {
  const Quad cos2_t = cos2_t_exact(cos_i, eta);
  if (cos2_t <= 0) return 1.0;
  const double c = std::clamp(double(cos_i), 0.0, 1.0), e = eta;
  const double ct = std::sqrt(double(cos2_t));
  const double rs = (e * c - ct) / (e * c + ct);
  const double rp = (c - e * ct) / (c + e * ct);
  return 0.5 * (rs * rs + rp * rp);
}

/// Near the critical angle R(cos_i) has an infinite slope, so no float code can
/// match the double R at the same input to 1e-6 (one ulp of cos_i moves R by up
/// to 1e-3). The fair check is backward: R must be what the double formula gives
/// for a cos_i within kBackwardUlps of the input. Why 3: the float sin^2(theta_t)
/// carries 4 roundings (about 2.4e-7 near 1); one ulp of cos_i moves it by
/// 2 eta^2 cos_i ulp(cos_i) >= 1.4e-7 at every critical angle of the sweep.
constexpr int kBackwardUlps = 3;

struct BackwardBand {
  double lo = 1.0, hi = 0.0;
  bool tir_flips = false;  ///< the exact TIR decision changes inside the band
};

BackwardBand backward_band(float cos_i, float eta) {
  BackwardBand band;
  const bool tir0 = tir_exact(cos_i, eta);
  for (int k = -kBackwardUlps; k <= kBackwardUlps; ++k) {
    const float c = step_ulps(cos_i, k);
    const double r = fresnel_reference(c, eta);
    band.lo = std::min(band.lo, r);
    band.hi = std::max(band.hi, r);
    band.tir_flips |= tir_exact(c, eta) != tir0;
  }
  return band;
}

/// The textbook form: sines from cosines without a clamp, so a cosine that
/// rounded past 1 (or a negative one) reaches sqrt(< 0) or a zero denominator.
float textbook_fresnel(float cos_i, float eta) {
  const float sin_i = std::sqrt(1.f - cos_i * cos_i);
  const float sin_t = eta * sin_i;
  if (sin_t >= 1.f) return 1.f;
  const float cos_t = std::sqrt(1.f - sin_t * sin_t);
  const float rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const float rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

struct OpticsStats {
  CountAt non_finite, r_range, missed_tir, false_tir, eta1, textbook_non_finite;
  MaxAt r_plus_t, backward, backward_not1, forward, t_norm, snell, snell_front, eta1_dev;
  double ambiguous = 0, fresnel_calls = 0, refract_calls = 0;
  double eta1_calls = 0, eta1_exact = 0, eta1_none = 0;
};

/// Returns whether the exact TIR decision flips within the backward band.
bool check_fresnel(float cos_i, float eta, OpticsStats& st) {
  ++st.fresnel_calls;
  const float R = fresnel_dielectric(cos_i, eta);
  const BackwardBand band = backward_band(cos_i, eta);
  if (!std::isfinite(textbook_fresnel(cos_i, eta))) st.textbook_non_finite.add(eta, cos_i);
  if (!std::isfinite(R)) {
    st.non_finite.add(eta, cos_i);
    return band.tir_flips;
  }
  if (R < 0.f || R > 1.f) st.r_range.add(eta, cos_i);
  const float T = 1.f - R;  // as shade() splits the weight
  st.r_plus_t.add(std::abs(double(R) + double(T) - 1.0), eta, cos_i);
  st.forward.add(std::abs(double(R) - fresnel_reference(cos_i, eta)), eta, cos_i);
  const double backward = std::max({0.0, band.lo - R, R - band.hi});
  st.backward.add(backward, eta, cos_i);
  if (eta != 1.f) st.backward_not1.add(backward, eta, cos_i);
  if (band.tir_flips) {
    ++st.ambiguous;
  } else if (tir_exact(cos_i, eta) && R != 1.f) {
    st.missed_tir.add(eta, cos_i);
  }
  return band.tir_flips;
}

double length(DVec3 v) {
  return std::sqrt(glm::dot(v, v));
}

void check_refract(Vec3 wo, Vec3 n, float eta, OpticsStats& st) {
  ++st.refract_calls;
  const float cos_i = glm::dot(wo, n);  // what shade() hands fresnel_dielectric()
  const bool ambiguous = check_fresnel(cos_i, eta, st);
  const std::optional<Vec3> t = refract(wo, n, eta);
  const bool judged = cos_i >= 0.f && !ambiguous;
  const bool tir = judged && tir_exact(cos_i, eta);
  if (t && tir) st.missed_tir.add(eta, cos_i);
  if (!t && judged && !tir) st.false_tir.add(eta, cos_i);
  if (eta == 1.f && cos_i > 0.f) {  // a ray that crosses the interface
    ++st.eta1_calls;
    // One ulp of a unit vector: float spacing at 1. Measured on directions, so
    // a wo that is itself a rounding away from unit length is not held against t.
    if (!t) {
      ++st.eta1_none;
      st.eta1.add(eta, cos_i);
    } else if (is_finite(*t)) {
      const DVec3 a(*t), b(-wo);
      const DVec3 diff = glm::abs(a / length(a) - b / length(b));
      const double dev = std::max({diff.x, diff.y, diff.z});
      st.eta1_exact += *t == -wo;
      st.eta1_dev.add(dev, eta, cos_i);
      if (dev > 0x1p-23) st.eta1.add(eta, cos_i);
    }
  }
  if (!t) return;
  if (!is_finite(*t)) {
    st.non_finite.add(eta, cos_i);
    return;
  }
  const DVec3 td(*t), wd(wo), nd(n);
  const double tl = length(td), nl = length(nd);
  st.t_norm.add(std::abs(tl - 1.0), eta, cos_i);
  const double sin_i = length(glm::cross(wd, nd)) / (length(wd) * nl);
  const double sin_t = length(glm::cross(td, nd)) / (tl * nl);
  const double residual = std::abs(double(eta) * sin_i - sin_t);
  st.snell.add(residual, eta, cos_i);
  if (cos_i >= 0.f) st.snell_front.add(residual, eta, cos_i);
}

/// wo at exactly cos_i to n in an axis frame (axes and signs varied), so dot()
/// returns cos_i itself: the way to hit the critical angle to the ulp.
void axis_frame(float cos_i, StressRng& rng, Vec3& wo, Vec3& n) {
  const int a = int(rng.uniform() * 3.0), b = (a + 1 + int(rng.uniform() * 2.0)) % 3;
  const float sn = rng.uniform() < 0.5 ? 1.f : -1.f, st = rng.uniform() < 0.5 ? 1.f : -1.f;
  const double c = cos_i;
  n = Vec3(0.f);
  n[a] = sn;
  wo = Vec3(0.f);
  wo[a] = sn * cos_i;
  wo[b] = st * float(std::sqrt(std::max(0.0, 1.0 - c * c)));
}

/// wo and n as the integrator has them: normalised floats in a random frame.
void random_frame(double cos_i, StressRng& rng, Vec3& wo, Vec3& n) {
  n = glm::normalize(Vec3(rng.unit_vector()));
  const DVec3 nd(n);
  DVec3 u = glm::cross(nd, std::abs(nd.x) < 0.6 ? DVec3(1, 0, 0) : DVec3(0, 1, 0));
  u /= length(u);
  wo = glm::normalize(Vec3(cos_i * nd + std::sqrt(std::max(0.0, 1.0 - cos_i * cos_i)) * u));
}

std::string at(const CountAt& c) {
  if (c.count == 0) return {};
  std::string out = strf("first eta=%.9g cos_i=%.9g; by eta", c.a, c.b);
  for (const auto& [eta, n] : c.by_a) out += strf(" %.4g:%.0f", eta, n);
  return out;
}
std::string at(const MaxAt& m) {
  return m.value > 0 ? strf("worst eta=%.9g cos_i=%.9g", m.a, m.b) : std::string();
}

}  // namespace

void stress_n8(StressContext& ctx) {
  const int per_eta = ctx.pick(20000, 1000000);
  const float one_up = 1.f + 0x1p-23f, one_down = 1.f - 0x1p-24f;
  const float specials[] = {0.f,      -0.f,     1.f,       -1.f,      one_up,
                            -one_up,  one_down, -one_down, 0x1p-149f, 0x1p-126f,
                            0x1p-12f, 0x1p-13f, 1e-4f,     0.5f,      0.70710678f};
  OpticsStats st;
  for (const float eta : kEtas) {
    StressRng rng(0x4E38 + uint64_t(eta * 1000.f));
    std::vector<float> exact_cos(std::begin(specials), std::end(specials));
    // The critical angle +- k ulp (eta > 1), and for eta = 1 the grazing end,
    // where it sits.
    if (eta > 1.f) {
      const float crit = float(std::sqrt(1.0 - 1.0 / (double(eta) * double(eta))));
      for (int k = -256; k <= 256; ++k) exact_cos.push_back(step_ulps(crit, k));
    } else if (eta == 1.f) {
      for (int k = 1; k <= 256; ++k) exact_cos.push_back(step_ulps(0x1p-12f, k - 128));
    }
    for (float c : exact_cos) {
      check_fresnel(c, eta, st);  // the raw value, signed zeros and 1 + ulp included
      Vec3 wo, n;
      axis_frame(c, rng, wo, n);
      check_refract(wo, n, eta, st);
    }
    for (int i = int(exact_cos.size()); i < per_eta; ++i) {
      // Mostly uniform in cos_i, a tenth grazing (log-uniform), a tenth
      // negative (a shading normal on the far side of wo).
      const double u = rng.uniform();
      const double c = u < 0.8   ? rng.uniform()
                       : u < 0.9 ? rng.log_uniform(-8.0, -1.0)
                                 : -rng.uniform();
      Vec3 wo, n;
      random_frame(c, rng, wo, n);
      check_refract(wo, n, eta, st);
    }
  }

  const std::string sizes = strf("%d cos_i per eta x 6 etas: %.0f fresnel, %.0f refract calls",
                                 per_eta, st.fresnel_calls, st.refract_calls);
  ctx.report("N8", "robust", "-", "NaN/Inf in R or t", st.non_finite.count, 0, true,
             at(st.non_finite).empty() ? sizes : at(st.non_finite));
  ctx.report("N8", "robust", "-", "max |R + T - 1|, T = 1 - R", st.r_plus_t.value, 1e-6, true,
             at(st.r_plus_t));
  ctx.report("N8", "robust", "-", "R outside [0, 1]", st.r_range.count, 0, true, at(st.r_range));
  ctx.report(
      "N8", "robust", "-", strf("max R - double R(cos_i +- %d ulp)", kBackwardUlps),
      st.backward.value, 1e-6, true,
      at(st.backward) + strf("; eta != 1: %.3g, ", st.backward_not1.value) + at(st.backward_not1));
  ctx.report("N8", "robust", "-", "max |R - double R| same input (info)", st.forward.value, 1e-6,
             false, at(st.forward));
  ctx.report(
      "N8", "robust", "-", "missed TIR: exact sin^2 t >= 1, R != 1 or t", st.missed_tir.count, 0,
      true, strf("%.0f ambiguous within %d ulp ", st.ambiguous, kBackwardUlps) + at(st.missed_tir));
  ctx.report("N8", "robust", "-", "false TIR: exact sin^2 t < 1, no t", st.false_tir.count, 0, true,
             at(st.false_tir));
  ctx.report("N8", "robust", "-", "max ||t| - 1|", st.t_norm.value, 4e-7, true, at(st.t_norm));
  ctx.report(
      "N8", "robust", "-", "max |eta sin i - sin t|", st.snell.value, 1e-6, true,
      at(st.snell) + strf("; cos_i >= 0: %.3g, ", st.snell_front.value) + at(st.snell_front));
  ctx.report("N8", "robust", "-", "eta=1: t != -wo within 1 ulp (2^-23)", st.eta1.count, 0, true,
             strf("%.0f/%.0f exact, %.0f no t, max dev %.3g at cos_i=%.3g; ", st.eta1_exact,
                  st.eta1_calls, st.eta1_none, st.eta1_dev.value, st.eta1_dev.b) +
                 at(st.eta1));
  ctx.report("N8", "textbook", "-", "NaN/Inf in R (unclamped sines)", st.textbook_non_finite.count,
             0, false, at(st.textbook_non_finite));
}

namespace {

// ===========================================================================
// Slab tests shared by N11 and N12.

/// An in-file variant of the product's slab test: separate reciprocals for the
/// near and far planes (Embree's robust mode rounds them down and up) and a
/// factor on the slabs' far bound. Comparisons are written as the product's, so
/// a NaN slab loses them.
float slab_variant(const Aabb& b, const PreparedRay& r, float tmin, float tmax, float near_scale,
                   float far_scale, float far_factor) {
  float t0 = tmin, t1 = tmax;
  for (int a = 0; a < 3; ++a) {
    const float lo = b.lo[a], hi = b.hi[a], o = r.ray.org[a];
    const float near = ((r.neg[a] ? hi : lo) - o) * (r.inv_dir[a] * near_scale);
    const float far = ((r.neg[a] ? lo : hi) - o) * (r.inv_dir[a] * far_scale);
    t0 = near > t0 ? near : t0;
    t1 = far < t1 ? far : t1;
  }
  if (t1 != tmax) t1 *= far_factor;
  return t0 <= t1 ? t0 : kInfinity;
}

float slab_no_factor(const Aabb& b, const PreparedRay& r, float tmin, float tmax) {
  return slab_variant(b, r, tmin, tmax, 1.f, 1.f, 1.f);
}

/// Embree 3 robust traversal: rdir x (1 -+ 3 * 2^-23) for near and far, no factor.
float slab_embree(const Aabb& b, const PreparedRay& r, float tmin, float tmax) {
  return slab_variant(b, r, tmin, tmax, 1.f - 3.f * 0x1p-23f, 1.f + 3.f * 0x1p-23f, 1.f);
}

/// Smits (1998) as textbooks print it: the slab is picked by `d >= 0` (so d = -0
/// takes the positive branch), the x slab initialises the interval (a NaN there
/// survives), and the final test is strict (edge-on rays miss).
bool textbook_slab(const Aabb& b, Vec3 o, Vec3 d, float tmin, float tmax, bool& nan_out) {
  float t0 = 0.f, t1 = 0.f;
  for (int a = 0; a < 3; ++a) {
    float n0, n1;
    if (d[a] >= 0.f) {
      n0 = (b.lo[a] - o[a]) / d[a];
      n1 = (b.hi[a] - o[a]) / d[a];
    } else {
      n0 = (b.hi[a] - o[a]) / d[a];
      n1 = (b.lo[a] - o[a]) / d[a];
    }
    if (a == 0) {
      t0 = n0;
      t1 = n1;
      continue;
    }
    if (t0 > n1 || n0 > t1) {
      nan_out = std::isnan(t0) || std::isnan(t1);
      return false;
    }
    if (n0 > t0) t0 = n0;
    if (n1 < t1) t1 = n1;
  }
  nan_out = std::isnan(t0) || std::isnan(t1);
  return t0 < tmax && t1 > tmin;
}

// ===========================================================================
// N11: every combination of per-axis states, the answer in exact double.

struct AxisState {
  float d, lo, hi, o;
};

std::vector<AxisState> axis_states() {
  // +-0, the smallest denormal (1/d = inf), a denormal with a finite 1/d
  // (2^127, whose multiples overflow), and +-1.
  const float dirs[] = {0.f, -0.f, 0x1p-149f, -0x1p-149f, 0x1p-127f, -0x1p-127f, 1.f, -1.f};
  std::vector<AxisState> out;
  for (float d : dirs) {
    for (float o : {-1.f, 0.f, -0.f, 1.f, 2.f, 3.f}) out.push_back({d, 0.f, 2.f, o});  // thick
    for (float o : {-1.f, 0.f, -0.f, 1.f}) out.push_back({d, 0.f, 0.f, o});  // zero thickness
  }
  return out;
}

/// The closed slab test in double; every distance here is a small integer
/// times a power of two, so it is exact. Edge-on (touching) is a hit. `grown`
/// moves every face out by one float: a ray that hits only that box passes
/// within an ulp of the real one (AMBIGUOUS in the sense of NUMERICS.md 0), so a
/// hit there is conservative, not wrong.
struct SlabTruth {
  bool hit;
  double entry;
};

SlabTruth slab_truth(const AxisState* s[3], float tmin, float tmax, bool grown = false) {
  double t0 = tmin, t1 = tmax;
  for (int a = 0; a < 3; ++a) {
    const AxisState& x = *s[a];
    const float lo = grown ? next_float_down(x.lo) : x.lo;
    const float hi = grown ? next_float_up(x.hi) : x.hi;
    if (x.d == 0.f) {
      if (x.o < lo || x.o > hi) return {false, 0.0};
      continue;
    }
    const double u = (double(lo) - x.o) / x.d, v = (double(hi) - x.o) / x.d;
    t0 = std::max(t0, std::min(u, v));
    t1 = std::min(t1, std::max(u, v));
  }
  return {t0 <= t1, t0};
}

}  // namespace

void stress_n11(StressContext& ctx) {
  const std::vector<AxisState> states = axis_states();
  std::vector<std::pair<float, float>> spans = {{0.f, 1.f}, {0.f, kInfinity}};
  if (ctx.full())
    spans = {{0.f, 0.5f}, {0.f, 1.f},       {0.f, 2.f}, {0.f, kInfinity},
             {1.f, 1.f},  {1.f, kInfinity}, {1.f, 2.f}, {0.5f, 3.f}};
  double cases = 0, beyond_float = 0, mismatch = 0, wrong_entry = 0, false_miss = 0, nan = 0;
  double near_hits = 0, untraceable = 0;
  double tb_mismatch = 0, tb_nan = 0;
  std::string first, tb_first;
  auto describe = [](const AxisState* s[3], float tmin, float tmax, const char* what) {
    return strf("%s d=(%a,%a,%a) o=(%g,%g,%g) box x[%g,%g] y[%g,%g] z[%g,%g] t[%g,%g]", what,
                s[0]->d, s[1]->d, s[2]->d, s[0]->o, s[1]->o, s[2]->o, s[0]->lo, s[0]->hi, s[1]->lo,
                s[1]->hi, s[2]->lo, s[2]->hi, tmin, tmax);
  };
  for (const AxisState& sx : states)
    for (const AxisState& sy : states)
      for (const AxisState& sz : states)
        for (const auto& [tmin, tmax] : spans) {
          const AxisState* s[3] = {&sx, &sy, &sz};
          const SlabTruth truth = slab_truth(s, tmin, tmax);
          // A hit beyond FLT_MAX has no float distance; +inf is the only answer.
          if (truth.hit && truth.entry > std::numeric_limits<float>::max()) {
            ++beyond_float;
            continue;
          }
          const Aabb box{Vec3(sx.lo, sy.lo, sz.lo), Vec3(sx.hi, sy.hi, sz.hi)};
          const Vec3 o(sx.o, sy.o, sz.o), d(sx.d, sy.d, sz.d);
          // A direction of subnormals only (but not zero) never reaches a box
          // test: every traversal rejects it first (is_traceable), since 1/d
          // is inf on every axis and no slab answer can be exact for it.
          if (d != Vec3(0.f) && !is_traceable(Ray{o, d, tmin, tmax})) {
            ++untraceable;
            continue;
          }
          ++cases;
          const float t = intersect_box(box, PreparedRay(Ray{o, d, tmin, tmax}), tmin, tmax);
          nan += std::isnan(t);
          // Only a hit can be excused, and only within an ulp of the box.
          const bool near_hit = !truth.hit && slab_truth(s, tmin, tmax, true).hit;
          const bool hit = t < kInfinity;
          if (hit && near_hit) {
            ++near_hits;
          } else if (hit != truth.hit || (hit && t != float(truth.entry))) {
            if (mismatch++ == 0)
              first = describe(s, tmin, tmax, truth.hit ? "expected hit" : "expected miss");
            wrong_entry += hit == truth.hit;
            false_miss += truth.hit && !hit;
          }
          bool tb_nan_out = false;
          const bool tb_hit = textbook_slab(box, o, d, tmin, tmax, tb_nan_out);
          if (tb_hit != truth.hit && !(tb_hit && near_hit))
            if (tb_mismatch++ == 0)
              tb_first = describe(s, tmin, tmax, truth.hit ? "expected hit" : "expected miss");
          tb_nan += tb_nan_out;
        }
  const std::string sizes = strf(
      "%.0f cases (%zu axis states^3 x %zu [tmin,tmax]; %.0f hits beyond FLT_MAX skipped; "
      "%.0f hits on rays within 1 ulp of the box; %.0f subnormal-only directions rejected before "
      "any box test)",
      cases, states.size(), spans.size(), beyond_float, near_hits, untraceable);
  ctx.report("N11", "robust", "-", "mismatches vs exact slab (hit/miss or entry)", mismatch, 0,
             true,
             mismatch > 0 ? strf("%.0f false hits, %.0f false misses, %.0f wrong entries; first: ",
                                 mismatch - false_miss - wrong_entry, false_miss, wrong_entry) +
                                first + "; " + sizes
                          : sizes);
  ctx.report("N11", "robust", "-", "NaN in returned t", nan, 0, true);
  ctx.report("N11", "textbook", "-", "mismatches vs exact slab (hit/miss)", tb_mismatch, 0, false,
             tb_first);
  ctx.report("N11", "textbook", "-", "NaN in t0/t1", tb_nan, 0, false);
}

namespace {

// ===========================================================================
// N12: grazing rays against an exact slab test.

struct SlabPair {
  Aabb box;
  Vec3 o, d;
  float tmax = kInfinity;
};

/// How many bits the exact a - b can need: from one above the leading bit of the
/// larger down to the lowest bit either float can hold.
int difference_bits(float a, float b) {
  auto top = [](float x) {
    int e = 0;
    std::frexp(x, &e);
    return x == 0.f ? -150 : e;
  };
  auto low = [&](float x) { return x == 0.f ? 1000 : std::max(top(x) - 24, -149); };
  const int hi = std::max(top(a), top(b)) + 1, lo = std::min(low(a), low(b));
  return lo > hi ? 0 : hi - lo;
}

struct ExactSlab {
  bool overlap = false;
  bool verified = true;  ///< false: a difference too wide for exact 113-bit products
  bool quad = false;     ///< decided by the 113-bit path
};

/// Whether [tmin, tmax] meets the closed box for the float ray, exactly. A
/// double evaluation with an error bound decides most cases; the rest compare
/// the slab fractions cross-multiplied in 113 bits, which is exact while each
/// difference b - o fits 89 bits (89 + 24 = 113).
ExactSlab exact_slab(const Aabb& b, Vec3 o, Vec3 d, float tmin, float tmax) {
  ExactSlab out;
  double t0 = tmin, t1 = tmax, mag = std::abs(double(tmin));
  bool active[3];
  for (int a = 0; a < 3; ++a) {
    active[a] = d[a] != 0.f;
    if (!active[a]) {
      if (o[a] < b.lo[a] || o[a] > b.hi[a]) return out;
      continue;
    }
    const double u = (double(b.lo[a]) - o[a]) / d[a], v = (double(b.hi[a]) - o[a]) / d[a];
    t0 = std::max(t0, std::min(u, v));
    t1 = std::min(t1, std::max(u, v));
    mag = std::max({mag, std::abs(u), std::abs(v)});
  }
  // Each distance has two roundings (2^-52 relative); 8 ulps of the largest covers both ends.
  const double bound = 8.0 * 0x1p-53 * mag;
  if (t1 - t0 > bound || t1 == kInfinity) {
    out.overlap = t0 <= t1;
    return out;
  }
  if (t0 - t1 > bound) return out;
  out.quad = true;
  // Per axis near = n / s and far = f / s with s = |d| > 0.
  Quad n[3], f[3], s[3];
  for (int a = 0; a < 3; ++a) {
    if (!active[a]) continue;
    if (difference_bits(b.lo[a], o[a]) > 89 || difference_bits(b.hi[a], o[a]) > 89) {
      out.verified = false;
      return out;
    }
    const bool pos = d[a] > 0.f;
    s[a] = std::abs(d[a]);
    n[a] = pos ? Quad(b.lo[a]) - Quad(o[a]) : Quad(o[a]) - Quad(b.hi[a]);
    f[a] = pos ? Quad(b.hi[a]) - Quad(o[a]) : Quad(o[a]) - Quad(b.lo[a]);
  }
  if (!(tmin <= tmax)) return out;
  for (int i = 0; i < 3; ++i) {
    if (!active[i]) continue;
    if (n[i] > Quad(tmax) * s[i] || Quad(tmin) * s[i] > f[i]) return out;
    for (int j = 0; j < 3; ++j)
      if (active[j] && n[i] * s[j] > f[j] * s[i]) return out;
  }
  out.overlap = true;
  return out;
}

/// A box from the unit cube's neighbourhood, placed by p and rounded to float.
Aabb random_box(StressRng& rng, const Placement& p) {
  const DVec3 lo(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  const DVec3 ext(rng.log_uniform(-1.3, 0.3), rng.log_uniform(-1.3, 0.3),
                  rng.log_uniform(-1.3, 0.3));
  return {p.to_float(lo), p.to_float(lo + ext)};
}

/// A ray through a corner or an edge point of the float box that only touches
/// it there, then each direction component moved by up to 6 ulps: the exact
/// answer is decided by the last bits, which is where the float slab errs.
SlabPair grazing_pair(StressRng& rng, const Placement& p) {
  SlabPair pr;
  pr.box = random_box(rng, p);
  const bool corner = rng.uniform() < 0.5;
  const int free_axis = corner ? -1 : int(rng.uniform() * 3.0);
  DVec3 target, out_sign;
  for (int a = 0; a < 3; ++a) {
    const bool at_hi = rng.uniform() < 0.5;
    target[a] = at_hi ? pr.box.hi[a] : pr.box.lo[a];
    out_sign[a] = at_hi ? 1.0 : -1.0;
  }
  // The line stays outside unless it heads inwards on every constrained axis,
  // so the signs of out_sign * d must be mixed over those axes.
  int pattern;
  if (corner) {
    pattern = 1 + int(rng.uniform() * 6.0);  // 3 bits, not all equal
  } else {
    target[free_axis] = pr.box.lo[free_axis] +
                        rng.uniform() * (double(pr.box.hi[free_axis]) - pr.box.lo[free_axis]);
    pattern = rng.uniform() < 0.5 ? 1 : 2;  // two constrained axes, opposite
  }
  const DVec3 u = rng.unit_vector();
  DVec3 dir;
  for (int a = 0, bit = 0; a < 3; ++a) {
    if (a == free_axis) {
      dir[a] = u[a];
      continue;
    }
    const double outward = (pattern >> bit++) & 1 ? 1.0 : -1.0;
    dir[a] = std::abs(u[a]) * outward * out_sign[a];
  }
  const double reach = rng.log_uniform(-0.5, 1.0) * p.scale;
  pr.o = Vec3(target - reach * dir);
  DVec3 aim = target - DVec3(pr.o);
  if (!(length(aim) > 0.0)) aim = dir;  // the origin rounded onto the target
  pr.d = Vec3(aim / length(aim));
  for (int a = 0; a < 3; ++a) pr.d[a] = step_ulps(pr.d[a], int(rng.uniform() * 13.0) - 6);
  return pr;
}

/// A generic pair (origin in a ball around the box, any direction): the
/// traversal's everyday case, where the factor's extra hits are its cost.
SlabPair uniform_pair(StressRng& rng, const Placement& p) {
  SlabPair pr;
  pr.box = random_box(rng, p);
  pr.o = p.to_float(rng.in_ball(4.0));
  pr.d = Vec3(rng.unit_vector());
  return pr;
}

struct SlabCounts {
  double pairs = 0, exact_hits = 0, quad = 0, unverified = 0;
  double miss_robust = 0, miss_plain = 0, miss_embree = 0;
  double hits_robust = 0, hits_plain = 0;
  void operator+=(const SlabCounts& o) {
    pairs += o.pairs;
    exact_hits += o.exact_hits;
    quad += o.quad;
    unverified += o.unverified;
    miss_robust += o.miss_robust;
    miss_plain += o.miss_plain;
    miss_embree += o.miss_embree;
    hits_robust += o.hits_robust;
    hits_plain += o.hits_plain;
  }
};

void count_pair(const SlabPair& pr, SlabCounts& c) {
  const ExactSlab ex = exact_slab(pr.box, pr.o, pr.d, 0.f, pr.tmax);
  if (!ex.verified) {
    ++c.unverified;
    return;
  }
  ++c.pairs;
  c.quad += ex.quad;
  c.exact_hits += ex.overlap;
  const PreparedRay r(Ray{pr.o, pr.d, 0.f, pr.tmax});
  const bool robust = intersect_box(pr.box, r, 0.f, pr.tmax) < kInfinity;
  const bool plain = slab_no_factor(pr.box, r, 0.f, pr.tmax) < kInfinity;
  const bool embree = slab_embree(pr.box, r, 0.f, pr.tmax) < kInfinity;
  c.hits_robust += robust;
  c.hits_plain += plain;
  if (ex.overlap) {
    c.miss_robust += !robust;
    c.miss_plain += !plain;
    c.miss_embree += !embree;
  }
}

}  // namespace

void stress_n12(StressContext& ctx) {
  const std::vector<Placement> grid = placement_grid(!ctx.full());
  const int per_placement = ctx.pick(200000, 10000000) / int(grid.size());
  SlabCounts graze, tmax_edge, uniform;
  WorstCase w_robust, w_plain, w_embree, w_tmax;
  for (size_t g = 0; g < grid.size(); ++g) {
    const Placement& p = grid[g];
    StressRng rng(0x4E12 + g);
    SlabCounts local, local_tmax;
    for (int i = 0; i < per_placement; ++i) {
      count_pair(grazing_pair(rng, p), local);
      count_pair(uniform_pair(rng, p), uniform);
      // A quarter as many more grazing pairs with tmax at the entry +- 2 ulps:
      // the bound the product leaves unstretched (far == tmax).
      if (i % 4 == 0) {
        SlabPair pr = grazing_pair(rng, p);
        double entry = 0.0;
        for (int a = 0; a < 3; ++a) {
          if (pr.d[a] == 0.f) continue;
          const double near =
              ((pr.d[a] > 0.f ? pr.box.lo[a] : pr.box.hi[a]) - double(pr.o[a])) / pr.d[a];
          entry = std::max(entry, near);
        }
        pr.tmax = step_ulps(float(entry), int(rng.uniform() * 5.0) - 2);
        count_pair(pr, local_tmax);
      }
    }
    w_robust.add(local.miss_robust, p.label());
    w_plain.add(local.miss_plain, p.label());
    w_embree.add(local.miss_embree, p.label());
    w_tmax.add(local_tmax.miss_robust, p.label());
    graze += local;
    tmax_edge += local_tmax;
  }
  const std::string sizes = strf(
      "%.0f grazing pairs over %zu placements, %.0f exact hits, %.0f by 113-bit path, "
      "%.0f unverified",
      graze.pairs, grid.size(), graze.exact_hits, graze.quad, graze.unverified);
  auto with = [](const WorstCase& w, const std::string& s) { return w.count > 0 ? w.detail() : s; };
  ctx.report("N12", "robust", "-", "false misses, factor 1+2gamma(3)", graze.miss_robust, 0, true,
             with(w_robust, sizes));
  ctx.report("N12", "no-factor", "-", "false misses, same test without factor", graze.miss_plain, 0,
             false, w_plain.detail());
  ctx.report("N12", "embree-rdir", "-", "false misses, rdir x (1 -+ 3*2^-23)", graze.miss_embree, 0,
             false, w_embree.detail());
  const double inc_uniform = (uniform.hits_robust - uniform.hits_plain) / uniform.hits_plain;
  ctx.report("N12", "robust", "-", "false-hit increase of factor, uniform pairs", inc_uniform, 1e-5,
             false,
             strf("%.0f extra of %.0f accepted, %.0f pairs, %.0f false misses",
                  uniform.hits_robust - uniform.hits_plain, uniform.hits_plain, uniform.pairs,
                  uniform.miss_robust));
  const double inc_graze = (graze.hits_robust - graze.hits_plain) / graze.hits_plain;
  ctx.report("N12", "robust", "-", "false-hit increase of factor, grazing pairs", inc_graze, 1e-5,
             false,
             strf("%.0f extra of %.0f accepted (adversarial: every pair is a near-tie)",
                  graze.hits_robust - graze.hits_plain, graze.hits_plain));
  ctx.report(
      "N12", "robust", "-", "false misses, tmax = entry +- 2 ulp (info)", tmax_edge.miss_robust, 0,
      false,
      with(w_tmax, strf("%.0f pairs", tmax_edge.pairs)) +
          strf(", no-factor %.0f, embree-rdir %.0f", tmax_edge.miss_plain, tmax_edge.miss_embree));
}

}  // namespace whitted
