#include "image/tonemap.h"

#include <algorithm>
#include <cmath>

namespace whitted {

namespace {

struct Named {
  Tonemap op;
  const char* name;
};
constexpr Named kNames[] = {{Tonemap::kClamp, "clamp"},
                            {Tonemap::kReinhard, "reinhard"},
                            {Tonemap::kAces, "aces"},
                            {Tonemap::kAgx, "agx"},
                            {Tonemap::kPbrNeutral, "pbr-neutral"}};

float aces_narkowicz(float x) {
  const float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
  return (x * (a * x + b)) / (x * (c * x + d) + e);
}

// The reference implementation in the Khronos PBR Neutral specification.
Color pbr_neutral(Color c) {
  const float start_compression = 0.8f - 0.04f;
  const float desaturation = 0.15f;
  const float x = std::min({c.r, c.g, c.b});
  const float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
  c -= offset;
  const float peak = std::max({c.r, c.g, c.b});
  if (peak < start_compression) return c;
  const float d = 1.f - start_compression;
  const float new_peak = 1.f - d * d / (peak + d - start_compression);
  c *= new_peak / peak;
  const float g = 1.f - 1.f / (desaturation * (peak - new_peak) + 1.f);
  return glm::mix(c, Color(new_peak), g);
}

// AgX: inset into a wider primary space, log2 encoding over [-12.47, 4.03] EV,
// the base contrast curve (a sixth-order polynomial fit), outset back. The
// curve's output is display-encoded (~2.2 gamma); it is returned linear.
Color agx(Color c) {
  const glm::mat3 inset(0.842479062253094f, 0.0423282422610123f, 0.0423756549057051f,
                        0.0784335999999992f, 0.878468636469772f, 0.0784336f, 0.0792237451477643f,
                        0.0791661274605434f, 0.879142973793104f);
  const glm::mat3 outset(1.19687900512017f, -0.0528968517574562f, -0.0529716355144438f,
                         -0.0980208811401368f, 1.15190312990417f, -0.0980434501171241f,
                         -0.0990297440797205f, -0.0989611768448433f, 1.15107367264116f);
  const float min_ev = -12.47393f, max_ev = 4.026069f;
  Color v = inset * glm::max(c, Color(1e-10f));
  Color out;
  for (int i = 0; i < 3; ++i) {
    const float x = (std::clamp(std::log2(v[i]), min_ev, max_ev) - min_ev) / (max_ev - min_ev);
    const float x2 = x * x, x4 = x2 * x2;
    out[i] = 15.5f * x4 * x2 - 40.14f * x4 * x + 31.96f * x4 - 6.868f * x2 * x + 0.4298f * x2 +
             0.1191f * x - 0.00232f;
  }
  out = outset * out;
  for (int i = 0; i < 3; ++i) out[i] = std::pow(std::clamp(out[i], 0.f, 1.f), 2.2f);
  return out;
}

}  // namespace

std::optional<Tonemap> parse_tonemap(const std::string& name) {
  for (const Named& n : kNames)
    if (name == n.name) return n.op;
  return std::nullopt;
}

const char* tonemap_name(Tonemap t) {
  for (const Named& n : kNames)
    if (t == n.op) return n.name;
  return "clamp";
}

std::string tonemap_names() {
  std::string s;
  for (const Named& n : kNames) s += (s.empty() ? "" : ", ") + std::string(n.name);
  return s;
}

Color tonemap(Color c, Tonemap op) {
  c = glm::max(c, Color(0.f));
  switch (op) {
    case Tonemap::kClamp:
      break;
    case Tonemap::kReinhard:
      c = c / (Color(1.f) + c);
      break;
    case Tonemap::kAces:
      c = Color(aces_narkowicz(c.r), aces_narkowicz(c.g), aces_narkowicz(c.b));
      break;
    case Tonemap::kAgx:
      c = agx(c);
      break;
    case Tonemap::kPbrNeutral:
      c = pbr_neutral(c);
      break;
  }
  return glm::clamp(c, Color(0.f), Color(1.f));
}

}  // namespace whitted
