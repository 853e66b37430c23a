// The image-decoding module (image_decoder.h): OpenImageIO reads EXR, HDR, PFM, PNG, JPEG,
// TIFF, TGA and BMP, each file by the one reader its signature names; docs/assets.md says why
// this library.
#include "scene/image_decoder.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <vector>

#include "scene/exr_header.h"

namespace {

// The densest compression an image format can reach is deflate's, about 1032:1 (PNG, EXR's
// zip): an image that claims more pixels than that is refused before anything is allocated.
constexpr double kMaxCompression = 1100.0;
constexpr size_t kSmallImageBytes = size_t{64} << 20;  // always allowed (formats of constant runs)
constexpr int64_t kMaxTexels = int64_t{1} << 28;       // 16384 x 16384
constexpr int kMaxSide = 65536;                         // the EXR check's limit too
constexpr double kMaxReadChunk = double(1 << 30);       // bytes of OpenImageIO's read buffer

std::string first_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  size_t nl = s.find('\n');
  return nl == std::string::npos ? s : s.substr(0, nl);
}

// A PNG's chunks, walked before libpng sees them: a chunk that declares more bytes than the file
// has is damage (a 388-byte PNG with a tEXt chunk of 2389061 bytes took 1.8 GB and 2.5 s inside
// the PNG reader: fuzz_image's third finding). "" when every chunk fits, else the reason.
std::string png_chunks_problem(const std::string& path, uint64_t file_bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return "";
  unsigned char sig[8];
  std::string problem;
  if (std::fread(sig, 1, 8, f) == 8 && std::memcmp(sig, "\x89PNG\r\n\x1a\n", 8) == 0) {
    uint64_t at = 8;
    unsigned char head[8];
    while (at + 8 <= file_bytes && std::fseek(f, static_cast<long>(at), SEEK_SET) == 0 &&
           std::fread(head, 1, 8, f) == 8) {
      const uint64_t len = (uint64_t{head[0]} << 24) | (uint64_t{head[1]} << 16) | (uint64_t{head[2]} << 8) | head[3];
      const std::string type(reinterpret_cast<const char*>(head + 4), 4);
      if (at + 12 + len > file_bytes) {
        problem = "a damaged PNG (chunk " + type + " declares " + std::to_string(len) + " bytes, the file has " +
                  std::to_string(file_bytes - at) + " from there)";
        break;
      }
      if (type == "IEND") break;
      at += 12 + len;
    }
  }
  std::fclose(f);
  return problem;
}

// A PFM's header ("PF" or "Pf", width, height, scale): "" when its scale is a finite number other
// than 0 (its sign is the byte order; a scale of 0 read as black), else the reason.
std::string pfm_header_problem(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return "";
  char buf[256] = {0};
  const size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  // three whitespace-separated words after the magic, then the scale
  size_t at = 2;
  std::string word[3];
  for (std::string& w : word) {
    while (at < n && std::isspace(static_cast<unsigned char>(buf[at]))) ++at;
    while (at < n && !std::isspace(static_cast<unsigned char>(buf[at]))) w += buf[at++];
  }
  char* end = nullptr;
  const double scale = std::strtod(word[2].c_str(), &end);
  if (word[2].empty() || *end != '\0' || !std::isfinite(scale) || scale == 0)
    return "a PFM whose scale is '" + word[2] + "' (a finite number other than 0; its sign gives the byte order)";
  return "";
}

