// rayfilm diff, convert, info (film/image_tools.h, film/image_file.h): the numbers of a
// constructed pair, exact zeros for identical images, exact round trips through EXR and PFM.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "film/image_file.h"
#include "film/image_tools.h"

namespace rf {
namespace {

Image constant(int w, int h, float v) {
  Image img;
  img.width = w, img.height = h;
  img.rgb.assign(static_cast<size_t>(w) * h * 3, v);
  return img;
}

TEST(ImageTools, DiffOfAConstructedPair) {
  Image a = constant(16, 8, 1.1f), b = constant(16, 8, 1.0f);
  a.rgb[3 * (5 * 16 + 7) + 1] = 3.0f;  // one value far off: pixel (7, 5), G
  const DiffStats d = diff_images(a, b);
  const double n = 16 * 8 * 3;
  const double e = static_cast<double>(1.1f) - 1.0, far = 2.0;
  EXPECT_EQ(d.values, 384u);
  EXPECT_EQ(d.differing, 384u);
  EXPECT_NEAR(d.mean_b, 1.0, 1e-12);
  EXPECT_NEAR(d.mean_abs, ((n - 1) * e + far) / n, 1e-9);
  EXPECT_NEAR(d.rmse, std::sqrt(((n - 1) * e * e + far * far) / n), 1e-9);
  EXPECT_NEAR(d.relmse, ((n - 1) * e * e + far * far) / (1.0 + kRelMseEpsilon) / n, 1e-9);
  EXPECT_NEAR(d.max_abs, far, 1e-6);
  EXPECT_EQ(d.max_x, 7);
  EXPECT_EQ(d.max_y, 5);
  EXPECT_EQ(d.max_c, 1);
  const DiffStats z = diff_images(a, a);
  EXPECT_EQ(z.mean_abs, 0.0);
  EXPECT_EQ(z.rmse, 0.0);
  EXPECT_EQ(z.relmse, 0.0);
  EXPECT_EQ(z.max_abs, 0.0);
  EXPECT_EQ(z.differing, 0u);
  EXPECT_THROW(diff_images(a, constant(8, 8, 1)), std::invalid_argument);
}

TEST(ImageTools, ExrAndPfmRoundTripExactly) {
  Image img = constant(13, 7, 0.0f);
  for (size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = std::ldexp(static_cast<float>(i) + 0.37f, -7);
  img.rgb[4] = -2.5f;  // kept: an image is not a texture
  for (const char* ext : {".exr", ".pfm"}) {
    const std::string p = ::testing::TempDir() + "/rf_tools" + ext;
    OutputOptions opt;
    opt.metadata["rayfilm:test"] = "yes";
    write_linear_image(img, p, opt);
    const Image back = read_linear_image(p);
    ASSERT_EQ(back.width, 13);
    ASSERT_EQ(back.height, 7);
    EXPECT_TRUE(back.rgb == img.rgb) << ext;
    const ImageInfo info = read_image_info(p);
    EXPECT_EQ(info.width, 13);
    if (std::string(ext) == ".exr") {
      EXPECT_EQ(info.metadata.at("rayfilm:test"), "yes");
    }
    std::remove(p.c_str());
  }
  EXPECT_THROW(read_linear_image(::testing::TempDir() + "/rf_tools_none.exr"), std::invalid_argument);
}

TEST(ImageTools, ErrorImageRampsFromBlackToWhite) {
  Image a = constant(3, 1, 0.0f), b = constant(3, 1, 0.0f);
  for (int c = 0; c < 3; ++c) a.rgb[3 + c] = 0.5f, a.rgb[6 + c] = 1.0f;
  const Image e = false_colour_error(a, b, 0);
  EXPECT_EQ(e.rgb[0], 0.0f);          // no error: black
  EXPECT_NEAR(e.rgb[6], 1.0f, 1e-6);  // the largest: white
  EXPECT_GT(e.rgb[3], e.rgb[5]);      // half way: red over blue
}

}  // namespace
}  // namespace rf
