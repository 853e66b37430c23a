#include "film/output.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>
#include <fcntl.h>
#include <half.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "util/progress.h"
#include "util/paths.h"
#include "util/cpus.h"

namespace rf {

static std::string lower_ext(const std::string& path) {
  size_t dot = path.find_last_of('.');
  size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

ImageFormat image_format_for(const std::string& path, const std::string& flag) {
  std::string e = lower_ext(path);
  if (e == "exr") return ImageFormat::Exr;
  if (e == "pfm") return ImageFormat::Pfm;
  if (e == "png") return ImageFormat::Png;
  throw std::invalid_argument(flag + " " + path + ": unknown image format (use .exr, .pfm or .png)");
}

namespace {

// The file an image is written to before it is renamed onto `path`: in the same directory (so
// the rename is atomic), with a short name of its own (so a name near the 255-byte limit still
// has room), ending in the format's extension (OpenEXR wants one).
std::string partial_path(const std::string& path, ImageFormat fmt) {
  return temporary_for(path, "partial", fmt == ImageFormat::Exr ? "exr" : (fmt == ImageFormat::Pfm ? "pfm" : "png"));
}

}  // namespace

void check_output_path(const std::string& path, const std::string& flag) {
  const ImageFormat fmt = image_format_for(path, flag);
  // "-o $NAME.exr" with NAME unset: a hidden file of no name, never what was meant
  const std::string base = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  if (!base.empty() && base[0] == '.' && base.find('.', 1) == std::string::npos)
    throw std::invalid_argument(flag + " " + path + ": the file name is only an extension (an empty name before it?)");
  remove_stale_temporaries(directory_of(path), "partial");  // of renders killed while they wrote
  check_destination(path, flag, partial_path(path, fmt));
}

namespace {
const std::pair<const char*, Imf::Compression> kExrCompressions[] = {
    {"none", Imf::NO_COMPRESSION},  {"rle", Imf::RLE_COMPRESSION},   {"zips", Imf::ZIPS_COMPRESSION},
    {"zip", Imf::ZIP_COMPRESSION},  {"piz", Imf::PIZ_COMPRESSION},   {"pxr24", Imf::PXR24_COMPRESSION},
    {"b44", Imf::B44_COMPRESSION},  {"b44a", Imf::B44A_COMPRESSION}, {"dwaa", Imf::DWAA_COMPRESSION},
    {"dwab", Imf::DWAB_COMPRESSION}};
}  // namespace

const char* exr_compression_name(Imf::Compression c) {
  for (const auto& [n, v] : kExrCompressions)
    if (v == c) return n;
  return "other";
}

Imf::Compression exr_compression_from_name(const std::string& name) {
  for (const auto& [n, c] : kExrCompressions)
    if (name == n) return c;
  throw std::invalid_argument("--exr-compression " + name +
                              ": expected none, rle, zips, zip, piz, pxr24, b44, b44a, dwaa or dwab");
}

unsigned char srgb_encode(float v) {
  if (!(v > 0.0f)) return 0;
  float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  return static_cast<unsigned char>(std::clamp(s * 255.0f + 0.5f, 0.0f, 255.0f));
}

namespace {

// Rows handed to a writer at once: at least 64, and about 1M pixels for narrow images, so
// that OpenEXR's threads have several blocks to compress at a time.
int rows_per_chunk(int width, int height) {
  return std::clamp<int>(static_cast<int>((size_t{1} << 20) / static_cast<size_t>(width)), 64, std::max(64, height));
}

// Normalized RGB rows [y0, y1) of the film, read in increasing order of rows (a film on disk
// serves them band by band).
class RowReader {
 public:
  explicit RowReader(const Film& f) : m_film(f), m_scale(static_cast<float>(f.scale())) {}
  void read(int y0, int y1, std::vector<float>& rgb) {
    const size_t n = static_cast<size_t>(y1 - y0) * m_film.width();
    m_sums.resize(n);
    m_film.read_rows(y0, y1, m_sums.data());
    rgb.resize(3 * n);
    for (size_t i = 0; i < n; ++i) {
      rgb[3 * i + 0] = m_sums[i].x * m_scale;
      rgb[3 * i + 1] = m_sums[i].y * m_scale;
      rgb[3 * i + 2] = m_sums[i].z * m_scale;
    }
  }

 private:
  const Film& m_film;
  float m_scale;
  std::vector<float4> m_sums;
};

}  // namespace

void film_rgb(const Film& film, float* rgb) {
  RowReader rows(film);
  std::vector<float> chunk;
  const int step = rows_per_chunk(film.width(), film.height());
  for (int y0 = 0; y0 < film.height(); y0 += step) {
    const int y1 = std::min(film.height(), y0 + step);
    rows.read(y0, y1, chunk);
    std::copy(chunk.begin(), chunk.end(), rgb + static_cast<size_t>(y0) * film.width() * 3);
  }
}

namespace {

// Calls fn(y, rgb) for every row, top to bottom, with its normalized RGB, reporting progress.
template <typename Fn>
void for_each_row(const Film& f, bool show_progress, Fn fn) {
  const int w = f.width(), h = f.height();
  RowReader rows(f);
  std::vector<float> buf;
  const int chunk = rows_per_chunk(w, h);
  Progress progress(static_cast<uint64_t>(w) * h, "pixels written", !show_progress);
  for (int y0 = 0; y0 < h; y0 += chunk) {
    const int y1 = std::min(h, y0 + chunk);
    rows.read(y0, y1, buf);
    progress.update(static_cast<uint64_t>(y1) * w);
    for (int y = y0; y < y1; ++y) fn(y, &buf[static_cast<size_t>(y - y0) * w * 3]);
  }
  progress.finish();
}

void write_exr(const Film& f, const std::string& path, const OutputOptions& opt) {
  const int w = f.width(), h = f.height();
  static const bool threads_set = [] {
    Imf::setGlobalThreadCount(usable_cpus());
    return true;
  }();
  (void)threads_set;
  Imf::Header header(w, h);
  header.compression() = exr_compression_from_name(opt.exr_compression);
  const Imf::PixelType type = opt.exr_half ? Imf::HALF : Imf::FLOAT;
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(type));
  for (const auto& [k, v] : opt.metadata) header.insert(k, Imf::StringAttribute(v));
  Imf::OutputFile file(path.c_str(), header);
  RowReader rows(f);
  std::vector<float> buf;
  std::vector<half> hbuf;
  const int chunk = rows_per_chunk(w, h);
  const size_t size = opt.exr_half ? sizeof(half) : sizeof(float);
  const size_t xs = 3 * size, ys = xs * w;
  Progress progress(static_cast<uint64_t>(w) * h, "pixels written", !opt.progress);
  for (int y0 = 0; y0 < h; y0 += chunk) {
    int y1 = std::min(h, y0 + chunk);
    rows.read(y0, y1, buf);
    char* data = reinterpret_cast<char*>(buf.data());
    if (opt.exr_half) {
      hbuf.resize(buf.size());
      for (size_t i = 0; i < buf.size(); ++i) hbuf[i] = half(buf[i]);
      data = reinterpret_cast<char*>(hbuf.data());
    }
    // OpenEXR addresses pixel (x, y) at base + x * xs + y * ys; shift the base so that row y0
    // is the chunk's first row.
    char* base = data - static_cast<ptrdiff_t>(y0) * static_cast<ptrdiff_t>(ys);
    Imf::FrameBuffer fb;
    fb.insert("R", Imf::Slice(type, base + 0 * size, xs, ys));
    fb.insert("G", Imf::Slice(type, base + 1 * size, xs, ys));
    fb.insert("B", Imf::Slice(type, base + 2 * size, xs, ys));
    file.setFrameBuffer(fb);
    file.writePixels(y1 - y0);
    progress.update(static_cast<uint64_t>(y1) * w);
  }
  progress.finish();
}

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};

void write_pfm(const Film& f, const std::string& path, bool show_progress) {
  std::unique_ptr<FILE, FileCloser> fp(std::fopen(path.c_str(), "wb"));
  if (!fp) throw std::runtime_error(std::string("cannot create the partial file: ") + std::strerror(errno));
  const int w = f.width(), h = f.height();
  std::fprintf(fp.get(), "PF\n%d %d\n-1.0\n", w, h);  // negative scale: little-endian
  // PFM stores rows bottom to top: the film's rows are read top down, a chunk at a time, and
  // each chunk is written at its place from the end of the file.
  const long header = std::ftell(fp.get());
  const size_t row_bytes = static_cast<size_t>(w) * 3 * sizeof(float);
  for_each_row(f, show_progress, [&](int y, const float* rgb) {
    const off_t at = static_cast<off_t>(header) + static_cast<off_t>(h - 1 - y) * static_cast<off_t>(row_bytes);
    if (fseeko(fp.get(), at, SEEK_SET) != 0 || std::fwrite(rgb, 1, row_bytes, fp.get()) != row_bytes)
      throw std::runtime_error(std::strerror(errno));
  });
  if (std::fflush(fp.get()) != 0) throw std::runtime_error(std::strerror(errno));
}

// libpng's output: our own writes, so that a write that fails (a full disk) is remembered and
// ends the image from our code, not by libpng's longjmp across C++ frames; its messages are
// kept for the one error line, never printed (libpng's own handlers print to stderr).
struct PngSink {
  FILE* file = nullptr;
  int error = 0;  // errno of the first write that failed
  std::string message;
};
void png_sink_write(png_structp png, png_bytep data, size_t n) {
  auto* s = static_cast<PngSink*>(png_get_io_ptr(png));
  if (s->error == 0 && std::fwrite(data, 1, n, s->file) != n) s->error = errno ? errno : EIO;
}
void png_sink_flush(png_structp png) {
  auto* s = static_cast<PngSink*>(png_get_io_ptr(png));
  if (s->error == 0 && std::fflush(s->file) != 0) s->error = errno ? errno : EIO;
}
void png_quiet(png_structp, png_const_charp) {}
[[noreturn]] void png_fail(png_structp png, png_const_charp msg) {
  static_cast<PngSink*>(png_get_error_ptr(png))->message = msg ? msg : "an error";
  png_longjmp(png, 1);
}

void write_png(const Film& f, const std::string& path, float exposure, bool show_progress) {
  std::unique_ptr<FILE, FileCloser> fp(std::fopen(path.c_str(), "wb"));
  if (!fp) throw std::runtime_error(std::string("cannot create the partial file: ") + std::strerror(errno));
  PngSink sink;
  sink.file = fp.get();
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, png_fail, png_quiet);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw std::runtime_error("libpng could not start");
  const int w = f.width(), h = f.height();
  std::vector<unsigned char> row(static_cast<size_t>(w) * 3);  // before setjmp: no destructor skipped
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: " + sink.message);
  }
  png_set_write_fn(png, &sink, png_sink_write, png_sink_flush);
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  const float mul = std::exp2(exposure);
  auto written = [&] {
    if (sink.error == 0) return;
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(std::strerror(sink.error));
  };
  for_each_row(f, show_progress, [&](int, const float* rgb) {
    for (size_t i = 0; i < row.size(); ++i) row[i] = srgb_encode(rgb[i] * mul);
    png_write_row(png, row.data());
    written();  // a full disk stops the image at the row it failed in
  });
  png_write_end(png, info);
  written();
  png_destroy_write_struct(&png, &info);
  if (std::fflush(fp.get()) != 0) throw std::runtime_error(std::strerror(errno));
}

}  // namespace

