// output.h: writing a film as OpenEXR (linear float32 or half RGB with metadata), PFM or PNG
// (sRGB, tone mapped by exposure). Every writer goes through a temporary file renamed into
// place, so an error never leaves a half-written image behind.
#pragma once
#include <ImfCompression.h>

#include <map>
#include <string>

#include "film/film.h"

namespace rf {

enum class ImageFormat { Exr, Pfm, Png };

// The format from the file name's extension; throws std::invalid_argument naming `flag`.
ImageFormat image_format_for(const std::string& path, const std::string& flag);
// Throws std::invalid_argument naming `flag` when the image could not be written there: its
// directory missing or not writable (tried by creating the partial file write_image uses), the
// name a directory or another non-regular file, or longer than the file system allows. Checked
// before rendering, so no render is lost to it.
void check_output_path(const std::string& path, const std::string& flag);

// The most stops an exposure may move a PNG (2^64: beyond, every pixel is white or black).
constexpr double kMaxExposureStops = 64;

struct OutputOptions {
  float exposure = 0.0f;                        // PNG: multiply by 2^exposure before tone mapping
  std::map<std::string, std::string> metadata;  // EXR string attributes
  std::string exr_compression = "zip";          // an OpenEXR compression name (below)
  bool exr_half = false;                        // EXR: 16-bit half channels instead of float32
  bool progress = false;                        // progress lines on stderr while writing
};

// OpenEXR's compression of that name: none, rle, zips, zip, piz (lossless), pxr24 (lossless
// for half, 24-bit floats otherwise), b44, b44a, dwaa, dwab (lossy). Throws
// std::invalid_argument naming --exr-compression for any other name.
Imf::Compression exr_compression_from_name(const std::string& name);
// ... and back ("other" for a compression not in that list).
const char* exr_compression_name(Imf::Compression c);

// Writes the image to a partial file beside `path` (.rayfilm-partial-PID.EXT) and renames it onto
// `path` when complete, so `path` never holds half an image; the partial file is removed on error.
void write_image(const Film& film, const std::string& path, const OutputOptions& opt);
// The film's normalized linear RGB, width * height * 3 floats, row 0 at the top: exactly the
// values write_image stores in a float32 EXR.
void film_rgb(const Film& film, float* rgb);

// The partial file write_image is writing now, or nullptr: async-signal-safe to read, so that an
// abort from a signal handler can remove it.
const char* partial_image_in_progress();

// Linear to sRGB-encoded 8 bits (IEC 61966-2-1), clamped.
unsigned char srgb_encode(float linear);

}  // namespace rf
