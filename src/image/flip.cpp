#include "image/flip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace whitted {

namespace {

using Plane = std::vector<double>;   // width x height, row-major
using Kernel = std::vector<double>;  // 2r + 1 taps, centre at r

constexpr double kPi = std::numbers::pi;

// The paper's constants (section 4 and table 1).
constexpr double kQc = 0.7;    // colour difference exponent
constexpr double kPc = 0.4;    // remapping knee, as a share of the largest difference
constexpr double kPt = 0.95;   // remapped value at the knee
constexpr double kQf = 0.5;    // feature difference exponent
constexpr double kGw = 0.082;  // feature filter width, degrees

// Contrast sensitivity as a sum of two Gaussians in the spatial domain,
// a sqrt(pi / b) exp(-pi^2 x^2 / b), x in degrees, per opponent channel.
struct Csf {
  double a1, b1, a2, b2;
};
constexpr Csf kCsfAchromatic{1.0, 0.0047, 0.0, 1e-5};
constexpr Csf kCsfRedGreen{1.0, 0.0053, 0.0, 1e-5};
constexpr Csf kCsfBlueYellow{34.1, 0.04, 13.5, 0.025};

// Linear sRGB (D65) to CIE XYZ, and the white it maps (1, 1, 1) to.
constexpr double kRgbToXyz[3][3] = {
    {0.4123865632529917, 0.35759149092062537, 0.18045049120356368},
    {0.21263682167732384, 0.7151829818412507, 0.07218019648142305},
    {0.019330620152483987, 0.11919716364020845, 0.9503725870054354}};
constexpr double kXyzToRgb[3][3] = {
    {3.2409699419045226, -1.537383177570094, -0.4986107602930034},
    {-0.9692436362808796, 1.8759675015077202, 0.04155505740717559},
    {0.05563007969699366, -0.20397695888897652, 1.0569715142428786}};
constexpr std::array<double, 3> kWhite = {0.9504285453771807, 1.0, 1.0888996710575161};

using Vec = std::array<double, 3>;

Vec mul(const double m[3][3], const Vec& v) {
  return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
          m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
          m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

// YCxCz, the linearised L*a*b* of Flohr et al.: an opponent space in which the
// contrast sensitivity filters act on achromatic and two chromatic channels.
Vec xyz_to_ycxcz(const Vec& xyz) {
  const double x = xyz[0] / kWhite[0], y = xyz[1] / kWhite[1], z = xyz[2] / kWhite[2];
  return {116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)};
}

Vec ycxcz_to_xyz(const Vec& c) {
  const double y = (c[0] + 16.0) / 116.0;
  return {(c[1] / 500.0 + y) * kWhite[0], y * kWhite[1], (y - c[2] / 200.0) * kWhite[2]};
}

double lab_f(double t) {
  constexpr double d = 6.0 / 29.0;
  return t > d * d * d ? std::cbrt(t) : t / (3.0 * d * d) + 4.0 / 29.0;
}

// CIE L*a*b* with the Hunt effect (chroma fades with luminance): a, b scaled by L / 100.
Vec xyz_to_hunt_lab(const Vec& xyz) {
  const double fx = lab_f(xyz[0] / kWhite[0]), fy = lab_f(xyz[1] / kWhite[1]),
               fz = lab_f(xyz[2] / kWhite[2]);
  const double l = 116.0 * fy - 16.0;
  return {l, 0.01 * l * 500.0 * (fx - fy), 0.01 * l * 200.0 * (fy - fz)};
}

// HyAB: city-block in lightness, Euclidean in chroma (Abasi et al. 2020).
double hyab(const Vec& p, const Vec& q) {
  return std::abs(p[0] - q[0]) + std::hypot(p[1] - q[1], p[2] - q[2]);
}

Kernel normalised(Kernel k) {
  double s = 0.0;
  for (double v : k) s += v;
  for (double& v : k) v /= s;
  return k;
}

// Separable convolution with edge-repeating borders.
Plane convolve_x(const Plane& in, int w, int h, const Kernel& k) {
  const int r = static_cast<int>(k.size() / 2);
  Plane out(in.size());
  for (int y = 0; y < h; ++y) {
    const double* row = &in[static_cast<size_t>(y) * w];
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int i = -r; i <= r; ++i)
        s += k[static_cast<size_t>(i + r)] * row[std::clamp(x + i, 0, w - 1)];
      out[static_cast<size_t>(y) * w + x] = s;
    }
  }
  return out;
}

