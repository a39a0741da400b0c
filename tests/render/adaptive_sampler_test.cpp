// Adaptive supersampling (POV-Ray method 2): the lattice logic on synthetic
// pixels, then whole renders (determinism, sample counts, error).

#include "render/adaptive_sampler.h"
#include "render/renderer.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace whitted {
namespace {

/// A pixel whose value at (u, v) in [0,1]^2 is f(u, v) (grey); counts the
/// traces per lattice point.
template <class F>
struct SyntheticPixel {
  F f;
  int depth;
  std::map<std::pair<int, int>, int> traces;
  int side() const { return (1 << depth) + 1; }
  Color value(int i, int j) const {
    const float s = 1.f / float(side() - 1);
    return Color(f(float(i) * s, float(j) * s));
  }
  Color resolve(AdaptivePixel& lattice, float threshold) {
    const int last = side() - 1;
    return lattice.resolve(value(0, 0), value(last, 0), value(0, last), value(last, last),
                           threshold, [&](int i, int j) {
                             ++traces[{i, j}];
                             return value(i, j);
                           });
  }
};

template <class F>
SyntheticPixel<F> pixel(F f, int depth) {
  return {f, depth, {}};
}

TEST(AdaptivePixel, AFlatPixelTracesNothingBeyondItsCorners) {
  AdaptivePixel lattice(3);
  auto p = pixel([](float, float) { return 0.25f; }, 3);
  EXPECT_EQ(p.resolve(lattice, 0.01f), Color(0.25f));
  EXPECT_EQ(lattice.traced(), 0);
  EXPECT_TRUE(p.traces.empty());
}

TEST(AdaptivePixel, ThresholdZeroFillsTheLatticeOnceAndAveragesALinearRampExactly) {
  for (int depth = 0; depth <= kMaxAaDepth; ++depth) {
    AdaptivePixel lattice(depth);
    ASSERT_EQ(lattice.side(), (1 << depth) + 1);
    auto p = pixel([](float u, float v) { return 0.125f + 0.5f * u + 0.25f * v; }, depth);
    const Color c = p.resolve(lattice, 0.f);
    const int n = lattice.side();
    EXPECT_EQ(lattice.traced(), n * n - 4) << "depth " << depth;
    EXPECT_EQ(int(p.traces.size()), n * n - 4);
    for (const auto& [point, count] : p.traces) EXPECT_EQ(count, 1) << "traced twice";
    // Any subdivision of a linear function averages to its centre value.
    EXPECT_NEAR(c.r, 0.125f + 0.25f + 0.125f, 1e-6f) << "depth " << depth;
  }
}

TEST(AdaptivePixel, AnEdgeIsRefinedOnlyWhereItRunsAndConvergesToItsCoverage) {
  // A vertical edge at u = 0.3: white left of it, black right.
  auto edge = [](float u, float) { return u < 0.3f ? 1.f : 0.f; };
  AdaptivePixel flat(0);
  auto p0 = pixel(edge, 0);
  EXPECT_EQ(p0.resolve(flat, 0.3f), Color(0.5f)) << "depth 0: the corner mean";
  for (int depth = 1; depth <= kMaxAaDepth; ++depth) {
    AdaptivePixel lattice(depth);
    auto p = pixel(edge, depth);
    const float c = p.resolve(lattice, 0.3f).r;
    const int n = lattice.side();
    for (const auto& [point, count] : p.traces) EXPECT_EQ(count, 1);
    // Only the column of squares the edge crosses is split at each level:
    // samples grow with the side, not its square.
    EXPECT_LE(lattice.traced(), 6 * (n - 1) + 5) << "depth " << depth;
    if (depth >= 3) {
      EXPECT_LT(lattice.traced(), n * n - 4) << "depth " << depth;
    }
    // The leaf squares the edge crosses are 1/(n-1) wide: coverage within half that.
    EXPECT_LE(std::abs(double(c) - 0.3), 0.5 / double(n - 1) + 1e-6) << "depth " << depth;
  }
}

TEST(AdaptivePixel, DifferencesAreJudgedOnDisplayableValues) {
  EXPECT_FLOAT_EQ(sample_difference(Color(5.f), Color(1.f)), 0.f);
  EXPECT_FLOAT_EQ(sample_difference(Color(0.f), Color(1.f, 0.5f, 0.f)), 1.5f);
  EXPECT_FLOAT_EQ(sample_difference(Color(-1.f), Color(0.f)), 0.f);
}

constexpr const char* kSpheres = R"({"camera": {"type": "perspective", "eye": [0,0,6],
    "look_at": [0,0,0], "fov_y_deg": 40}, "image": {"width": 48, "height": 36},
    "materials": {"red": {"diffuse": [0.8,0.1,0.1]}, "mirror": {"diffuse": [0.1,0.1,0.1],
    "reflective": 0.8}},
    "lights": [{"type": "point", "position": [3,4,5]}],
    "objects": [{"type": "sphere", "center": [-0.8,0,0], "radius": 1, "material": "red"},
                {"type": "sphere", "center": [1.2,0.3,-1], "radius": 0.9, "material": "mirror"}]})";

