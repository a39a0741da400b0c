#include "image/compare.h"

#include "image/heatmap.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace whitted {

namespace {

OIIO::ImageBuf to_buffer(const ImageData& img) {
  OIIO::ImageSpec spec(img.width, img.height, img.channels, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buf(spec);
  buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, img.pixels.data());
  return buf;
}

bool is_srgb_encoded(const ImageData& img) {
  const auto it = img.attributes.find("oiio:ColorSpace");
  if (it == img.attributes.end()) return false;
  std::string cs = it->second;
  std::transform(cs.begin(), cs.end(), cs.begin(), [](unsigned char c) { return std::tolower(c); });
  return cs == "srgb";
}

/// Shortest text that reads back as the same float (idiff prints pixel values so).
std::string shortest(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string g6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string g3(double v) {  // idiff's percentages
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

const char* status_word(DiffStatus s) {
  switch (s) {
    case DiffStatus::kPass:
      return "PASS";
    case DiffStatus::kWarn:
      return "WARNING";
    case DiffStatus::kFail:
      return "FAILURE";
    case DiffStatus::kSizeMismatch:
      return "SIZE MISMATCH";
    case DiffStatus::kFileError:
      return "FILE ERROR";
  }
  return "?";
}

std::vector<float> linear_rgb(const ImageData& img) {
  const size_t n = static_cast<size_t>(img.width) * static_cast<size_t>(img.height);
  std::vector<float> rgb(3 * n, 0.f);
  if (img.channels <= 0) return rgb;
  const bool encoded = is_srgb_encoded(img);
  const size_t nc = static_cast<size_t>(img.channels);
  for (size_t i = 0; i < n; ++i)
    for (size_t c = 0; c < 3; ++c) {
      const float v = img.pixels[i * nc + std::min(c, nc - 1)];
      rgb[3 * i + c] = encoded ? srgb_to_linear(v) : v;
    }
  return rgb;
}

DiffStatus decide(const DiffReport& r, const DiffThresholds& t) {
  // OpenImageIO 2.4's order: up to allowfailures failing pixels pass outright
  // (so warnings alone never turn a run without failures into a WARNING).
  // Ours, not idiff's (2.4 passes an all-NaN image against anything): a NaN
  // value in either image is a failure whatever the thresholds.
  if (r.nan_a > 0 || r.nan_b > 0) return DiffStatus::kFail;
  if (r.nfail <= t.allow_failures) return DiffStatus::kPass;
  const double pixels = double(r.pixels);
  if (double(r.nfail) > t.fail_percent / 100.0 * pixels || r.max_error > t.hard_fail)
    return DiffStatus::kFail;
  if (double(r.nwarn) > t.warn_percent / 100.0 * pixels || r.max_error > t.hard_warn)
    return DiffStatus::kWarn;
  return DiffStatus::kPass;
}

DiffReport diff_images(const ImageData& a, const ImageData& b, const DiffThresholds& t) {
  DiffReport r;
  r.width = a.width;
  r.height = a.height;
  r.channels = a.channels;
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
    r.status = DiffStatus::kSizeMismatch;
    r.message = "images differ in size: " + std::to_string(a.width) + " x " +
                std::to_string(a.height) + " x " + std::to_string(a.channels) + " versus " +
                std::to_string(b.width) + " x " + std::to_string(b.height) + " x " +
                std::to_string(b.channels);
    return r;
  }
  const OIIO::ImageBuf ba = to_buffer(a), bb = to_buffer(b);
  const OIIO::ImageBufAlgo::CompareResults cr = OIIO::ImageBufAlgo::compare(
      ba, bb, static_cast<float>(t.fail), static_cast<float>(t.warn),
      static_cast<float>(t.fail_relative), static_cast<float>(t.warn_relative));
  r.mean_error = cr.meanerror;
  r.rms_error = cr.rms_error;
  r.psnr = cr.PSNR;
  r.max_error = cr.maxerror;
  r.max_x = cr.maxx;
  r.max_y = cr.maxy;
  r.max_c = cr.maxc;
  r.nwarn = static_cast<uint64_t>(cr.nwarn);
  r.nfail = static_cast<uint64_t>(cr.nfail);
  r.pixels = static_cast<uint64_t>(a.width) * static_cast<uint64_t>(a.height);
  const size_t nc = static_cast<size_t>(a.channels);
  if (r.max_error > 0.0) {
    const size_t at = (static_cast<size_t>(r.max_y) * a.width + r.max_x) * nc;
    r.a_at_max.assign(a.pixels.begin() + at, a.pixels.begin() + at + nc);
    r.b_at_max.assign(b.pixels.begin() + at, b.pixels.begin() + at + nc);
  }
  for (float v : a.pixels) r.nan_a += std::isnan(v);
  for (float v : b.pixels) r.nan_b += std::isnan(v);
  r.nfail_by_channel.assign(nc, 0);
  for (size_t i = 0; i < r.pixels; ++i)
    for (size_t c = 0; c < nc; ++c)
      r.nfail_by_channel[c] += std::abs(a.pixels[i * nc + c] - b.pixels[i * nc + c]) > t.fail;

  if (r.pixels > 0) {
    const std::vector<float> la = linear_rgb(a), lb = linear_rgb(b);
    double sum = 0.0;
    for (size_t i = 0; i < la.size(); ++i) {
      const double ref = la[i], d = double(lb[i]) - ref;
      sum += d * d / ((ref + 0.01) * (ref + 0.01));
    }
    r.rel_mse = sum / double(la.size());
    r.flip = ldr_flip(la, lb, a.width, a.height);
  }
  r.status = decide(r, t);
  return r;
}

std::string format_report(const DiffReport& r, const DiffThresholds& t,
                          const std::vector<std::string>& names) {
  if (r.status == DiffStatus::kSizeMismatch) return "  " + r.message + "\n" + "SIZE MISMATCH\n";
  std::string s;
  if (r.nan_a > 0 || r.nan_b > 0)
    s += "  NaN values: " + std::to_string(r.nan_a) + " in image1, " + std::to_string(r.nan_b) +
         " in image2 (any NaN fails)\n";
  if (r.max_error > 0.0) {
    s += "  Mean error = " + g6(r.mean_error) + "\n";
    s += "  RMS error = " + g6(r.rms_error) + "\n";
    s += "  Peak SNR = " + g6(r.psnr) + "\n";
    const std::string channel = r.max_c < static_cast<int>(names.size())
                                    ? names[static_cast<size_t>(r.max_c)]
                                    : std::to_string(r.max_c);
    s += "  Max error  = " + g6(r.max_error) + " @ (" + std::to_string(r.max_x) + ", " +
         std::to_string(r.max_y) + ", " + channel + ")  values are ";
    for (size_t c = 0; c < r.a_at_max.size(); ++c) s += (c ? ", " : "") + shortest(r.a_at_max[c]);
    s += " vs ";
    for (size_t c = 0; c < r.b_at_max.size(); ++c) s += (c ? ", " : "") + shortest(r.b_at_max[c]);
    s += "\n";
    const double pixels = r.pixels ? double(r.pixels) : 1.0;
    s += "  " + std::to_string(r.nwarn) + " pixels (" + g3(100.0 * double(r.nwarn) / pixels) +
         "%) over " + g6(t.warn) + "\n";
    s += "  " + std::to_string(r.nfail) + " pixels (" + g3(100.0 * double(r.nfail) / pixels) +
         "%) over " + g6(t.fail) + "\n";
    s += "  nfail by channel:";
    for (size_t c = 0; c < r.nfail_by_channel.size(); ++c)
      s += " " + (c < names.size() ? names[c] : std::to_string(c)) + " " +
           std::to_string(r.nfail_by_channel[c]);
    s += "\n";
    s += "  relMSE = " + g6(r.rel_mse) + "\n";
    s += "  FLIP mean = " + g6(r.flip.mean) + "  weighted median = " + g6(r.flip.weighted_median) +
         "  max = " + g6(r.flip.max) + "\n";
  }
  s += std::string(status_word(r.status)) + "\n";
  return s;
}

std::vector<float> difference_image(const ImageData& a, const ImageData& b, bool absolute,
                                    float scale) {
  std::vector<float> d(a.pixels.size());
  for (size_t i = 0; i < d.size(); ++i) {
    const float v = a.pixels[i] - b.pixels[i];
    d[i] = (absolute ? std::abs(v) : v) * scale;
  }
  return d;
}

}  // namespace whitted