Plane convolve_y(const Plane& in, int w, int h, const Kernel& k) {
  const int r = static_cast<int>(k.size() / 2);
  Plane out(in.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int i = -r; i <= r; ++i)
        s += k[static_cast<size_t>(i + r)] *
             in[static_cast<size_t>(std::clamp(y + i, 0, h - 1)) * w + x];
      out[static_cast<size_t>(y) * w + x] = s;
    }
  return out;
}

Plane separable(const Plane& in, int w, int h, const Kernel& kx, const Kernel& ky) {
  return convolve_y(convolve_x(in, w, h, kx), w, h, ky);
}

// One Gaussian term of a CSF on the pixel grid: exp(-pi^2 (i / ppd)^2 / b).
Kernel csf_taps(double b, int radius, double ppd) {
  Kernel k(static_cast<size_t>(2 * radius + 1));
  for (int i = -radius; i <= radius; ++i) {
    const double x = i / ppd;
    k[static_cast<size_t>(i + radius)] = std::exp(-kPi * kPi * x * x / b);
  }
  return k;
}

// The CSF's 2D kernel sum_i a_i sqrt(pi / b_i) g_i(x) g_i(y), normalised to
// sum 1, applied as a weighted sum of separable Gaussian passes.
Plane csf_filter(const Plane& in, int w, int h, const Csf& c, int radius, double ppd) {
  const Kernel g1 = csf_taps(c.b1, radius, ppd);
  double s1 = 0.0;
  for (double v : g1) s1 += v;
  const double w1 = c.a1 * std::sqrt(kPi / c.b1) * s1 * s1;
  const Kernel n1 = normalised(g1);
  Plane out = separable(in, w, h, n1, n1);
  if (c.a2 == 0.0) return out;
  const Kernel g2 = csf_taps(c.b2, radius, ppd);
  double s2 = 0.0;
  for (double v : g2) s2 += v;
  const double w2 = c.a2 * std::sqrt(kPi / c.b2) * s2 * s2;
  const Kernel n2 = normalised(g2);
  const Plane second = separable(in, w, h, n2, n2);
  for (size_t i = 0; i < out.size(); ++i) out[i] = (w1 * out[i] + w2 * second[i]) / (w1 + w2);
  return out;
}

struct FeatureKernels {
  Kernel gauss, edge, point;
};

// Gaussian first and second derivatives of width sigma = w ppd / 2; the
// derivative kernels have positive weights summing to 1 and negative to -1.
FeatureKernels feature_kernels(double ppd) {
  const double sigma = 0.5 * kGw * ppd;
  const int r = static_cast<int>(std::ceil(3.0 * sigma));
  FeatureKernels f;
  const size_t n = static_cast<size_t>(2 * r + 1);
  f.gauss.resize(n);
  f.edge.resize(n);
  f.point.resize(n);
  for (int i = -r; i <= r; ++i) {
    const double x = i;
    const double g = std::exp(-x * x / (2.0 * sigma * sigma));
    f.gauss[static_cast<size_t>(i + r)] = g;
    f.edge[static_cast<size_t>(i + r)] = -x * g;
    f.point[static_cast<size_t>(i + r)] = (x * x / (sigma * sigma) - 1.0) * g;
  }
  f.gauss = normalised(f.gauss);
  for (Kernel* k : {&f.edge, &f.point}) {
    double pos = 0.0, neg = 0.0;
    for (double v : *k) (v > 0.0 ? pos : neg) += v;
    for (double& v : *k) v = v > 0.0 ? v / pos : v / -neg;
  }
  return f;
}

struct Features {
  Plane edge, point;  ///< gradient and second-derivative magnitudes
};

Features features(const Plane& luminance, int w, int h, const FeatureKernels& k) {
  const Plane ex = separable(luminance, w, h, k.edge, k.gauss);
  const Plane ey = separable(luminance, w, h, k.gauss, k.edge);
  const Plane px = separable(luminance, w, h, k.point, k.gauss);
  const Plane py = separable(luminance, w, h, k.gauss, k.point);
  Features f{Plane(luminance.size()), Plane(luminance.size())};
  for (size_t i = 0; i < luminance.size(); ++i) {
    f.edge[i] = std::hypot(ex[i], ey[i]);
    f.point[i] = std::hypot(px[i], py[i]);
  }
  return f;
}

struct Prepared {
  std::vector<Vec> lab;  ///< Hunt-adjusted L*a*b* of the CSF-filtered image
  Plane luminance;       ///< Y / Y_white of the unfiltered image, for features
};

