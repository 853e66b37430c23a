// image_io.h: texture and environment images as linear RGB float texels, decoded by OpenImageIO
// in a module loaded on first use (image_decoder.h: EXR, HDR, PFM, PNG, JPEG, TIFF, TGA and
// BMP, each by the one reader its signature names). docs/assets.md says why this reader.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace rf {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;       // width * height * 3, row 0 = the image's top row
  uint64_t clamped_texels = 0;  // negative values read as 0 (callers say so)
};

// 8- and 16-bit images are sRGB-encoded and decoded to linear unless `raw` (Mitsuba's bitmap
// `raw`); float images (EXR, HDR, PFM) are linear. Grey images are spread to RGB, alpha is
// dropped. A missing, truncated, corrupt or implausible file (more pixels than its size can
// hold, non-finite texels) is a SceneError naming `where` and the file, before any large
// allocation.
Image read_image(const std::string& path, const std::string& where, bool raw);

}  // namespace rf
