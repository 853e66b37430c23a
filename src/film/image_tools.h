// image_tools.h: `rayfilm diff`, `convert` and `info`, the image tools renderer users reach for
// (as pbrt-v4's imgtool and Mitsuba's test tools have them), over film/image_file.h.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene/image_io.h"

namespace rf {

// The differences of `a` from the reference `b` over every channel value (equal sizes).
struct DiffStats {
  uint64_t values = 0;     // width x height x 3
  uint64_t differing = 0;  // values that are not equal
  double mean_a = 0, mean_b = 0;
  double mean_abs = 0;  // mean |a - b|
  double rmse = 0;      // sqrt(mean (a - b)^2)
  double relmse = 0;    // mean (a - b)^2 / (b^2 + kRelMseEpsilon)
  double max_abs = 0;   // the largest |a - b|, at pixel (max_x, max_y), channel max_c
  int max_x = 0, max_y = 0, max_c = 0;
};
// The relative MSE's guard for dark reference values (pbrt's and Mitsuba's tools use 0.01).
constexpr double kRelMseEpsilon = 0.01;
// Throws std::invalid_argument when the sizes differ.
DiffStats diff_images(const Image& a, const Image& b);

// The error image: each pixel's mean |a - b| over its channels divided by `scale` (0: by the
// largest), through a black-blue-red-yellow-white ramp, as linear RGB (for a PNG).
Image false_colour_error(const Image& a, const Image& b, double scale);

struct DiffArgs {
  std::string a, b, error_image;
  double error_scale = 0;
  double fail_above = -1;  // exit 1 when the relative MSE is above this (-1: never)
};
struct ConvertArgs {
  std::string input, output;
  float exposure = 0;
  std::string exr_compression = "zip";
  bool exr_half = false;
};

int cmd_diff(const DiffArgs& d);
int cmd_convert(const ConvertArgs& c);
int cmd_info(const std::vector<std::string>& files);

}  // namespace rf
