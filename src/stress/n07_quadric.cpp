// N7 (NUMERICS.md H4): the quadric degeneracy suite. Rays where a quadric's
// quadratic degenerates (a = 0 along an axis or a generator, a double root on a
// tangent or through a cone's apex, a root at t = 0 from an origin on the
// surface) are judged against a reference solved in binary128.
//
// The lab oracle cannot judge quadrics: it re-runs the render path's own double
// solver and only flags grazing hits, so the path under test would agree with it
// by construction. The reference here takes the same float ray, coefficients and
// world_to_local matrix, solves in __float128, and bounds what a backward-stable
// double solver may return: wherever |f(t)| (f = a t^2 + b t + c along the ray)
// lies within the double error bound of evaluating f, a root may or may not be
// seen. That is the AMBIGUOUS band of NUMERICS.md 0, with the render path's
// double arithmetic in place of float.

#include "geometry/textbook.h"
#include "scene/shapes.h"
#include "stress/stress_util.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <string>
#include <vector>

namespace whitted {

namespace {

__extension__ typedef __float128 Quad;
using Coefficients = std::array<double, 10>;
using QVec = std::array<Quad, 3>;
using Mag = std::array<double, 3>;

constexpr double kUnit = 0x1p-53;  // double unit roundoff
// Roundings a double evaluation of a, b and c may lose, counted generously: the
// transform to local space (4 deep), the products (3) and a sum of 10 terms.
constexpr double kRoundings = 32.0;
constexpr double kFar = 1e30;      // beyond every clip box at every placement
constexpr double kTUlps = 8.0;     // metric (c)
constexpr double kAxisUlps = 4.0;  // metric (d)
// A root whose band is wider than this many float ulps has no t a double solver
// can promise to 8 ulps: it is AMBIGUOUS for accuracy though it surely exists.
constexpr double kIllUlps = 4.0;

/// Newton from the double root: two steps reach binary128 (libquadmath is not linked).
Quad qsqrt(Quad x) {
  if (!(x > 0)) return 0;
  const double y0 = std::sqrt(static_cast<double>(x));
  if (!(y0 > 0) || !std::isfinite(y0)) return 0;
  Quad y = y0;
  for (int i = 0; i < 2; ++i) y = 0.5 * (y + x / y);
  return y;
}

double float_ulp(double t) {
  const float f = static_cast<float>(std::abs(t));
  if (!std::isfinite(f)) return INFINITY;
  return double(next_float_up(f)) - double(f);
}

/// a, b, c of f(o + t d) in the order quadric.cpp sums them; with |k| and
/// magnitudes it gives the sums of absolute terms that bound their rounding.
template <class T, class V>
void line_coefficients(const Coefficients& k, const V& o, const V& d, T& a, T& b, T& c) {
  a = k[0] * d[0] * d[0] + k[1] * d[1] * d[1] + k[2] * d[2] * d[2] + k[3] * d[0] * d[1] +
      k[4] * d[0] * d[2] + k[5] * d[1] * d[2];
  b = 2 * (k[0] * o[0] * d[0] + k[1] * o[1] * d[1] + k[2] * o[2] * d[2]) +
      k[3] * (o[0] * d[1] + o[1] * d[0]) + k[4] * (o[0] * d[2] + o[2] * d[0]) +
      k[5] * (o[1] * d[2] + o[2] * d[1]) + k[6] * d[0] + k[7] * d[1] + k[8] * d[2];
  c = k[0] * o[0] * o[0] + k[1] * o[1] * o[1] + k[2] * o[2] * o[2] + k[3] * o[0] * o[1] +
      k[4] * o[0] * o[2] + k[5] * o[1] * o[2] + k[6] * o[0] + k[7] * o[1] + k[8] * o[2] + k[9];
}

// ---------------------------------------------------------------------------
// The binary128 reference.

struct Poly {
  Quad a, b, c;
  Quad at(Quad t) const { return (a * t + b) * t + c; }
};

/// Roots in (0, kFar), cancellation-free.
int positive_roots(const Poly& p, Quad out[2]) {
  int n = 0;
  auto keep = [&](Quad r) {
    if (r > 0 && r < kFar && (n == 0 || r != out[0])) out[n++] = r;
  };
  if (p.a == 0) {
    if (p.b != 0) keep(-p.c / p.b);
    return n;
  }
  const Quad disc = p.b * p.b - 4 * p.a * p.c;
  if (disc < 0) return 0;
  const Quad s = qsqrt(disc);
  const Quad q = -0.5 * (p.b + (p.b < 0 ? -s : s));
  keep(q / p.a);
  if (q != 0) keep(p.c / q);
  if (n == 2 && out[0] > out[1]) std::swap(out[0], out[1]);
  return n;
}

struct Window {
  double lo = 0, hi = 0;
  bool near(double t) const {
    return t >= lo - kTUlps * float_ulp(lo) && t <= hi + kTUlps * float_ulp(hi);
  }
};

/// What the float ray may legitimately get: hits in the optional windows (roots
/// that may or may not be seen, in front of the first sure one), then the first
/// sure hit, else a miss.
struct Reference {
  std::array<Window, 5> optional;
  int n_optional = 0;
  bool hit = false;  ///< a root that exists and passes the clip under every rounding
  double t = 0;
  Window window;           ///< where a double solver may put it
  bool ill = false;        ///< window wider than kIllUlps
  bool exact_hit = false;  ///< the unperturbed answer, for in-band disagreements
  double exact_t = 0;
  bool ambiguous() const { return n_optional > 0 || (hit && ill); }
};

struct Span {
  Quad t0, t1;
  bool empty() const { return !(t0 <= t1); }
};

/// The part of the ray inside the clip box grown by `grow` per axis (shrunk if negative).
Span slab(const QVec& o, const QVec& d, const Quadric& q, const Mag& grow) {
  Span s{0, kFar};
  for (int i = 0; i < 3; ++i) {
    const Quad lo = Quad(q.clip_lo[i]) - grow[i], hi = Quad(q.clip_hi[i]) + grow[i];
    if (!(lo <= hi)) return {1, 0};
    if (d[i] == 0) {
      if (o[i] < lo || o[i] > hi) return {1, 0};
      continue;
    }
    Quad ta = (lo - o[i]) / d[i], tb = (hi - o[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    if (ta > s.t0) s.t0 = ta;
    if (tb < s.t1) s.t1 = tb;
  }
  return s;
}

Reference reference(const Quadric& q, const Ray& ray) {
  // Local ray: the double matrix times the float ray, each product exact.
  const DMat4& m = q.world_to_local;
  QVec o, d;
  Mag om, dm;
  for (int i = 0; i < 3; ++i) {
    o[i] = m[3][i];
    om[i] = std::abs(m[3][i]);
    d[i] = 0;
    dm[i] = 0;
    for (int j = 0; j < 3; ++j) {
      o[i] += Quad(m[j][i]) * ray.org[j];
      d[i] += Quad(m[j][i]) * ray.dir[j];
      om[i] += std::abs(m[j][i] * ray.org[j]);
      dm[i] += std::abs(m[j][i] * ray.dir[j]);
    }
  }
  Coefficients mk;
  for (int i = 0; i < 10; ++i) mk[i] = std::abs(q.coef[i]);
  Quad a, b, c;
  double am, bm, cm;
  line_coefficients(q.coef, o, d, a, b, c);
  line_coefficients(mk, om, dm, am, bm, cm);
  // The render path's rule of treating |a| <= 8 DBL_EPSILON (sum |A..F|) |d|^2
  // as 0 is deliberately not an allowed perturbation: (c) is what tests it.
  const double da = kRoundings * kUnit * am;
  const double db = kRoundings * kUnit * bm, dc = kRoundings * kUnit * cm;
  const Poly f{a, b, c}, f_lo{a - da, b - db, c - dc}, f_hi{a + da, b + db, c + dc};

  Reference ref;
  Quad roots[2];
  const int n_roots = positive_roots(f, roots);
  for (int i = 0; i < n_roots && !ref.exact_hit; ++i) {
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      const Quad p = o[k] + roots[i] * d[k];
      inside = inside && p >= Quad(q.clip_lo[k]) && p <= Quad(q.clip_hi[k]);
    }
    ref.exact_hit = inside;
    ref.exact_t = static_cast<double>(roots[i]);
  }

  // The clip box as the render path sees it: its seam tolerance, plus the
  // error of its hit point o + t d, in both directions.
  const DVec3 size = q.clip_hi - q.clip_lo;
  const double tol = 1e-9 * std::max({size.x, size.y, size.z, 1e-300});
  const double loose = 0.01 * std::max({size.x, size.y, size.z});
  const Span reach = slab(o, d, q, {loose, loose, loose});
  if (reach.empty()) return ref;
  Mag grow, shrink;
  for (int i = 0; i < 3; ++i) {
    grow[i] = tol + kRoundings * kUnit * (om[i] + static_cast<double>(reach.t1) * dm[i]);
    shrink[i] = -grow[i];
  }
  const Span outer = slab(o, d, q, grow), inner = slab(o, d, q, shrink);

  // Split t > 0 where f is surely positive, surely negative, or fragile
  // (f - df <= 0 <= f + df, df = da t^2 + db t + dc).
  Quad cuts[4];
  int n_cuts = positive_roots(f_lo, cuts);
  n_cuts += positive_roots(f_hi, cuts + n_cuts);
  // Insertion sort: std::sort on a 4-array trips GCC 12's -Warray-bounds.
  for (int i = 1; i < n_cuts; ++i)
    for (int k = i; k > 0 && cuts[k] < cuts[k - 1]; --k) std::swap(cuts[k], cuts[k - 1]);
  struct Region {
    Quad l, r;
    int sign;
  };
  std::array<Region, 5> regions;
  int n_regions = 0;
  Quad prev = 0;
  for (int i = 0; i <= n_cuts; ++i) {
    const Quad next = i < n_cuts ? cuts[i] : Quad(kFar);
    if (!(next > prev)) continue;
    const Quad mid = 0.5 * (prev + next);
    const int sign = f_lo.at(mid) > 0 ? 1 : (f_hi.at(mid) < 0 ? -1 : 0);
    if (n_regions > 0 && regions[n_regions - 1].sign == sign)
      regions[n_regions - 1].r = next;
    else
      regions[n_regions++] = {prev, next, sign};
    prev = next;
  }

  for (int i = 0; i < n_regions && !ref.hit; ++i) {
    const Region& g = regions[i];
    if (g.sign != 0) continue;
    if (outer.empty() || g.r < outer.t0 || g.l > outer.t1) continue;  // surely clipped
    const bool clip_sure = !inner.empty() && g.l >= inner.t0 && g.r <= inner.t1;
    // A sure crossing has sure, opposite signs on both sides; a fragile region
    // at t = 0 (origin on the surface) or with equal signs (tangent) may hold
    // zero or two roots.
    const bool crossing = i > 0 && i + 1 < n_regions && regions[i - 1].sign == -regions[i + 1].sign;
    const Window w{static_cast<double>(g.l), static_cast<double>(g.r)};
    if (!(crossing && clip_sure)) {
      ref.optional[ref.n_optional++] = w;
      continue;
    }
    Quad t = 0.5 * (g.l + g.r);
    for (int k = 0; k < n_roots; ++k)
      if (roots[k] >= g.l && roots[k] <= g.r) t = roots[k];
    ref.hit = true;
    ref.t = static_cast<double>(t);
    ref.window = w;
    ref.ill = static_cast<double>(g.r - g.l) > kIllUlps * float_ulp(ref.t);
  }
  return ref;
}

struct Judgement {
  bool wrong = false;       ///< (b): a sure hit missed, or a hit where none may be
  bool checked = false;     ///< the sure hit, found, compared with t_ref
  bool inaccurate = false;  ///< (c)
  bool in_band = false;     ///< acceptable, but not the unperturbed answer
};

Judgement judge(const Reference& ref, bool hit, float t) {
  Judgement j;
  if (!hit) {
    j.wrong = ref.hit;
  } else if (!std::any_of(ref.optional.begin(), ref.optional.begin() + ref.n_optional,
                          [&](const Window& w) { return w.near(t); })) {
    if (!ref.hit) {
      j.wrong = true;
    } else if (!ref.ill) {
      j.checked = true;
      j.inaccurate = std::abs(t - ref.t) > kTUlps * float_ulp(ref.t);
    } else {
      j.inaccurate = !ref.window.near(t);
    }
  }
  if (!j.wrong && !j.inaccurate)
    j.in_band = hit != ref.exact_hit ||
                (hit && std::abs(t - ref.exact_t) > kTUlps * float_ulp(ref.exact_t));
  return j;
}

// ---------------------------------------------------------------------------
// The rays, built in the quadric's local frame and rounded to float once.

enum Category { kAxis, kTilted, kGenerator, kApex, kTangent, kOnSurface, kOnAxis, kCategories };
const char* const kCategoryName[kCategories] = {
    "axis-parallel", "tilted 2^-k", "generator", "apex/vertex", "tangent", "on surface", "on axis"};

DVec3 gradient(const Coefficients& k, DVec3 p) {
  return {2 * k[0] * p.x + k[3] * p.y + k[4] * p.z + k[6],
          2 * k[1] * p.y + k[3] * p.x + k[5] * p.z + k[7],
          2 * k[2] * p.z + k[4] * p.x + k[5] * p.y + k[8]};
}

/// u^T A v for the quadratic part A.
double form(const Coefficients& k, DVec3 u, DVec3 v) {
  return k[0] * u.x * v.x + k[1] * u.y * v.y + k[2] * u.z * v.z +
         0.5 * (k[3] * (u.x * v.y + u.y * v.x) + k[4] * (u.x * v.z + u.z * v.x) +
                k[5] * (u.y * v.z + u.z * v.y));
}

struct Frame {
  DMat4 l2w;
  DMat3 lin;
  double scale;  ///< length of local y in world: dividing by it keeps dyadic directions exact
};

struct SurfacePoint {
  DVec3 p, n, e1, e2;  ///< point, unit gradient, tangent basis (local)
};

class RayMaker {
 public:
  RayMaker(const Quadric& q, const Frame& f, uint64_t seed) : q_(q), f_(f), rng_(seed) {
    nulls_ = null_directions();
    DVec3 u;
    for (int i = 0; i < 16 && !has_rulings_; ++i) has_rulings_ = ruling(surface_point(), u);
  }

  /// Whether the quadric has rays of this kind (an apex, lines or a = 0 directions).
  bool applies(Category c) const {
    if (c == kApex) return !axis_points().empty();
    if (c == kGenerator) return has_rulings_ || !nulls_.empty();
    return true;
  }

  /// The local-axis points on the surface (a cone's apex, a paraboloid's vertex).
  std::vector<DVec3> axis_points() const {
    double roots[2];
    std::vector<DVec3> out;
    const int n = solve_quadratic(q_.coef[1], q_.coef[7], q_.coef[9], 0.0, roots);
    for (int i = 0; i < n; ++i)
      if (roots[i] >= q_.clip_lo.y && roots[i] <= q_.clip_hi.y) out.push_back({0, roots[i], 0});
    return out;
  }

  /// A direction with a = 0 in the tangent plane at s (a line of the surface), if any.
  bool ruling(const SurfacePoint& s, DVec3& u) {
    const auto& k = q_.coef;
    const double al = form(k, s.e1, s.e1), be = form(k, s.e1, s.e2), ga = form(k, s.e2, s.e2);
    const double mag = std::abs(al) + std::abs(be) + std::abs(ga);
    double disc = be * be - al * ga;
    if (disc < -1e-12 * mag * mag) return false;
    disc = std::max(disc, 0.0);
    if (std::abs(ga) <= 1e-12 * mag) {
      u = s.e2;
    } else {
      const double sign = rng_.uniform() < 0.5 ? -1.0 : 1.0;
      u = glm::normalize(s.e1 + ((-be + sign * std::sqrt(disc)) / ga) * s.e2);
    }
    return true;
  }

  SurfacePoint surface_point() {
    const DVec3 lo = q_.clip_lo, hi = q_.clip_hi, m = 0.05 * (hi - lo);
    for (;;) {
      const DVec3 p =
          lo + m + DVec3(rng_.uniform(), rng_.uniform(), rng_.uniform()) * (hi - lo - 2.0 * m);
      const DVec3 u = rng_.unit_vector();
      double a, b, c, roots[2];
      line_coefficients(q_.coef, p, u, a, b, c);
      const int n = solve_quadratic(a, b, c, 0.0, roots);
      for (int i = 0; i < n; ++i) {
        const DVec3 s = p + roots[i] * u;
        if (glm::all(glm::greaterThanEqual(s, lo + m)) && glm::all(glm::lessThanEqual(s, hi - m)))
          return basis(s);
      }
    }
  }

  Ray make(Category c) {
    switch (c) {
      case kAxis:
      case kTilted: {
        const double sign = rng_.uniform() < 0.5 ? -1.0 : 1.0;
        const double tilt =
            c == kTilted ? std::ldexp(1.0, -10 - static_cast<int>(rng_.next() % 31)) : 0.0;
        const double psi = rng_.uniform(0, 2 * kPi);
        const DVec3 d{tilt * std::cos(psi), sign, tilt * std::sin(psi)};
        return along(axis_origin(tilt), d);
      }
      case kGenerator:
        return generator();
      case kApex: {
        const auto pts = axis_points();
        const DVec3 apex = pts[rng_.next() % pts.size()];
        return aimed(apex + rng_.uniform(0.5, 3.0) * rng_.unit_vector(), apex);
      }
      case kTangent: {
        // Through s + m 2^-23 n along a tangent: the discriminant is 0 +- m ulps.
        const SurfacePoint s = surface_point();
        const double th = rng_.uniform(0, 2 * kPi);
        const DVec3 u = std::cos(th) * s.e1 + std::sin(th) * s.e2;
        const double m = static_cast<double>(rng_.next() % 17) - 8.0;
        const DVec3 target = s.p + std::ldexp(m, -23) * s.n;
        return aimed(target - rng_.uniform(0.5, 2.5) * u, target);
      }
      case kOnSurface:
        return {Vec3(world(surface_point().p)), Vec3(rng_.unit_vector())};
      case kOnAxis: {
        const DVec3 o{0, rng_.uniform(q_.clip_lo.y, q_.clip_hi.y), 0};
        return {Vec3(world(o)), Vec3(rng_.unit_vector())};
      }
      case kCategories:
        break;
    }
    return {};
  }

  /// NUMERICS.md H4 (d): exactly parallel to a paraboloid's axis, from above,
  /// below and inside the bowl, over the inner 90% of the radius.
  Ray paraboloid_axis() {
    const double r = q_.clip_hi.x, h = q_.clip_hi.y;
    const double rho = 0.9 * r * std::sqrt(rng_.uniform()), phi = rng_.uniform(0, 2 * kPi);
    const double x = rho * std::cos(phi), z = rho * std::sin(phi),
                 y_surface = rho * rho * h / (r * r);
    const double pick = rng_.uniform();
    if (pick < 1.0 / 3) return along({x, h + rng_.uniform(0.1, 2.0), z}, {0, -1, 0});
    if (pick < 2.0 / 3) return along({x, -rng_.uniform(0.1, 2.0), z}, {0, 1, 0});
    return along({x, rng_.uniform(y_surface + 0.05 * h, h), z}, {0, -1, 0});
  }

 private:
  SurfacePoint basis(DVec3 p) const {
    SurfacePoint s;
    s.p = p;
    s.n = glm::normalize(gradient(q_.coef, p));
    const DVec3 helper = std::abs(s.n.x) < 0.9 ? DVec3(1, 0, 0) : DVec3(0, 1, 0);
    s.e1 = glm::normalize(glm::cross(s.n, helper));
    s.e2 = glm::cross(s.n, s.e1);
    return s;
  }

  DVec3 world(DVec3 p) const { return DVec3(f_.l2w * glm::dvec4(p, 1.0)); }
  Ray along(DVec3 o, DVec3 d) const { return {Vec3(world(o)), Vec3(f_.lin * d / f_.scale)}; }
  /// From the float origin to a double target, so the ray misses it by the
  /// direction's rounding only.
  Ray aimed(DVec3 o, DVec3 target) const {
    const Vec3 of(world(o));
    return {of, Vec3(glm::normalize(world(target) - DVec3(of)))};
  }

  /// Half uniform over the clip box grown by a quarter and at any height (it
  /// may start outside), half near the surface: 10^U(-9,-1) off it, or for a
  /// ray tilted by `tilt` off by (|n.y| + tilt) 10^U(-2,0.5), so that it crosses
  /// at t in about [0.01, 3] even where it runs along a cylinder's wall.
  DVec3 axis_origin(double tilt) {
    const DVec3 lo = q_.clip_lo, hi = q_.clip_hi;
    if (rng_.uniform() < 0.5) {
      const DVec3 g = 0.25 * (hi - lo);
      DVec3 o =
          lo - g + DVec3(rng_.uniform(), rng_.uniform(), rng_.uniform()) * (hi - lo + 2.0 * g);
      o.y = rng_.uniform(lo.y - 1.0, hi.y + 1.0);
      return o;
    }
    const SurfacePoint s = surface_point();
    const double sign = rng_.uniform() < 0.5 ? -1.0 : 1.0;
    const double off =
        tilt > 0 ? (std::abs(s.n.y) + tilt) * rng_.log_uniform(-2, 0.5) : rng_.log_uniform(-9, -1);
    return s.p + sign * off * s.n;
  }

  /// Half parallel to a line of the surface (a generator or a ruling; a = 0 up
  /// to the direction's rounding), half along a dyadic direction with a = 0
  /// exactly through any surface point (one linear root). The origin is in the
  /// surface line, or 10^U(-7,-1) or m 2^-23 off it.
  Ray generator() {
    SurfacePoint s = surface_point();
    DVec3 u;
    if (nulls_.empty() || (has_rulings_ && rng_.uniform() < 0.5)) {
      while (!ruling(s, u)) s = surface_point();
    } else {
      u = nulls_[rng_.next() % nulls_.size()];
    }
    const double pick = rng_.uniform(), sign = rng_.uniform() < 0.5 ? -1.0 : 1.0;
    double off = 0.0;
    if (pick >= 0.4)
      off = rng_.log_uniform(-7, -1);
    else if (pick >= 0.1)
      off = std::ldexp(static_cast<double>(1 + rng_.next() % 8), -23);
    const DVec3 d = (rng_.uniform() < 0.5 ? -1.0 : 1.0) * u;
    return along(s.p + sign * off * s.n - rng_.uniform(0.5, 2.0) * d, d);
  }

  /// Directions with dyadic components in [-2, 2] and u^T A u == 0 exactly.
  std::vector<DVec3> null_directions() const {
    const double steps[] = {-2, -1, -0.5, -0.25, 0, 0.25, 0.5, 1, 2};
    std::vector<DVec3> out;
    for (double x : steps)
      for (double y : steps)
        for (double z : steps) {
          const DVec3 u{x, y, z};
          // One of each +-u pair, the first nonzero component positive.
          const double lead = x != 0 ? x : (y != 0 ? y : z);
          if (lead > 0 && form(q_.coef, u, u) == 0.0) out.push_back(u);
        }
    return out;
  }

  const Quadric& q_;
  Frame f_;
  StressRng rng_;
  std::vector<DVec3> nulls_;
  bool has_rulings_ = false;
};

// ---------------------------------------------------------------------------
// The five quadrics, built by the scene builder as a scene file would.

const char* const kShapeName[] = {"cylinder", "cone", "paraboloid", "hyperboloid", "saddle"};
constexpr int kShapes = 5;
constexpr int kParaboloid = 2;

Scene quadric_scene(const Placement& p) {
  DMat4 xf(p.scale);
  xf[3] = glm::dvec4(DVec3(p.offset), 1.0);
  SceneBuilder b("n7");
  add_cone(b, xf, {0, 0, 0}, {0, 2, 0}, 1.0, 1.0, false, 0);
  add_cone(b, xf, {4, 0, 0}, {2, 0, 0}, 0.0, 1.0, false, 0);  // apex at the base, slope 1/2
  add_paraboloid(b, xf, {8, 0, 0}, {0, 2, 0}, 1.0, false, 0);
  // Radii 0.75 and 1.25 over a height of 4: k = 1/4, so its asymptotic cone has
  // the dyadic directions (+-1/2, 1, 0) and (0, 1, +-1/2).
  add_hyperboloid(b, xf, {12, 0, 0}, {0, 0, 4}, 0.75, 1.25, false, 0);
  // Hyperbolic paraboloid y = (x^2 - z^2) / 2, tilted: its axis is (1, 2, 2) / 3.
  const Coefficients saddle{0.5, 0, -0.5, 0, 0, 0, 0, -1, 0, 0};
  b.add_quadric(saddle, xf * axis_frame({16, 0, 0}, {1, 2, 2}), {-1, -0.5, -1}, {1, 0.5, 1}, -1.0,
                0, b.new_object());
  CameraSpec cam;
  cam.eye = DVec3(xf * glm::dvec4(8, 1, 6, 1));
  cam.look_at = DVec3(xf * glm::dvec4(8, 1, 0, 1));
  b.set_camera(cam);
  return b.finish();
}

/// One ray: the reference's verdict, and each variant's answer judged
/// (index 0 robust, 1 textbook).
struct Verdict {
  bool ambiguous = false;
  bool sure = false;  ///< a sure hit, not ambiguous
  double t_ref = 0;
  std::array<bool, 2> hit{}, nan{};
  std::array<double, 2> t{};
  std::array<Judgement, 2> j{};
};

Verdict evaluate(const Geometry& g, uint32_t shape, const Ray& ray) {
  const Quadric& q = g.quadrics[shape];
  const Reference ref = reference(q, ray);
  Verdict v;
  v.ambiguous = ref.ambiguous();
  v.sure = ref.hit && !ref.ambiguous();
  v.t_ref = ref.t;
  for (int k = 0; k < 2; ++k) {
    float t = 0.f;
    v.hit[k] = intersect_quadric(ray, q, ray.tmin, ray.tmax, t, k == 1);
    v.t[k] = t;
    if (v.hit[k]) {
      const Hit hit{t, g.quadric_begin() + shape};
      const SurfaceInfo s = g.surface(ray, hit);
      const TexCoord uv = g.texcoord(hit, s);
      v.nan[k] = !std::isfinite(t) || !is_finite(s.p) || !is_finite(s.n_outward) ||
                 !std::isfinite(uv.uv.x) || !std::isfinite(uv.uv.y);
    }
    v.j[k] = judge(ref, v.hit[k], t);
  }
  return v;
}

std::vector<Verdict> evaluate_all(const Geometry& g, uint32_t shape, const std::vector<Ray>& rays) {
  // Each ray is judged on its own and summed in order later: the same on any thread count.
  std::vector<Verdict> out(rays.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 32), [&](const auto& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) out[i] = evaluate(g, shape, rays[i]);
  });
  return out;
}

/// One quadric's counts over every (category, placement) batch, each count
/// remembering its worst batch.
struct ShapeTally {
  double rays = 0;
  WorstCase ambiguous;
  std::array<WorstCase, 2> nan, wrong, inaccurate;
  std::array<double, 2> checked{}, in_band{};
  std::string not_applicable;

