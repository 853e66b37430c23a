// image_io.h: reading texture images (OpenEXR, PNG, JPEG) into linear RGB float texels.
#pragma once
#include <string>
#include <vector>

namespace rf {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // width * height * 3, row 0 = the image's top row
};

// Reads `path` by its extension (.exr, .png, .jpg/.jpeg). 8- and 16-bit images are sRGB-encoded
// and decoded to linear unless `raw` (Mitsuba's bitmap `raw`); EXR is linear. Grey and alpha
// channels are handled (alpha is dropped). Throws SceneError naming `where` and the file.
Image read_image(const std::string& path, const std::string& where, bool raw);

}  // namespace rf
