#include "image/image_io.h"

#include "core/error.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace whitted {
namespace {

Film gradient(int w, int h) {
  Film f(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f.set(x, y, Color(x / float(w), y / float(h), 2.5f));
  return f;
}

TEST(ImageIo, ExrKeepsLinearFloatValuesExactly) {
  test::TempDir dir;
  Film f = gradient(13, 7);
  write_image(dir.file("a.exr"), f, {});
  ImageData img = read_image(dir.file("a.exr"));
  ASSERT_EQ(img.pixels.size(), f.rgb.size());
  EXPECT_EQ(img.pixels, f.rgb) << "values above 1 and all bits preserved";
}

TEST(ImageIo, PngIsClampedSrgb) {
  test::TempDir dir;
  Film f(3, 1);
  f.set(0, 0, Color(0.f, 0.25f, 1.f));
  f.set(1, 0, Color(-1.f, 7.f, 0.0031308f));
  f.set(2, 0, Color(NAN, 0.05f, 0.f));
  write_image(dir.file("a.png"), f, {});
  ImageData img = read_image(dir.file("a.png"));
  const std::vector<float> want{0.f, 137.f, 255.f, 0.f, 255.f, 10.f, 0.f, 63.f, 0.f};
  ASSERT_EQ(img.pixels.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(img.pixels[i] * 255.f, want[i], 1e-3) << i;
}

TEST(ImageIo, AFailedWriteLeavesTheExistingImageUntouched) {
  test::TempDir dir;
  const std::string path = dir.file("keep.png");
  std::ofstream(path) << "precious";
  Film empty(0, 0);  // OpenImageIO refuses a 0 x 0 image
  EXPECT_THROW(write_image(path, empty, {}), OutputError);
  std::ifstream in(path);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "precious");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    files += e.is_regular_file();
  EXPECT_EQ(files, 1) << "no temporary file left behind";
}

TEST(ImageIo, UnsupportedExtensionsAreRefused) {
  EXPECT_TRUE(is_supported_output("a.EXR"));
  EXPECT_TRUE(is_supported_output("dir/a.png"));
  EXPECT_FALSE(is_supported_output("a.jpg"));
  EXPECT_THROW(write_image("a.jpg", gradient(2, 2), {}), OutputError);
}

TEST(ImageIo, ReadingAMissingImageIsAnInputError) {
  EXPECT_THROW(read_image("/nonexistent/x.exr"), InputError);
}

TEST(ImageIo, APartialImageWithTamperedPixelsIsRefused) {
  test::TempDir dir;
  PartialImage p{gradient(4, 3), std::vector<uint8_t>(12, 1), "0123", "out.png"};
  const std::string good = dir.file("good.partial.exr");
  write_partial_image(good, p);
  EXPECT_TRUE(is_partial_image(good));
  EXPECT_EQ(read_partial_image(good).film.rgb, p.film.rgb);
  p.film.rgb[7] = std::nanf("");
  const std::string bad = dir.file("bad.partial.exr");
  write_partial_image(bad, p);
  try {
    read_partial_image(bad);
    ADD_FAILURE() << "a finished NaN pixel was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pixel (2, 0)"), std::string::npos) << e.what();
  }
  // An EXR that is not ours is not a partial image.
  const std::string plain = dir.file("plain.exr");
  write_image(plain, gradient(4, 3), {});
  EXPECT_FALSE(is_partial_image(plain));
}

}  // namespace
}  // namespace whitted
