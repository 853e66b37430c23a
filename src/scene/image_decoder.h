// image_decoder.h: the seam between rayfilm and its image-decoding module. Decoding images
// takes OpenImageIO, whose dependencies are some 250 shared libraries (codecs, GDAL, OpenCV,
// OpenVDB, ...): linked into the program, the dynamic loader's symbol lookups over them cost
// about half a second at every start, image or not. So the decoder is a module
// (librayfilm_images.so, src/scene/image_decoder.cpp) that image_io.cpp loads the first time
// a scene has an image. Both sides are built together, by one compiler, from this header.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace rf {

struct DecodedImage {
  int width = 0, height = 0;
  std::vector<float> rgb;  // width * height * 3 as stored (not yet decoded from sRGB), row 0 on top
  bool floating = false;   // float texels (EXR, HDR, PFM: linear); else 8- or 16-bit integers
};

}  // namespace rf

// Decodes the image at `path` (a regular file of `file_bytes` bytes) into `out`, or returns
// false with `error` saying why (an unsupported format, a file that is truncated, corrupt or
// implausible: more pixels than its size can hold, larger than 16384 x 16384), checked before
// any large allocation. Never throws.
extern "C" bool rf_decode_image_v1(const std::string& path, uint64_t file_bytes, rf::DecodedImage& out,
                                   std::string& error);
