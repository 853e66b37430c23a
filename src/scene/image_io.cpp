#include "scene/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <jpeglib.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <memory>

#include "scene/mitsuba_xml.h"

namespace rf {
namespace {

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

std::string lower_ext(const std::string& path) {
  size_t d = path.find_last_of('.');
  std::string e = d == std::string::npos ? "" : path.substr(d + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};

Image read_exr(const std::string& path, const std::string& where) {
  try {
    // Float slices (not Imf::Rgba, which is half): float32 maps keep their precision and range.
    Imf::InputFile in(path.c_str());
    Imath::Box2i dw = in.header().dataWindow();
    int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    const Imf::ChannelList& ch = in.header().channels();
    bool rgb = ch.findChannel("R") && ch.findChannel("G") && ch.findChannel("B");
    if (!rgb && !ch.findChannel("Y"))
      throw SceneError(where + ": image " + path + " has neither R, G, B nor Y channels");
    Image img;
    img.width = w;
    img.height = h;
    img.rgb.assign(static_cast<size_t>(w) * h * 3, 0.0f);
    Imf::FrameBuffer fb;
    char* base = reinterpret_cast<char*>(img.rgb.data()) -
                 (static_cast<ptrdiff_t>(dw.min.x) + static_cast<ptrdiff_t>(dw.min.y) * w) * 3 * sizeof(float);
    const size_t xs = 3 * sizeof(float), ys = xs * w;
    if (rgb) {
      for (int c = 0; c < 3; ++c)
        fb.insert(std::string(1, "RGB"[c]), Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys));
    } else {
      fb.insert("Y", Imf::Slice(Imf::FLOAT, base, xs, ys));
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    if (!rgb)
      for (size_t i = 0; i < img.rgb.size(); i += 3) img.rgb[i + 1] = img.rgb[i + 2] = img.rgb[i];
    return img;
  } catch (const SceneError&) {
    throw;
  } catch (const std::exception& e) {
    throw SceneError(where + ": cannot read image " + path + ": " + e.what());
  }
}

Image read_png(const std::string& path, const std::string& where, bool raw) {
  png_image im{};
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&im, path.c_str()))
    throw SceneError(where + ": cannot read image " + path + ": " + im.message);
  bool sixteen = (im.format & PNG_FORMAT_FLAG_LINEAR) != 0;
  im.format = sixteen ? PNG_FORMAT_LINEAR_RGB : PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(im.width);
  img.height = static_cast<int>(im.height);
  size_t n = static_cast<size_t>(im.width) * im.height * 3;
  img.rgb.resize(n);
  if (sixteen) {
    // libpng's "linear" format: 16-bit values already decoded from the file's gamma.
    std::vector<png_uint_16> buf(n);
    if (!png_image_finish_read(&im, nullptr, buf.data(), 0, nullptr))
      throw SceneError(where + ": cannot read image " + path + ": " + im.message);
    for (size_t i = 0; i < n; ++i) img.rgb[i] = buf[i] / 65535.0f;
    if (raw)
      for (float& v : img.rgb) v = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
  } else {
    std::vector<png_byte> buf(n);
    if (!png_image_finish_read(&im, nullptr, buf.data(), 0, nullptr))
      throw SceneError(where + ": cannot read image " + path + ": " + im.message);
    for (size_t i = 0; i < n; ++i) img.rgb[i] = raw ? buf[i] / 255.0f : srgb_to_linear(buf[i] / 255.0f);
  }
  return img;
}

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void jpeg_fail(j_common_ptr cinfo) {
  JpegError* err = reinterpret_cast<JpegError*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->message);
  std::longjmp(err->jump, 1);
}

Image read_jpeg(const std::string& path, const std::string& where, bool raw) {
  std::unique_ptr<FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw SceneError(where + ": cannot open image " + path);
  jpeg_decompress_struct cinfo{};
  JpegError err{};
  cinfo.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = jpeg_fail;
  Image img;
  std::vector<unsigned char> row;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&cinfo);
    throw SceneError(where + ": cannot read image " + path + ": " + err.message);
  }
  jpeg_create_decompress(&cinfo);
  jpeg_stdio_src(&cinfo, f.get());
  jpeg_read_header(&cinfo, TRUE);
  cinfo.out_color_space = JCS_RGB;
  jpeg_start_decompress(&cinfo);
  img.width = static_cast<int>(cinfo.output_width);
  img.height = static_cast<int>(cinfo.output_height);
  img.rgb.resize(static_cast<size_t>(img.width) * img.height * 3);
  row.resize(static_cast<size_t>(img.width) * 3);
  while (cinfo.output_scanline < cinfo.output_height) {
    unsigned char* rp = row.data();
    size_t y = cinfo.output_scanline;
    jpeg_read_scanlines(&cinfo, &rp, 1);
    for (size_t i = 0; i < row.size(); ++i) {
      float v = row[i] / 255.0f;
      img.rgb[y * row.size() + i] = raw ? v : srgb_to_linear(v);
    }
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return img;
}

}  // namespace

Image read_image(const std::string& path, const std::string& where, bool raw) {
  std::unique_ptr<FILE, FileCloser> probe(std::fopen(path.c_str(), "rb"));
  if (!probe) throw SceneError(where + ": image file " + path + " does not exist or cannot be read");
  probe.reset();
  std::string e = lower_ext(path);
  Image img;
  if (e == "exr")
    img = read_exr(path, where);
  else if (e == "png")
    img = read_png(path, where, raw);
  else if (e == "jpg" || e == "jpeg")
    img = read_jpeg(path, where, raw);
  else
    throw SceneError(where + ": image " + path + ": unsupported format '" + e + "' (supported: exr, png, jpg)");
  if (img.width < 1 || img.height < 1) throw SceneError(where + ": image " + path + " is empty");
  for (float v : img.rgb)
    if (!std::isfinite(v)) throw SceneError(where + ": image " + path + " has non-finite pixels");
  return img;
}

}  // namespace rf