  void add(const std::vector<Verdict>& batch, const std::string& where) {
    double amb = 0;
    std::array<double, 2> n{}, w{}, in{};
    for (const Verdict& v : batch) {
      amb += v.ambiguous ? 1 : 0;
      for (int k = 0; k < 2; ++k) {
        n[k] += v.nan[k] ? 1 : 0;
        w[k] += v.j[k].wrong ? 1 : 0;
        in[k] += v.j[k].inaccurate ? 1 : 0;
        checked[k] += v.j[k].checked ? 1 : 0;
        in_band[k] += v.j[k].in_band ? 1 : 0;
      }
    }
    rays += static_cast<double>(batch.size());
    ambiguous.add(amb, where);
    for (int k = 0; k < 2; ++k) {
      nan[k].add(n[k], where);
      wrong[k].add(w[k], where);
      inaccurate[k].add(in[k], where);
    }
  }
};

/// Metric (d): every ray must hit, within 4 ulps.
struct AxisTally {
  double rays = 0, sure = 0;
  std::array<WorstCase, 2> failed;

  void add(const std::vector<Verdict>& batch, const std::string& where) {
    std::array<double, 2> f{};
    for (const Verdict& v : batch) {
      rays += 1;
      if (!v.sure) continue;  // not expected: these rays are far from every degeneracy
      sure += 1;
      for (int k = 0; k < 2; ++k)
        f[k] += !v.hit[k] || std::abs(v.t[k] - v.t_ref) > kAxisUlps * float_ulp(v.t_ref) ? 1 : 0;
    }
    for (int k = 0; k < 2; ++k) failed[k].add(f[k], where);
  }
};

std::string join(std::string a, const std::string& b) {
  return b.empty() ? a : a + "; " + b;
}

std::string whole(double v) {
  return std::to_string(static_cast<long long>(v));
}

/// NUMERICS.md H4 on pbrt-v4's double Quadratic: a = b = 0, or a subnormal a,
/// must give no root rather than +-inf or NaN. The render path's interval test
/// would hide such a root, so the solvers are asked directly; `cases` gets the count.
int degenerate_solver_failures(bool textbook, int& cases) {
  const double as[] = {0.0, -0.0, 0x1p-1074, -0x1p-1074, 1e-300, 1e-20};
  const double bs[] = {0.0, -0.0, 0x1p-1074, 1e-300, 1.0};
  const double cs[] = {0.0, 1.0, -1.0, 1e300, -1e300, 0x1p-1074};
  int failures = 0;
  cases = 0;
  for (double a : as)
    for (double b : bs)
      for (double c : cs) {
        double roots[2];
        // The degenerate-a threshold intersect_quadric uses for a unit-scale quadric and ray.
        const int n = textbook ? solve_quadratic_naive(a, b, c, roots)
                               : solve_quadratic(a, b, c, 8 * DBL_EPSILON, roots);
        bool bad = false;
        for (int i = 0; i < n; ++i) bad = bad || !std::isfinite(roots[i]);
        failures += bad ? 1 : 0;
        ++cases;
      }
  return failures;
}

}  // namespace