namespace {
// The partial file being written, for a signal handler: a fixed buffer (no allocation in the
// handler), published by the flag once complete.
char g_partial[4096];
std::atomic<bool> g_partial_set{false};

struct PartialRegistration {
  explicit PartialRegistration(const std::string& p) {
    if (p.size() >= sizeof g_partial) return;
    std::memcpy(g_partial, p.c_str(), p.size() + 1);
    g_partial_set.store(true);
  }
  ~PartialRegistration() { g_partial_set.store(false); }
};
}  // namespace

const char* partial_image_in_progress() { return g_partial_set.load() ? g_partial : nullptr; }

void write_image(const Film& film, const std::string& path, const OutputOptions& opt) {
  ImageFormat fmt = image_format_for(path, "output");
  const std::string tmp = partial_path(path, fmt);
  PartialRegistration registered(tmp);
  try {
    switch (fmt) {
      case ImageFormat::Exr:
        write_exr(film, tmp, opt);
        break;
      case ImageFormat::Pfm:
        write_pfm(film, tmp, opt.progress);
        break;
      case ImageFormat::Png:
        write_png(film, tmp, opt.exposure, opt.progress);
        break;
    }
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    throw std::runtime_error(std::string("writing ") + path + " failed: " + e.what());
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error("could not move the finished image to " + path + ": " + std::strerror(err));
  }
}

}  // namespace rf
