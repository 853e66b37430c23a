// image_file.h: whole images as the image tools (rayfilm diff, convert, info) read and write
// them: linear RGB floats, exactly as stored for EXR (any channel type, read as float) and PFM,
// decoded to linear for the 8- and 16-bit formats (PNG, JPEG, ... through scene/image_io.h).
#pragma once
#include <map>
#include <string>

#include "film/output.h"
#include "scene/image_io.h"

namespace rf {

// Throws std::invalid_argument naming the file when it is missing or cannot be decoded.
// Unlike a texture, an EXR or PFM keeps negative and non-finite values as they are.
Image read_linear_image(const std::string& path);

// Writes `img` (linear RGB) as .exr, .pfm or .png (sRGB, `opt.exposure`), through write_image:
// a partial file renamed into place. Returns how many values a PNG could not hold (not finite:
// written black, +inf white) for the caller to say; EXR and PFM keep every value.
uint64_t write_linear_image(const Image& img, const std::string& path, const OutputOptions& opt);

// What `rayfilm info` shows of a file: its size, its format's particulars, and for an EXR its
// channels, compression and every string attribute (rayfilm's metadata among them).
struct ImageInfo {
  int width = 0, height = 0;
  std::string format;                           // "OpenEXR", "PFM", or the extension
  std::string details;                          // channels and their types, compression
  std::map<std::string, std::string> metadata;  // EXR string attributes
};
ImageInfo read_image_info(const std::string& path);

}  // namespace rf