bool quadric_rehit_is_real_crossing(const Quadric& q, Vec3 source, const Ray& spawned,
                                    float t_hit) {
  const DMat4& m = q.world_to_local;
  QVec o, d;
  for (int i = 0; i < 3; ++i) {
    o[i] = m[3][i];
    d[i] = 0;
    for (int j = 0; j < 3; ++j) {
      o[i] += Quad(m[j][i]) * spawned.org[j];
      d[i] += Quad(m[j][i]) * spawned.dir[j];
    }
  }
  Quad a, b, c;
  line_coefficients(q.coef, o, d, a, b, c);
  // The side the ray leaves towards: where f grows along it at the source point.
  const DVec3 source_local(m * glm::dvec4(DVec3(source), 1.0));
  const double leaving =
      glm::dot(q.normal_to_world * gradient(q.coef, source_local), DVec3(spawned.dir));
  // An origin on the surface or on the far side of it is what H1 is about.
  if (!(c != 0) || (c > 0) != (leaving > 0)) return false;
  Quad roots[2];
  const int n = positive_roots({a, b, c}, roots);
  const DVec3 size = q.clip_hi - q.clip_lo;
  const double tol = 1e-6 * std::max({size.x, size.y, size.z, 1e-300});
  for (int i = 0; i < n; ++i) {
    if (roots[i] > Quad(t_hit) * (1 + Quad(1e-6))) break;
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      const Quad x = o[k] + roots[i] * d[k];
      inside = inside && x >= Quad(q.clip_lo[k]) - tol && x <= Quad(q.clip_hi[k]) + tol;
    }
    if (inside) return true;
  }
  return false;
}

