#include "image/heatmap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace whitted {

namespace {

using Stops = std::array<Color, 5>;
// Control points in sRGB, evenly spaced (a magma-like ramp and a blue-white-red one).
constexpr Stops kSequential{Color(0.0f, 0.0f, 0.02f), Color(0.32f, 0.07f, 0.47f),
                            Color(0.72f, 0.21f, 0.47f), Color(0.98f, 0.55f, 0.25f),
                            Color(0.99f, 0.99f, 0.75f)};
constexpr Stops kDiverging{Color(0.02f, 0.19f, 0.38f), Color(0.40f, 0.66f, 0.81f),
                           Color(0.97f, 0.97f, 0.97f), Color(0.84f, 0.38f, 0.30f),
                           Color(0.40f, 0.0f, 0.05f)};

Color lookup(const Stops& stops, float x) {
  x = std::clamp(x, 0.f, 1.f) * (stops.size() - 1);
  const size_t i = std::min(static_cast<size_t>(x), stops.size() - 2);
  const float f = x - static_cast<float>(i);
  return stops[i] * (1.f - f) + stops[i + 1] * f;
}

// A 3x5 bitmap font for the scale-bar labels: digits, '.', '-', 'e', '+'.
constexpr const char* kGlyphChars = "0123456789.-e+";
constexpr std::array<uint16_t, 14> kGlyphs{
    0b111101101101111, 0b010110010010111, 0b111001111100111, 0b111001111001111, 0b101101111001001,
    0b111100111001111, 0b111100111101111, 0b111001001001001, 0b111101111101111, 0b111101111001111,
    0b000000000000010, 0b000000111000000, 0b000111101110011, 0b000010111010000};

void draw_text(Film& film, int x0, int y0, int scale, const std::string& text, Color ink) {
  for (char ch : text) {
    const char* at = std::strchr(kGlyphChars, ch);
    if (at && *at) {
      const uint16_t g = kGlyphs[static_cast<size_t>(at - kGlyphChars)];
      for (int row = 0; row < 5; ++row)
        for (int col = 0; col < 3; ++col)
          if (g & (1u << (14 - (row * 3 + col))))
            for (int dy = 0; dy < scale; ++dy)
              for (int dx = 0; dx < scale; ++dx) {
                const int x = x0 + col * scale + dx, y = y0 + row * scale + dy;
                if (x >= 0 && x < film.width && y >= 0 && y < film.height) film.set(x, y, ink);
              }
    }
    x0 += 4 * scale;
  }
}

std::string label(float v) {
  char buf[32];
  if (std::fabs(v) >= 1e5f)
    std::snprintf(buf, sizeof buf, "%.2e", v);
  else if (std::fabs(v) >= 100.f || v == std::round(v))
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

Film make(const std::vector<float>& values, int w, int h, const Stops& stops, float lo, float hi) {
  Film film(w, h);
  const float span = hi > lo ? hi - lo : 1.f;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Color c = lookup(stops, (values[static_cast<size_t>(y) * w + x] - lo) / span);
      film.set(x, y, Color(srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b)));
    }
  // Scale bar: the bottom strip runs through the colour map, labels at both ends.
  const int scale = std::max(1, h / 160);
  const int bar_h = std::max(4, h / 24), bar_y = h - bar_h - 7 * scale;
  if (bar_y < 0 || w < 32) return film;
  for (int y = bar_y - 7 * scale - 2; y < h; ++y)
    for (int x = 0; x < w; ++x) film.set(x, y, Color(0.f));
  for (int y = bar_y; y < bar_y + bar_h; ++y)
    for (int x = 2; x < w - 2; ++x) {
      Color c = lookup(stops, static_cast<float>(x - 2) / static_cast<float>(w - 5));
      film.set(x, y, Color(srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b)));
    }
  const std::string left = label(lo), right = label(hi);
  draw_text(film, 2, bar_y - 6 * scale - 1, scale, left, Color(1.f));
  draw_text(film, w - 2 - static_cast<int>(right.size()) * 4 * scale, bar_y - 6 * scale - 1, scale,
            right, Color(1.f));
  return film;
}

}  // namespace

float srgb_to_linear(float v) {
  v = std::clamp(v, 0.f, 1.f);
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

Film cost_heatmap(const std::vector<float>& values, int width, int height) {
  float hi = 0.f;
  for (float v : values) hi = std::max(hi, v);
  return make(values, width, height, kSequential, 0.f, hi);
}

Film error_heatmap(const std::vector<float>& values, int width, int height) {
  return make(values, width, height, kSequential, 0.f, 1.f);
}

Film difference_heatmap(const std::vector<float>& values, int width, int height) {
  float m = 0.f;
  for (float v : values) m = std::max(m, std::fabs(v));
  if (m == 0.f) m = 1.f;
  return make(values, width, height, kDiverging, -m, m);
}

}  // namespace whitted