Prepared prepare(const std::vector<float>& rgb, int w, int h, double ppd) {
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  Plane opp[3] = {Plane(n), Plane(n), Plane(n)};
  Prepared p;
  p.luminance.resize(n);
  for (size_t i = 0; i < n; ++i) {
    Vec c;
    for (int k = 0; k < 3; ++k) {
      const float v = rgb[3 * i + static_cast<size_t>(k)];
      c[static_cast<size_t>(k)] = std::isnan(v) ? 0.0 : std::clamp(double(v), 0.0, 1.0);
    }
    const Vec o = xyz_to_ycxcz(mul(kRgbToXyz, c));
    for (int k = 0; k < 3; ++k) opp[k][i] = o[static_cast<size_t>(k)];
    p.luminance[i] = (o[0] + 16.0) / 116.0;
  }
  const double b_max =
      std::max({kCsfAchromatic.b1, kCsfRedGreen.b1, kCsfBlueYellow.b1, kCsfBlueYellow.b2});
  const int radius = static_cast<int>(std::ceil(3.0 * std::sqrt(b_max / (2.0 * kPi * kPi)) * ppd));
  const Plane fy = csf_filter(opp[0], w, h, kCsfAchromatic, radius, ppd);
  const Plane fx = csf_filter(opp[1], w, h, kCsfRedGreen, radius, ppd);
  const Plane fz = csf_filter(opp[2], w, h, kCsfBlueYellow, radius, ppd);
  p.lab.resize(n);
  for (size_t i = 0; i < n; ++i) {
    Vec lin = mul(kXyzToRgb, ycxcz_to_xyz({fy[i], fx[i], fz[i]}));
    for (double& v : lin) v = std::clamp(v, 0.0, 1.0);  // back into the displayable gamut
    p.lab[i] = xyz_to_hunt_lab(mul(kRgbToXyz, lin));
  }
  return p;
}

}  // namespace

double flip_weighted_percentile(std::vector<float> values, double p) {
  std::sort(values.begin(), values.end());
  double total = 0.0;
  for (float v : values) total += v;
  if (total <= 0.0) return 0.0;
  double running = 0.0;
  for (float v : values) {
    running += v;
    if (running > p * total) return v;
  }
  return values.empty() ? 0.0 : values.back();
}

FlipResult ldr_flip(const std::vector<float>& reference, const std::vector<float>& test, int width,
                    int height, double ppd) {
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  if (width <= 0 || height <= 0 || reference.size() != 3 * n || test.size() != 3 * n)
    throw std::invalid_argument("ldr_flip: images of different or empty size");
  const Prepared ref = prepare(reference, width, height, ppd);
  const Prepared tst = prepare(test, width, height, ppd);
  const FeatureKernels kernels = feature_kernels(ppd);
  const Features fr = features(ref.luminance, width, height, kernels);
  const Features ft = features(tst.luminance, width, height, kernels);

  // The largest colour difference the pipeline can produce: green against blue.
  const Vec green = xyz_to_hunt_lab(mul(kRgbToXyz, {0.0, 1.0, 0.0}));
  const Vec blue = xyz_to_hunt_lab(mul(kRgbToXyz, {0.0, 0.0, 1.0}));
  const double c_max = std::pow(hyab(green, blue), kQc);
  const double knee = kPc * c_max;

  FlipResult r;
  r.width = width;
  r.height = height;
  r.error.resize(n);
  double sum = 0.0;
  r.min = 1.0;
  r.max = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double d = std::pow(hyab(ref.lab[i], tst.lab[i]), kQc);
    const double colour =
        d < knee ? kPt / knee * d : kPt + (d - knee) / (c_max - knee) * (1.0 - kPt);
    const double feature =
        std::pow(std::max(std::abs(fr.edge[i] - ft.edge[i]), std::abs(fr.point[i] - ft.point[i])) /
                     std::numbers::sqrt2,
                 kQf);
    const double e = std::pow(colour, 1.0 - feature);
    r.error[i] = static_cast<float>(e);
    sum += e;
    r.min = std::min(r.min, e);
    r.max = std::max(r.max, e);
  }
  r.mean = sum / double(n);
  r.weighted_median = flip_weighted_percentile(r.error, 0.5);
  r.weighted_q1 = flip_weighted_percentile(r.error, 0.25);
  r.weighted_q3 = flip_weighted_percentile(r.error, 0.75);
  return r;
}

}  // namespace whitted