void stress_n7(StressContext& ctx) {
  const std::vector<Placement> placements = placement_grid(!ctx.full());
  // NUMERICS.md asks for 1e5 rays per category and quadric: spread over the placements.
  const size_t per_batch = ctx.pick<size_t>(2000, 100000) / placements.size();
  std::array<ShapeTally, kShapes> shapes;
  AxisTally axis;

  for (size_t pi = 0; pi < placements.size(); ++pi) {
    const Scene scene = quadric_scene(placements[pi]);
    const Geometry& g = scene.geometry;
    for (uint32_t s = 0; s < kShapes; ++s) {
      const Quadric& q = g.quadrics[s];
      Frame f;
      f.l2w = glm::inverse(q.world_to_local);
      f.lin = DMat3(f.l2w);
      f.scale = glm::length(f.lin[1]);
      for (int c = 0; c < kCategories; ++c) {
        RayMaker maker(q, f, 7000 + 1000 * pi + 10 * s + c);
        if (!maker.applies(static_cast<Category>(c))) {
          if (pi == 0) shapes[s].not_applicable += std::string(" ") + kCategoryName[c];
          continue;
        }
        std::vector<Ray> rays(per_batch);
        for (Ray& r : rays) r = maker.make(static_cast<Category>(c));
        shapes[s].add(evaluate_all(g, s, rays),
                      std::string(kCategoryName[c]) + " " + placements[pi].label());
      }
      if (s == kParaboloid) {
        RayMaker maker(q, f, 7000 + 1000 * pi + 99);
        std::vector<Ray> rays(per_batch);
        for (Ray& r : rays) r = maker.paraboloid_axis();
        axis.add(evaluate_all(g, s, rays), placements[pi].label());
      }
    }
  }

  const char* const variants[] = {"robust", "textbook"};
  for (int k = 0; k < 2; ++k) {
    const bool req = k == 0;
    for (int s = 0; s < kShapes; ++s) {
      const ShapeTally& st = shapes[s];
      const std::string rays = whole(st.rays) + " rays";
      ctx.report("N7", variants[k], kShapeName[s], "NaN/Inf in t, n, p or uv", st.nan[k].count, 0,
                 req, join(rays, st.nan[k].detail()));
      ctx.report("N7", variants[k], kShapeName[s], "hit/miss != reference (not AMBIGUOUS)",
                 st.wrong[k].count, 0, req, join(rays, st.wrong[k].detail()));
      ctx.report("N7", variants[k], kShapeName[s], "sure hits > 8 ulp from t_ref",
                 st.inaccurate[k].count, 0, req,
                 join(whole(st.checked[k]) + " checked", st.inaccurate[k].detail()));
    }
    ctx.report("N7", variants[k], "paraboloid", "a=0 axis rays missed or > 4 ulp",
               axis.failed[k].count, 0, req,
               join(whole(axis.sure) + " sure hits of " + whole(axis.rays) + " rays",
                    axis.failed[k].detail()));
    int cases = 0;
    const int bad = degenerate_solver_failures(k == 1, cases);
    ctx.report("N7", variants[k], "solver", "non-finite roots for a, b ~ 0", bad, 0, req,
               std::to_string(cases) + " (a, b, c) with a, b in {0, subnormal, tiny}");
  }
  // The band belongs to the reference, not to a variant: one row per quadric.
  for (int s = 0; s < kShapes; ++s) {
    const ShapeTally& st = shapes[s];
    std::string d = whole(st.ambiguous.count) + " of " + whole(st.rays) +
                    " rays; in-band disagreements robust " + whole(st.in_band[0]) + ", textbook " +
                    whole(st.in_band[1]) + "; most in " + st.ambiguous.where;
    if (!st.not_applicable.empty()) d += "; n/a:" + st.not_applicable;
    ctx.report("N7", "reference", kShapeName[s], "AMBIGUOUS share (%)",
               100.0 * st.ambiguous.count / std::max(1.0, st.rays), 100, false, d);
  }
}

}  // namespace whitted
