#include "film/image_file.h"

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "film/film.h"
#include "scene/exr_header.h"
#include "scene/scene_error.h"
#include "util/paths.h"

namespace rf {
namespace {

std::string extension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  std::string e = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

bool is_exr(const std::string& path) { return is_exr_file(path); }

Image read_exr(const std::string& path) {
  require_sound_exr(path);
  try {
    Imf::InputFile in(path.c_str());
    const Imf::Header& h = in.header();
    const Imath::Box2i dw = h.dataWindow();
    Image img;
    img.width = dw.max.x - dw.min.x + 1;
    img.height = dw.max.y - dw.min.y + 1;
    img.rgb.assign(static_cast<size_t>(img.width) * img.height * 3, 0.0f);
    const bool rgb = h.channels().findChannel("R") && h.channels().findChannel("G") && h.channels().findChannel("B");
    const bool grey = h.channels().findChannel("Y");
    if (!rgb && !grey) throw std::invalid_argument(path + ": no R, G, B (or Y) channels");
    char* base = reinterpret_cast<char*>(img.rgb.data()) -
                 (static_cast<ptrdiff_t>(dw.min.y) * img.width + dw.min.x) * static_cast<ptrdiff_t>(3 * sizeof(float));
    const size_t xs = 3 * sizeof(float), ys = xs * static_cast<size_t>(img.width);
    Imf::FrameBuffer fb;
    if (rgb) {
      fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys));
      fb.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys));
      fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
    } else {
      fb.insert("Y", Imf::Slice(Imf::FLOAT, base, xs, ys));
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    if (!rgb)
      for (size_t i = 0; i < img.rgb.size(); i += 3) img.rgb[i + 1] = img.rgb[i + 2] = img.rgb[i];
    return img;
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::invalid_argument(path + ": not a readable OpenEXR file (" + e.what() + ")");
  }
}

// PFM: "PF" (RGB) or "Pf" (grey), width height, scale (negative: little-endian), rows bottom up.
Image read_pfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string kind;
  long w = 0, h = 0;
  double scale = 0;
  if (!(in >> kind >> w >> h >> scale) || (kind != "PF" && kind != "Pf") || w < 1 || h < 1 || w > 65535 || h > 65535 ||
      scale == 0)
    throw std::invalid_argument(path + ": not a PFM file (expected PF or Pf, width, height, scale)");
  in.get();  // the single whitespace before the data
  const int ch = kind == "PF" ? 3 : 1;
  std::vector<float> data(static_cast<size_t>(w) * h * ch);
  if (!in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(float))))
    throw std::invalid_argument(path + ": truncated PFM (" + std::to_string(w) + "x" + std::to_string(h) + ")");
  const bool little = scale < 0;
  const uint16_t probe = 1;
  const bool host_little = *reinterpret_cast<const uint8_t*>(&probe) == 1;
  if (little != host_little)
    for (float& f : data) {
      uint32_t u;
      std::memcpy(&u, &f, 4);
      u = __builtin_bswap32(u);
      std::memcpy(&f, &u, 4);
    }
  Image img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.rgb.resize(static_cast<size_t>(w) * h * 3);
  for (long y = 0; y < h; ++y)
    for (long x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        img.rgb[3 * (static_cast<size_t>(y) * w + x) + c] =
            data[(static_cast<size_t>(h - 1 - y) * w + x) * ch + (ch == 3 ? c : 0)];
  return img;
}

}  // namespace

Image read_linear_image(const std::string& path) {
  require_regular_file(path, "image");  // a FIFO would block the reader forever
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw std::invalid_argument(path + ": cannot be opened");
  if (is_exr(path)) return read_exr(path);
  if (extension(path) == "pfm") return read_pfm(path);
  try {
    return read_image(path, "", false);
  } catch (const SceneError& e) {
    throw std::invalid_argument(e.what());
  }
}

uint64_t write_linear_image(const Image& img, const std::string& path, const OutputOptions& opt) {
  uint64_t lost = 0;
  if (image_format_for(path, "output") == ImageFormat::Png)
    for (float v : img.rgb) lost += !std::isfinite(v);
  // a film of these sums with one path per pixel: scale 1, the values written as they are
  MemoryFilm film(img.width, img.height, false);
  std::vector<float4> row(static_cast<size_t>(img.width));
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const float* p = &img.rgb[3 * (static_cast<size_t>(y) * img.width + x)];
      row[static_cast<size_t>(x)] = make_float4(p[0], p[1], p[2], 0.0f);
    }
    film.add_rows(y, y + 1, row.data());
  }
  film.add_paths(Estimator::Camera, static_cast<uint64_t>(img.width) * static_cast<uint64_t>(img.height));
  write_image(film, path, opt);
  return lost;
}

ImageInfo read_image_info(const std::string& path) {
  require_regular_file(path, "image");
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw std::invalid_argument(path + ": cannot be opened");
  ImageInfo info;
  if (is_exr(path)) {
    require_sound_exr(path);
    try {
      Imf::InputFile in(path.c_str());
      const Imf::Header& h = in.header();
      const Imath::Box2i dw = h.dataWindow();
      info.width = dw.max.x - dw.min.x + 1;
      info.height = dw.max.y - dw.min.y + 1;
      info.format = "OpenEXR";
      static const char* const types[] = {"uint", "half", "float"};
      for (auto c = h.channels().begin(); c != h.channels().end(); ++c)
        info.details += std::string(info.details.empty() ? "channels " : ", ") + c.name() + " " +
                        (c.channel().type <= Imf::FLOAT ? types[c.channel().type] : "?");
      info.details += std::string("; compression ") + exr_compression_name(h.compression());
      for (auto it = h.begin(); it != h.end(); ++it)
        if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
          info.metadata[it.name()] = s->value();
    } catch (const std::exception& e) {
      throw std::invalid_argument(path + ": not a readable OpenEXR file (" + e.what() + ")");
    }
    return info;
  }
  const Image img = read_linear_image(path);
  info.width = img.width;
  info.height = img.height;
  info.format = extension(path) == "pfm" ? "PFM" : extension(path);
  info.details = "RGB";
  return info;
}

}  // namespace rf
