#include "film/image_tools.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "film/image_file.h"
#include "film/output.h"
#include "util/paths.h"

namespace rf {

DiffStats diff_images(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("the images' sizes differ: " + std::to_string(a.width) + "x" +
                                std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                                std::to_string(b.height));
  DiffStats d;
  d.values = a.rgb.size();
  double sa = 0, sb = 0, sabs = 0, ssq = 0, srel = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const double x = a.rgb[i], y = b.rgb[i], e = x - y;
    sa += x, sb += y;
    sabs += std::fabs(e);
    ssq += e * e;
    srel += e * e / (y * y + kRelMseEpsilon);
    if (x != y) ++d.differing;
    if (std::fabs(e) > d.max_abs) {
      d.max_abs = std::fabs(e);
      d.max_c = static_cast<int>(i % 3);
      d.max_x = static_cast<int>((i / 3) % static_cast<size_t>(a.width));
      d.max_y = static_cast<int>((i / 3) / static_cast<size_t>(a.width));
    }
  }
  const double n = d.values > 0 ? static_cast<double>(d.values) : 1.0;
  d.mean_a = sa / n, d.mean_b = sb / n, d.mean_abs = sabs / n;
  d.rmse = std::sqrt(ssq / n);
  d.relmse = srel / n;
  return d;
}

Image false_colour_error(const Image& a, const Image& b, double scale) {
  if (a.width != b.width || a.height != b.height) throw std::invalid_argument("the images' sizes differ");
  const size_t px = static_cast<size_t>(a.width) * a.height;
  std::vector<double> e(px);
  double top = 0;
  for (size_t p = 0; p < px; ++p) {
    double s = 0;
    for (int c = 0; c < 3; ++c) s += std::fabs(static_cast<double>(a.rgb[3 * p + c]) - b.rgb[3 * p + c]);
    e[p] = s / 3;
    if (std::isfinite(e[p])) top = std::max(top, e[p]);
  }
  if (scale <= 0) scale = top > 0 ? top : 1;
  // the ramp's stops in sRGB display values, decoded to linear for the PNG writer
  static const double stops[5][3] = {{0, 0, 0}, {0.1, 0.2, 0.9}, {0.9, 0.1, 0.1}, {1.0, 0.9, 0.1}, {1, 1, 1}};
  auto linear = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
  Image out;
  out.width = a.width, out.height = a.height;
  out.rgb.resize(3 * px);
  for (size_t p = 0; p < px; ++p) {
    const double t = std::isfinite(e[p]) ? std::clamp(e[p] / scale, 0.0, 1.0) * 4.0 : 4.0;
    const int i = std::min(3, static_cast<int>(t));
    const double f = t - i;
    for (int c = 0; c < 3; ++c)
      out.rgb[3 * p + c] = static_cast<float>(linear(stops[i][c] * (1 - f) + stops[i + 1][c] * f));
  }
  return out;
}

int cmd_diff(const DiffArgs& d) {
  if (!d.error_image.empty()) {
    check_output_path(d.error_image, "--error-image");
    FileRoles roles;
    roles.input(d.a, "the IMAGE");
    roles.input(d.b, "the REFERENCE");
    roles.output(d.error_image, "--error-image");
  }
  const Image a = read_linear_image(d.a), b = read_linear_image(d.b);
  const DiffStats s = diff_images(a, b);
  static const char* const channel[] = {"R", "G", "B"};
  std::printf("rayfilm diff\n");
  std::printf("  images          %s and the reference %s, %dx%d\n", d.a.c_str(), d.b.c_str(), a.width, a.height);
  std::printf("  means           %.9g and %.9g (ratio %.6f)\n", s.mean_a, s.mean_b,
              s.mean_b != 0 ? s.mean_a / s.mean_b : 0.0);
  std::printf("  error           mean absolute %.6g, RMSE %.6g, relative MSE %.6g\n", s.mean_abs, s.rmse, s.relmse);
  std::printf("  largest         %.6g at pixel (%d, %d), channel %s\n", s.max_abs, s.max_x, s.max_y, channel[s.max_c]);
  std::printf("  differing       %llu of %llu values (%.2f%%)\n", static_cast<unsigned long long>(s.differing),
              static_cast<unsigned long long>(s.values),
              s.values ? 100.0 * static_cast<double>(s.differing) / static_cast<double>(s.values) : 0.0);
  if (!d.error_image.empty()) {
    OutputOptions opt;
    write_linear_image(false_colour_error(a, b, d.error_scale), d.error_image, opt);
    std::printf("  error image     %s (black 0, white %.6g and above)\n", d.error_image.c_str(),
                d.error_scale > 0 ? d.error_scale : s.max_abs);
  }
  if (d.fail_above >= 0 && !(s.relmse <= d.fail_above)) {
    std::fprintf(stderr, "rayfilm: diff: relative MSE %.6g is above %.6g\n", s.relmse, d.fail_above);
    return 1;
  }
  return 0;
}

int cmd_convert(const ConvertArgs& c) {
  check_output_path(c.output, "OUTPUT");
  FileRoles roles;
  roles.input(c.input, "the INPUT");
  roles.output(c.output, "OUTPUT");
  exr_compression_from_name(c.exr_compression);
  const bool exr_out = image_format_for(c.output, "OUTPUT") == ImageFormat::Exr;
  if (c.exr_half && !exr_out) throw std::invalid_argument("--exr-half applies to an EXR output");
  const Image img = read_linear_image(c.input);
  OutputOptions opt;
  opt.exposure = c.exposure;
  opt.exr_compression = c.exr_compression;
  opt.exr_half = c.exr_half;
  if (exr_out) {  // an EXR's metadata goes with it
    const ImageInfo info = read_image_info(c.input);
    opt.metadata = info.metadata;
  }
  const uint64_t lost = write_linear_image(img, c.output, opt);
  if (lost > 0)
    std::fprintf(stderr, "rayfilm: warning: %llu values of %s are not finite: black (white for +inf) in %s\n",
                 static_cast<unsigned long long>(lost), c.input.c_str(), c.output.c_str());
  return 0;
}

int cmd_info(const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    const ImageInfo info = read_image_info(f);
    std::printf("%s: %s, %dx%d, %s\n", f.c_str(), info.format.c_str(), info.width, info.height, info.details.c_str());
    for (const auto& [k, v] : info.metadata) std::printf("  %s: %s\n", k.c_str(), v.c_str());
  }
  return 0;
}

}  // namespace rf
