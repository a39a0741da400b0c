#include "image/plot.h"

#include "core/error.h"
#include "core/output_file.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace whitted {

namespace {

constexpr int kWidth = 1000, kHeight = 700;
constexpr int kLeft = 90, kRight = 30, kTop = 50, kBottom = 70;

std::string find_font() {
  for (const char* p :
       {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf",
        "/usr/share/fonts/dejavu/DejaVuSans.ttf"})
    if (std::filesystem::exists(p)) return p;
  return {};
}

struct Axis {
  double lo, hi;  ///< decades (log10), lo < hi
  /// Decades spanning every value of `v` (non-empty, all > 0).
  static Axis of(const std::vector<double>& v) {
    double lo = v.front(), hi = v.front();
    for (double x : v) lo = std::min(lo, x), hi = std::max(hi, x);
    lo = std::floor(std::log10(lo));
    hi = std::ceil(std::log10(hi));
    if (hi <= lo) hi = lo + 1;
    return {lo, hi};
  }
  double at(double value, double from, double to) const {
    return from + (std::log10(value) - lo) / (hi - lo) * (to - from);
  }
};

}  // namespace

bool write_pareto_plot(const std::string& path, const std::vector<PlotPoint>& all,
                       const PlotText& text) {
  std::vector<PlotPoint> points;
  for (const PlotPoint& p : all)
    if (p.x > 0 && p.y > 0 && std::isfinite(p.x) && std::isfinite(p.y)) points.push_back(p);
  OIIO::ImageBuf img(OIIO::ImageSpec(kWidth, kHeight, 3, OIIO::TypeDesc::UINT8));
  const float white[3] = {1, 1, 1}, grid[3] = {0.88f, 0.88f, 0.88f}, black[3] = {0, 0, 0};
  const float grey[3] = {0.55f, 0.55f, 0.55f}, blue[3] = {0.1f, 0.35f, 0.8f};
  const float red[3] = {0.85f, 0.15f, 0.1f};
  OIIO::ImageBufAlgo::fill(img, white);
  const std::string font = find_font();
  auto write_text = [&](int x, int y, const std::string& s, int size, const float* colour,
                        OIIO::ImageBufAlgo::TextAlignX ax = OIIO::ImageBufAlgo::TextAlignX::Left) {
    if (!font.empty()) OIIO::ImageBufAlgo::render_text(img, x, y, s, size, font, {colour, 3}, ax);
  };
  const int x0 = kLeft, x1 = kWidth - kRight, y0 = kHeight - kBottom, y1 = kTop;
  if (!points.empty()) {
    std::vector<double> xs, ys;
    for (const PlotPoint& p : points) xs.push_back(p.x), ys.push_back(p.y);
    const Axis ax = Axis::of(xs), ay = Axis::of(ys);
    // Decade grid lines and labels.
    for (double d = ax.lo; d <= ax.hi + 1e-9; d += 1) {
      const int x = int(std::lround(ax.at(std::pow(10.0, d), x0, x1)));
      OIIO::ImageBufAlgo::render_line(img, x, y0, x, y1, {grid, 3});
      char buf[16];
      std::snprintf(buf, sizeof buf, "1e%d", int(d));
      write_text(x, y0 + 22, buf, 16, black, OIIO::ImageBufAlgo::TextAlignX::Center);
    }
    for (double d = ay.lo; d <= ay.hi + 1e-9; d += 1) {
      const int y = int(std::lround(ay.at(std::pow(10.0, d), y0, y1)));
      OIIO::ImageBufAlgo::render_line(img, x0, y, x1, y, {grid, 3});
      char buf[16];
      std::snprintf(buf, sizeof buf, "1e%d", int(d));
      write_text(x0 - 8, y + 5, buf, 16, black, OIIO::ImageBufAlgo::TextAlignX::Right);
    }
    auto px = [&](const PlotPoint& p) {
      return std::pair(int(std::lround(ax.at(p.x, x0, x1))), int(std::lround(ay.at(p.y, y0, y1))));
    };
    // The frontier as a staircase: each setting is best until the next, faster one.
    std::vector<PlotPoint> front;
    for (const PlotPoint& p : points)
      if (p.frontier) front.push_back(p);
    std::sort(front.begin(), front.end(),
              [](const PlotPoint& a, const PlotPoint& b) { return a.x < b.x; });
    for (size_t i = 1; i < front.size(); ++i) {
      const auto [ax0, ay0] = px(front[i - 1]);
      const auto [ax1, ay1] = px(front[i]);
      OIIO::ImageBufAlgo::render_line(img, ax0, ay0, ax1, ay0, {blue, 3});
      OIIO::ImageBufAlgo::render_line(img, ax1, ay0, ax1, ay1, {blue, 3});
    }
    for (const PlotPoint& p : points) {
      const auto [x, y] = px(p);
      if (p.excluded) {
        OIIO::ImageBufAlgo::render_line(img, x - 4, y - 4, x + 4, y + 4, {red, 3});
        OIIO::ImageBufAlgo::render_line(img, x - 4, y + 4, x + 4, y - 4, {red, 3});
      } else if (p.frontier) {
        OIIO::ImageBufAlgo::render_box(img, x - 4, y - 4, x + 4, y + 4, {blue, 3}, true);
      } else {
        OIIO::ImageBufAlgo::render_box(img, x - 3, y - 3, x + 3, y + 3, {grey, 3}, true);
      }
    }
    // Labels alternate above and below the staircase so neighbours do not collide.
    for (size_t i = 0; i < front.size(); ++i) {
      const auto [x, y] = px(front[i]);
      write_text(x + 7, y + (i % 2 ? 16 : -7), front[i].label, 13, blue);
    }
  }
  OIIO::ImageBufAlgo::render_box(img, x0, y1, x1, y0, {black, 3});
  write_text(kWidth / 2, kHeight - 20, text.x_label, 18, black,
             OIIO::ImageBufAlgo::TextAlignX::Center);
  write_text(kLeft, kTop - 18, text.y_label + "   -   " + text.title, 18, black);

  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  OIIO::ImageSpec spec = img.spec();
  void* proxy = &memory;
  spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  auto out = OIIO::ImageOutput::create("png");
  if (!out || !out->open(path, spec) || !img.write(out.get()) || !out->close())
    throw OutputError(path + ": cannot write the plot (" +
                      (out ? out->geterror() : OIIO::geterror()) + ")");
  write_output_file(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), false);
  return !font.empty();
}

}  // namespace whitted
