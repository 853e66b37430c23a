#include "film/output.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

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

void check_output_path(const std::string& path, const std::string& flag) {
  image_format_for(path, flag);
  size_t slash = path.find_last_of('/');
  std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  if (access(dir.c_str(), F_OK) != 0)
    throw std::invalid_argument(flag + " " + path + ": directory '" + dir + "' does not exist");
  if (access(dir.c_str(), W_OK) != 0)
    throw std::invalid_argument(flag + " " + path + ": directory '" + dir + "' is not writable");
}

unsigned char srgb_encode(float v) {
  if (!(v > 0.0f)) return 0;
  float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  return static_cast<unsigned char>(std::clamp(s * 255.0f + 0.5f, 0.0f, 255.0f));
}

namespace {

constexpr int kRowsPerChunk = 64;

// Normalized RGB rows [y0, y1) of the film.
void fill_rows(const Film& f, int y0, int y1, std::vector<float>& buf) {
  const int w = f.width();
  buf.resize(static_cast<size_t>(y1 - y0) * w * 3);
  const float k = static_cast<float>(f.scale());
  size_t i = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < w; ++x) {
      const float4& s = f.sum(x, y);
      buf[i++] = s.x * k;
      buf[i++] = s.y * k;
      buf[i++] = s.z * k;
    }
}

void write_exr(const Film& f, const std::string& path, const OutputOptions& opt) {
  const int w = f.width(), h = f.height();
  Imf::Header header(w, h);
  header.compression() = static_cast<size_t>(w) * h > (size_t{1} << 26) ? Imf::NO_COMPRESSION : Imf::ZIP_COMPRESSION;
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  for (const auto& [k, v] : opt.metadata) header.insert(k, Imf::StringAttribute(v));
  Imf::OutputFile file(path.c_str(), header);
  std::vector<float> buf;
  const size_t xs = 3 * sizeof(float), ys = xs * w;
  for (int y0 = 0; y0 < h; y0 += kRowsPerChunk) {
    int y1 = std::min(h, y0 + kRowsPerChunk);
    fill_rows(f, y0, y1, buf);
    // OpenEXR addresses pixel (x, y) at base + x * xs + y * ys; shift the base so that row y0
    // is the chunk's first row.
    char* base = reinterpret_cast<char*>(buf.data()) - static_cast<ptrdiff_t>(y0) * static_cast<ptrdiff_t>(ys);
    Imf::FrameBuffer fb;
    fb.insert("R", Imf::Slice(Imf::FLOAT, base + 0 * sizeof(float), xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + 1 * sizeof(float), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
    file.setFrameBuffer(fb);
    file.writePixels(y1 - y0);
  }
}

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};

void write_pfm(const Film& f, const std::string& path) {
  std::unique_ptr<FILE, FileCloser> fp(std::fopen(path.c_str(), "wb"));
  if (!fp) throw std::runtime_error("cannot open " + path + " for writing");
  const int w = f.width(), h = f.height();
  std::fprintf(fp.get(), "PF\n%d %d\n-1.0\n", w, h);  // negative scale: little-endian
  std::vector<float> buf;
  for (int y = h - 1; y >= 0; --y) {  // PFM stores rows bottom to top
    fill_rows(f, y, y + 1, buf);
    if (std::fwrite(buf.data(), sizeof(float), buf.size(), fp.get()) != buf.size())
      throw std::runtime_error("write to " + path + " failed");
  }
  if (std::fflush(fp.get()) != 0) throw std::runtime_error("write to " + path + " failed");
}

void write_png(const Film& f, const std::string& path, float exposure) {
  std::unique_ptr<FILE, FileCloser> fp(std::fopen(path.c_str(), "wb"));
  if (!fp) throw std::runtime_error("cannot open " + path + " for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw std::runtime_error("libpng could not start");
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng failed writing " + path);
  }
  const int w = f.width(), h = f.height();
  png_init_io(png, fp.get());
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  const float mul = std::exp2(exposure);
  std::vector<float> buf;
  std::vector<unsigned char> row(static_cast<size_t>(w) * 3);
  for (int y = 0; y < h; ++y) {
    fill_rows(f, y, y + 1, buf);
    for (size_t i = 0; i < row.size(); ++i) row[i] = srgb_encode(buf[i] * mul);
    png_write_row(png, row.data());
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(fp.get()) != 0) throw std::runtime_error("write to " + path + " failed");
}

}  // namespace

void write_image(const Film& film, const std::string& path, const OutputOptions& opt) {
  ImageFormat fmt = image_format_for(path, "output");
  const std::string tmp = path + ".partial-" + std::to_string(getpid()) + (fmt == ImageFormat::Exr ? ".exr" : "");
  try {
    switch (fmt) {
      case ImageFormat::Exr:
        write_exr(film, tmp, opt);
        break;
      case ImageFormat::Pfm:
        write_pfm(film, tmp);
        break;
      case ImageFormat::Png:
        write_png(film, tmp, opt.exposure);
        break;
    }
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    throw std::runtime_error(std::string("writing ") + path + " failed: " + e.what());
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("could not move the finished image to " + path);
  }
}

}  // namespace rf