// The reader for an image file, by its signature (TGA, which has none, by its name), or "" for
// a format rayfilm does not read. Only that reader ever sees the file: OpenImageIO's
// ImageInput::open hands a file its own reader refuses to every other reader it has (RLA,
// DICOM, FITS, raw camera formats, ...), and RLA's asserted and aborted on a 300-byte input
// (fuzz_image's sixth finding).
std::string reader_for(const std::string& path) {
  unsigned char m[8] = {0};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return "";
  const size_t n = std::fread(m, 1, sizeof m, f);
  std::fclose(f);
  auto starts = [&](const char* sig, size_t len) { return n >= len && std::memcmp(m, sig, len) == 0; };
  if (starts("\x89PNG\r\n\x1a\n", 8)) return "png";
  if (starts("\xff\xd8\xff", 3)) return "jpeg";
  if (starts("\x76\x2f\x31\x01", 4)) return "openexr";
  if (starts("#?", 2)) return "hdr";  // #?RADIANCE, #?RGBE
  if (starts("PF", 2) || starts("Pf", 2)) return "pnm";  // PFM
  if (starts("BM", 2)) return "bmp";
  if (starts("II*\0", 4) || starts("MM\0*", 4)) return "tiff";
  std::string ext = path.substr(path.find_last_of('.') + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (path.find('.') != std::string::npos && (ext == "tga" || ext == "tpic")) return "targa";
  return "";
}

bool decode(const std::string& path, uint64_t file_bytes, rf::DecodedImage& out, std::string& error) {
  auto bad = [&](const std::string& what) {
    error = what;
    return false;
  };
  if (rf::is_exr_file(path)) {  // checked before OpenEXR sizes its buffers by the header
    rf::ExrLimits limits;
    limits.max_side = 65536;
    limits.max_texels = kMaxTexels;
    limits.max_compression = kMaxCompression;
    limits.always_allowed = kSmallImageBytes;
    const std::string problem = rf::exr_header_problem(path, file_bytes, limits);
    if (!problem.empty()) return bad(problem);
  }
  const std::string png = png_chunks_problem(path, file_bytes);
  if (!png.empty()) return bad(png);
  const std::string reader = reader_for(path);
  if (reader.empty()) return bad("not an image rayfilm reads (EXR, HDR, PFM, PNG, JPEG, TIFF, TGA, BMP)");
  if (reader == "pnm") {
    const std::string pfm = pfm_header_problem(path);
    if (!pfm.empty()) return bad(pfm);
  }
  auto in = OIIO::ImageInput::create(reader);
  OIIO::ImageSpec opened;
  if (!in || !in->open(path, opened)) {
    std::string err = first_line(in ? in->geterror() : OIIO::geterror());
    return bad(err.empty() ? "cannot be read" : err);
  }
  const OIIO::ImageSpec spec = in->spec();
  if (spec.deep) return bad("deep images are not textures");
  if (spec.width < 1 || spec.height < 1 || spec.depth != 1) return bad("has no 2D pixels");
  if (spec.nchannels < 1) return bad("has no channels");
  const int64_t texels = static_cast<int64_t>(spec.width) * spec.height;
  if (texels > kMaxTexels || spec.width > kMaxSide || spec.height > kMaxSide)
    return bad(std::to_string(spec.width) + "x" + std::to_string(spec.height) + " is too large");
  // OpenImageIO reads scanline images in chunks of at least 256 rows whatever the height: a
  // 27-byte PFM declaring 998999x2 pixels cost a 3 GB buffer (fuzz_image's seventh finding).
  const double chunk = 256.0 * static_cast<double>(spec.width) * spec.nchannels * spec.format.size();
  if (chunk > kMaxReadChunk)
    return bad(std::to_string(spec.width) + " pixels of " + std::to_string(spec.nchannels) +
               " channels per row: too wide to read");
  const double declared = static_cast<double>(texels) * spec.nchannels * spec.format.size();
  if (declared > kSmallImageBytes && declared > kMaxCompression * static_cast<double>(file_bytes))
    return bad("declares " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
               " pixels, more than its " + std::to_string(file_bytes) + " bytes can hold (a corrupt or hostile file)");
  // R, G, B by name where the file names them (EXR), else the first channels; a grey image
  // (Y, or one channel with alpha) is spread to RGB. Alpha is dropped, as Mitsuba's bitmap does.
  int ch[3] = {0, 0, 0};
  int r = spec.channelindex("R"), g = spec.channelindex("G"), b = spec.channelindex("B");
  if (r >= 0 && g >= 0 && b >= 0) {
    ch[0] = r, ch[1] = g, ch[2] = b;
  } else if (spec.channelindex("Y") >= 0) {
    ch[0] = ch[1] = ch[2] = spec.channelindex("Y");
  } else {
    // An EXR names what its channels hold: without R, G, B or Y it holds no colour (an alpha
    // mask, a depth pass). Other formats hold colour by position, alpha after it.
    std::string names;
    std::vector<int> colour;
    for (int c = 0; c < spec.nchannels; ++c) {
      const std::string& name = spec.channel_name(c);
      names += (names.empty() ? "" : ", ") + name;
      if (name != "A" && name != "alpha") colour.push_back(c);
    }
    if (reader == "openexr" || colour.empty())
      return bad("has no colour channels (R, G, B or Y) to read: its channels are " + names);
    if (colour.size() >= 3)
      ch[0] = colour[0], ch[1] = colour[1], ch[2] = colour[2];
    else
      ch[0] = ch[1] = ch[2] = colour[0];
  }
  int lo = std::min(ch[0], std::min(ch[1], ch[2])), hi = std::max(ch[0], std::max(ch[1], ch[2])) + 1;
  const int n = hi - lo;
  std::vector<float> px(static_cast<size_t>(texels) * n);
  if (!in->read_image(0, 0, lo, hi, OIIO::TypeDesc::FLOAT, px.data()) || in->has_error()) {
    std::string err = first_line(in->geterror());
    return bad(err.empty() ? "cannot be read (truncated or corrupt)" : err);
  }
  out.width = spec.width;
  out.height = spec.height;
  out.floating = spec.format.is_floating_point();
  out.rgb.resize(static_cast<size_t>(texels) * 3);
  for (int64_t i = 0; i < texels; ++i)
    for (int c = 0; c < 3; ++c) out.rgb[static_cast<size_t>(i) * 3 + c] = px[static_cast<size_t>(i) * n + (ch[c] - lo)];
  return true;
}

}  // namespace

extern "C" bool rf_decode_image_v1(const std::string& path, uint64_t file_bytes, rf::DecodedImage& out,
                                   std::string& error) {
  try {
    return decode(path, file_bytes, out, error);
  } catch (const std::bad_alloc&) {
    error = "out of memory while decoding it";
  } catch (const std::exception& e) {
    error = first_line(e.what());
  } catch (...) {
    error = "cannot be read";
  }
  return false;
}
