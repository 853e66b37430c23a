// The host film: exact sums, rejection accounting, normalization, merging, output files.
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <vector>

#include "film/film.h"
#include "film/output.h"
#include "shared/rf_record.h"

TEST(Film, ScatterGivesExactSums) {
  rf::MemoryFilm f(7, 5);
  std::vector<float4> recs = {
      record_make(make_float3(1, 2, 3), 0, 0),
      record_make(make_float3(0.5f, 0.25f, 0.125f), 6, 4),
      record_make(make_float3(1, 1, 1), 0, 0),
      record_make(make_float3(4, 0, 0), 3, 2),
  };
  rf::ContributeStats st = f.contribute(recs.data(), recs.size());
  EXPECT_EQ(st.added, 4u);
  EXPECT_EQ(f.sum(0, 0).x, 2.0f);
  EXPECT_EQ(f.sum(0, 0).y, 3.0f);
  EXPECT_EQ(f.sum(0, 0).z, 4.0f);
  EXPECT_EQ(f.sum(6, 4).z, 0.125f);
  EXPECT_EQ(f.sum(3, 2).x, 4.0f);
  EXPECT_EQ(f.sum(1, 1).x, 0.0f);
  // normalization: value = sum * W * H / N
  f.add_paths(rf::Estimator::Camera, 70);
  EXPECT_FLOAT_EQ(f.value(0, 0).x, 2.0f * 35 / 70);
}

TEST(Film, RejectsAndCountsBadRecords) {
  rf::MemoryFilm f(16, 8);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::vector<float4> recs = {
      record_make(make_float3(1, 1, 1), 16, 0),     // x == W
      record_make(make_float3(1, 1, 1), 0, 8),      // y == H
      record_make(make_float3(1, 1, 1), 65534, 3),  // far outside
      record_make(make_float3(nan, 0, 0), 1, 1),   record_make(make_float3(0, inf, 0), 1, 1),
      record_make(make_float3(0, 0, -inf), 1, 1),  record_empty(),
      record_make(make_float3(0, 0, 0), 2, 2),     record_make(make_float3(1, 1, 1), 15, 7),  // the last valid pixel
  };
  rf::ContributeStats st = f.contribute(recs.data(), recs.size());
  EXPECT_EQ(st.rejected_coords, 3u);
  EXPECT_EQ(st.rejected_nonfinite, 3u);
  EXPECT_EQ(st.empty, 1u);
  EXPECT_EQ(st.zero, 1u);
  EXPECT_EQ(st.added, 1u);
  EXPECT_EQ(f.sum(15, 7).x, 1.0f);
  EXPECT_EQ(f.sum(1, 1).x, 0.0f);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x)
      if (!(x == 15 && y == 7)) {
        ASSERT_EQ(f.sum(x, y).x, 0.0f);
      }
}

TEST(Film, MergeIsAddition) {
  rf::MemoryFilm a(4, 4), b(4, 4);
  float4 r1 = record_make(make_float3(1, 2, 3), 1, 2), r2 = record_make(make_float3(10, 20, 30), 1, 2);
  a.contribute(&r1, 1);
  b.contribute(&r2, 1);
  a.add_paths(rf::Estimator::Camera, 5);
  b.add_paths(rf::Estimator::Camera, 7);
  a.merge(b);
  EXPECT_EQ(a.sum(1, 2).y, 22.0f);
  EXPECT_EQ(a.paths(rf::Estimator::Camera), 12u);
}

TEST(Film, LargestFilmAllocatesLazily) {
  // 65535^2 x 16 bytes = 64 GiB of address space, never touched: only what records reach.
  rf::MemoryFilm f(65535, 65535);
  float4 r = record_make(make_float3(1, 1, 1), 65534, 65534);
  EXPECT_EQ(f.contribute(&r, 1).added, 1u);
  EXPECT_EQ(f.sum(65534, 65534).x, 1.0f);
}

TEST(Output, SrgbEncodingEndpoints) {
  EXPECT_EQ(rf::srgb_encode(0.0f), 0);
  EXPECT_EQ(rf::srgb_encode(1.0f), 255);
  EXPECT_EQ(rf::srgb_encode(100.0f), 255);
  EXPECT_EQ(rf::srgb_encode(-1.0f), 0);
  EXPECT_EQ(rf::srgb_encode(0.5f), 188);  // 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354
}

TEST(Output, ExrAndPfmHoldTheNormalizedValuesAndMetadata) {
  rf::MemoryFilm f(3, 2);
  float4 r = record_make(make_float3(3, 6, 9), 2, 1);
  f.contribute(&r, 1);
  f.add_paths(rf::Estimator::Camera, 12);  // scale 6 / 12 = 0.5
  const std::string dir = ::testing::TempDir();
  const std::string exr = dir + "/rf_out_test.exr", pfm = dir + "/rf_out_test.pfm";
  rf::OutputOptions opt;
  opt.metadata["rayfilm:integrator"] = "pt";
  rf::write_image(f, exr, opt);
  rf::write_image(f, pfm, opt);
  {
    Imf::InputFile in(exr.c_str());
    auto* a = in.header().findTypedAttribute<Imf::StringAttribute>("rayfilm:integrator");
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->value(), "pt");
    std::vector<float> px(3 * 2 * 3);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 3; ++c)
      fb.insert(std::string(1, "RGB"[c]),
                Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(px.data() + c), 3 * sizeof(float), 9 * sizeof(float)));
    in.setFrameBuffer(fb);
    in.readPixels(0, 1);
    EXPECT_FLOAT_EQ(px[(1 * 3 + 2) * 3 + 0], 1.5f);
    EXPECT_FLOAT_EQ(px[(1 * 3 + 2) * 3 + 2], 4.5f);
    EXPECT_FLOAT_EQ(px[0], 0.0f);
  }
  {
    std::ifstream in(pfm, std::ios::binary);
    std::string magic;
    int w, h;
    float scale;
    in >> magic >> w >> h >> scale;
    in.get();
    EXPECT_EQ(magic, "PF");
    EXPECT_EQ(w, 3);
    EXPECT_EQ(h, 2);
    EXPECT_LT(scale, 0.0f);
    std::vector<float> px(18);
    in.read(reinterpret_cast<char*>(px.data()), 18 * sizeof(float));
    EXPECT_FLOAT_EQ(px[2 * 3 + 1], 3.0f);  // bottom row first: (2, 1) is in the first row
  }
  std::remove(exr.c_str());
  std::remove(pfm.c_str());
}

TEST(Output, RejectsUnknownFormatsAndMissingDirectories) {
  EXPECT_THROW(rf::image_format_for("a.tiff", "-o"), std::invalid_argument);
  EXPECT_THROW(rf::check_output_path("/nonexistent-dir-rf/a.exr", "-o"), std::invalid_argument);
  EXPECT_NO_THROW(rf::check_output_path(::testing::TempDir() + "/x.png", "-o"));
}
