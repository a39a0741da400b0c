// The glTF sample models users bring (../shared/scenes/gltf-samples), rendered
// with the defaults at 480 x 360: each loads, lit so that covered pixels are
// neither black nor clipped in the PNG, and the textured ones keep their colour.

#include "image/image_io.h"
#include "image/tonemap.h"
#include "render/renderer.h"
#include "scene/io/load.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

namespace whitted {
namespace {

namespace fs = std::filesystem;

/// HSV saturation of an sRGB-encoded value.
double saturation(double r, double g, double b) {
  const double hi = std::max({r, g, b}), lo = std::min({r, g, b});
  return hi > 0 ? (hi - lo) / hi : 0.0;
}

/// Mean saturation of an image file's pixels (as stored: sRGB-encoded).
double image_saturation(const std::string& path) {
  const ImageData img = read_image(path);
  if (img.channels < 3) return 0.0;
  double sum = 0;
  const size_t n = static_cast<size_t>(img.width) * img.height;
  for (size_t i = 0; i < n; ++i) {
    const float* p = &img.pixels[i * static_cast<size_t>(img.channels)];
    sum += saturation(p[0], p[1], p[2]);
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

std::vector<fs::path> shared_models() {
  std::vector<fs::path> out;
  const fs::path root = fs::path(WHITTED_SHARED_DIR) / "scenes" / "gltf-samples";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& dir : fs::directory_iterator(root)) {
    const fs::path g = dir.path() / "glTF";
    if (!fs::is_directory(g, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& f : fs::directory_iterator(g))
      if (f.path().extension() == ".gltf" || f.path().extension() == ".glb")
        files.push_back(f.path());
    std::sort(files.begin(), files.end());
    if (!files.empty()) out.push_back(files.front());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(RealScenes, SharedGltfModelsAreLitAndKeepTheirTextures) {
  const std::vector<fs::path> models = shared_models();
  if (models.empty()) GTEST_SKIP() << "../shared/scenes/gltf-samples not present";
  EXPECT_GE(models.size(), 24u);
  int textured = 0;
  for (const fs::path& path : models) {
    SCOPED_TRACE(path.string());
    Scene scene = load_scene(path.string());
    scene.image = {480, 360};
    RenderOptions options;
    options.threads = 0;
    const RenderResult r = render(scene, options);
    const Tonemap op = parse_tonemap(scene.settings.tonemap).value_or(Tonemap::kClamp);
    size_t covered = 0, dark = 0, clipped = 0;
    double sat = 0;
    const size_t n = static_cast<size_t>(480) * 360;
    for (size_t i = 0; i < n; ++i) {
      if (!r.covered[i]) continue;
      ++covered;
      const Color c = tonemap(r.film.at(static_cast<int>(i % 480), static_cast<int>(i / 480)), op);
      double v[3];
      for (int k = 0; k < 3; ++k) v[k] = std::lround(linear_to_srgb(c[k]) * 255.f) / 255.0;
      if (std::max({v[0], v[1], v[2]}) < 2.0 / 255.0) ++dark;
      if (std::min({v[0], v[1], v[2]}) >= 1.0) ++clipped;
      sat += saturation(v[0], v[1], v[2]);
    }
    ASSERT_GT(covered, 0u);
    const double dark_share = double(dark) / double(covered);
    const double clip_share = double(clipped) / double(covered);
    sat /= double(covered);
    // The textures' own saturation: the mean over the base colour images it uses.
    std::set<std::string> images;
    for (const Material& m : scene.materials)
      if (m.diffuse_texture >= 0) {
        const Texture& t = scene.textures[static_cast<size_t>(m.diffuse_texture)];
        if (t.kind == TextureKind::kImage && !t.embedded) images.insert(t.file);
      }
    double tex_sat = 0;
    for (const std::string& f : images) tex_sat += image_saturation(f);
    if (!images.empty()) {
      tex_sat /= double(images.size());
      ++textured;
    }
    std::printf("%-28s covered %6zu  dark %5.1f %%  clipped %5.1f %%  saturation %.3f%s\n",
                path.stem().string().c_str(), covered, 100 * dark_share, 100 * clip_share, sat,
                images.empty() ? "" : (" (textures " + std::to_string(tex_sat) + ")").c_str());
    EXPECT_LE(dark_share, 0.10);
    EXPECT_LE(clip_share, 0.05);
    if (!images.empty()) {
      EXPECT_GE(sat, 0.5 * tex_sat);
    }
  }
  EXPECT_GE(textured, 15);
}

}  // namespace
}  // namespace whitted
