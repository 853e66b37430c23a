// exr_header.h: an OpenEXR file's header checked before OpenEXR's C++ library (or OpenImageIO
// through it) opens the file. Opening allocates line buffers sized by the data window, so a
// 4 KB file declaring a 3-million-pixel-wide image costs seconds and gigabytes before any check
// of ours could run (fuzz_image's finding). OpenEXRCore, OpenEXR's C library, parses the header
// alone, without those buffers; this asks it for the parts, data windows and channels.
// Compiled into rayfilm's core and into the image module (scene/image_decoder.cpp).
#pragma once
#include <cstdint>
#include <string>

namespace rf {

// Whether the file starts with OpenEXR's magic number.
bool is_exr_file(const std::string& path);

// The densest an EXR compresses is deflate's, about 1032:1 (zip, zips; dwaa/dwab deflate their
// coefficients; rle reaches 64:1, piz about 16:1, b44 about 11:1).
constexpr double kExrMaxCompression = 1100.0;

struct ExrLimits {
  int64_t max_side = 65535;                      // largest width or height
  int64_t max_texels = 0;                        // largest width x height (0: max_side^2)
  double max_compression = kExrMaxCompression;   // most declared bytes per file byte (0: no limit)
  uint64_t always_allowed = uint64_t{64} << 20;  // declared bytes allowed whatever the ratio
};

// "" when every part's data window and channels are within `limits` for a file of
// `file_bytes`, else the reason in a few words ("declares 3014720x7937 pixels, ...").
std::string exr_header_problem(const std::string& path, uint64_t file_bytes, const ExrLimits& limits);

// The same with the default limits for the file as it is on disk; throws std::invalid_argument
// "PATH: reason" (the image tools and merge, before OpenEXR's C++ library opens the file).
void require_sound_exr(const std::string& path);

}  // namespace rf