RenderResult render_with(const Scene& s, RenderOptions::Aa aa, int depth, int threads,
                         int spp = 1) {
  Scene scene = s;
  scene.settings.spp = spp;
  RenderOptions o;
  o.aa = aa;
  o.adaptive.depth = depth;
  o.adaptive.threshold = 0.1f;
  o.threads = threads;
  return render(scene, o);
}

uint64_t camera_rays(const RenderResult& r) {
  return r.counters.of(RayKind::kCamera);
}

double rmse(const Film& a, const Film& b) {
  double sum = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += std::pow(double(a.rgb[i]) - b.rgb[i], 2);
  return std::sqrt(sum / double(a.rgb.size()));
}

TEST(AdaptiveRender, SameBytesForAnyThreadCountAndSamplesOnlyAtEdges) {
  const Scene s = test::load_scene_text(kSpheres);
  const RenderResult one = render_with(s, RenderOptions::Aa::kAdaptive, 3, 1);
  const RenderResult two = render_with(s, RenderOptions::Aa::kAdaptive, 3, 2);
  EXPECT_EQ(one.film.rgb, two.film.rgb);
  EXPECT_EQ(one.counters.total(), two.counters.total());
  const uint64_t corners = 49u * 37u, pixels = 48u * 36u;
  EXPECT_GT(camera_rays(one), corners) << "the spheres' edges are refined";
  EXPECT_LT(camera_rays(one), corners + pixels * 10) << "the flat background is not";
}

TEST(AdaptiveRender, BackgroundOnlyCostsTheCornerRays) {
  Scene s = test::load_scene_text(R"({"camera": {"type": "perspective", "eye": [0,0,6],
      "look_at": [0,0,0], "fov_y_deg": 40}, "image": {"width": 20, "height": 10},
      "materials": {}, "lights": [{"type": "point", "position": [3,4,5]}],
      "objects": [{"type": "sphere", "center": [0,50,0], "radius": 1}]})");
  const RenderResult r = render_with(s, RenderOptions::Aa::kAdaptive, kMaxAaDepth, 2);
  EXPECT_EQ(camera_rays(r), 21u * 11u);
}

TEST(AdaptiveRender, DeeperIsCloserToTheReferenceThanOneRayPerPixel) {
  const Scene s = test::load_scene_text(kSpheres);
  const RenderResult reference = render_with(s, RenderOptions::Aa::kUniform, 0, 0, 256);
  const double none = rmse(render_with(s, RenderOptions::Aa::kUniform, 0, 0).film, reference.film);
  const double adaptive0 =
      rmse(render_with(s, RenderOptions::Aa::kAdaptive, 0, 0).film, reference.film);
  const double adaptive3 =
      rmse(render_with(s, RenderOptions::Aa::kAdaptive, 3, 0).film, reference.film);
  EXPECT_LT(adaptive3, 0.5 * none) << "none " << none << ", adaptive depth 3 " << adaptive3;
  EXPECT_LT(adaptive3, adaptive0);
}

TEST(AdaptiveRender, CommandLineChecksItsOptions) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", kSpheres);
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"render", scene, "-o", dir.file("x.png"), "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return test::run_whitted(args);
  };
  EXPECT_EQ(run({"--aa", "adaptive", "--spp", "4"}).exit_code, 2);
  EXPECT_EQ(run({"--aa", "adaptive", "--aa-depth", "7"}).exit_code, 2);
  EXPECT_EQ(run({"--aa", "sometimes"}).exit_code, 2);
  EXPECT_EQ(run({"--reference", "--max-depth", "3"}).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
  const test::AppRun ok = run({"--aa", "adaptive", "--aa-threshold", "0.1", "--aa-depth", "2",
                               "--stats", dir.file("s.json.stats")});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("x.png")));
  std::ifstream in(dir.file("s.json.stats"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string stats = text.str();
  EXPECT_NE(stats.find("\"aa\": \"adaptive\""), std::string::npos) << stats;
}

TEST(ReferenceRender, UsesTheNumericsSettingsOfSection21) {
  test::TempDir dir;
  const std::string scene = dir.write("s.json", kSpheres);
  const test::AppRun r =
      test::run_whitted({"render", scene, "-o", dir.file("ref.exr"), "-q", "--reference", "--width",
                         "8", "--height", "6", "--stats", dir.file("ref.stats")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir.file("ref.stats"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string stats = text.str();
  EXPECT_NE(stats.find("\"spp\": 256"), std::string::npos) << stats;
  EXPECT_NE(stats.find("\"max_depth\": 32"), std::string::npos) << stats;
  EXPECT_NE(stats.find("\"camera\": 12288"), std::string::npos) << "8 x 6 x 256 camera rays";
}

}  // namespace
}  // namespace whitted
