#include "film/film_file.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "scene/exr_header.h"
#include "util/paths.h"

namespace rf {
namespace {

constexpr const char* kIdPrefix = "rayfilm:id:";
constexpr const char* kCameraPaths = "rayfilm:camera_paths";
constexpr const char* kLightPaths = "rayfilm:light_paths";
constexpr const char* kRanges = "rayfilm:index_ranges";
// The largest pixel a render's film can hold: the largest radiance a scene may give.
constexpr float kMaxPixel = 1e30f;

uint64_t parse_count(const FilmFile& f, const char* key) {
  auto it = f.metadata.find(key);
  const std::string v = it == f.metadata.end() ? "" : it->second;
  errno = 0;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno == ERANGE || v[0] == '-')
    throw std::invalid_argument(f.path + ": attribute " + key + " is not a count ('" + v + "')");
  return n;
}

// What the header's parts must say of each other for the sums to be this film's (an edit of
// one count, or of the identity, added films of two renders into one image): the identity
// names an index integrator, this size and a scene; the path counts are the samples of the
// ranges, per estimator the integrator feeds. "" when they agree.
std::string provenance_problem(const FilmFile& f, PathsPerSample paths_per_sample) {
  std::map<std::string, std::string> id(f.provenance.identity.begin(), f.provenance.identity.end());
  for (const char* k : {"scene", "integrator", "width", "height", "max_depth", "seed"})
    if (!id.count(k)) return std::string("its identity has no ") + k;
  uint64_t per_sample[2] = {0, 0};
  if (!paths_per_sample(id["integrator"], per_sample))
    return "its integrator '" + id["integrator"] + "' is not one whose films merge";
  if (id["width"] != std::to_string(f.width) || id["height"] != std::to_string(f.height))
    return "its identity says " + id["width"] + "x" + id["height"] + ", its pixels are " + std::to_string(f.width) +
           "x" + std::to_string(f.height);
  const uint64_t n = ranges_size(f.provenance.ranges);
  if (n == 0) return "it holds no samples";
  const uint64_t camera = n * per_sample[0], light = n * per_sample[1];
  if (f.provenance.paths[0] != camera || f.provenance.paths[1] != light)
    return "it counts " + std::to_string(f.provenance.paths[0]) + " camera and " +
           std::to_string(f.provenance.paths[1]) + " light paths for " + std::to_string(n) + " samples of " +
           id["integrator"];
  return "";
}

}  // namespace

void put_provenance(const FilmProvenance& p, std::map<std::string, std::string>& metadata) {
  for (const auto& [k, v] : p.identity) metadata[kIdPrefix + k] = v;
  metadata[kCameraPaths] = std::to_string(p.paths[0]);
  metadata[kLightPaths] = std::to_string(p.paths[1]);
  metadata[kRanges] = format_ranges(p.ranges);
}

FilmFile read_film_file(const std::string& path, PathsPerSample paths_per_sample) {
  FilmFile f;
  f.path = path;
  require_regular_file(path, "film");
  require_sound_exr(path);
  try {
    Imf::InputFile in(path.c_str());
    const Imf::Header& h = in.header();
    const Imath::Box2i dw = h.dataWindow();
    f.width = dw.max.x - dw.min.x + 1;
    f.height = dw.max.y - dw.min.y + 1;
    for (const char* c : {"R", "G", "B"}) {
      const Imf::Channel* ch = h.channels().findChannel(c);
      if (!ch) throw std::invalid_argument(path + ": no " + c + " channel (not an RGB image)");
      if (ch->type != Imf::FLOAT)
        throw std::invalid_argument(path + ": channel " + c +
                                    " is not float32 (an --exr-half image cannot be merged without loss)");
    }
    for (auto it = h.begin(); it != h.end(); ++it)
      if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
        f.metadata[it.name()] = s->value();
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::invalid_argument(path + ": not a readable OpenEXR file (" + e.what() + ")");
  }
  if (!f.metadata.count(kRanges))
    throw std::invalid_argument(path + ": not a film rayfilm can merge (no " + std::string(kRanges) +
                                " attribute: another program's image, a Markov-chain render, or one from before "
                                "rayfilm wrote it)");
  for (const auto& [k, v] : f.metadata)
    if (k.rfind(kIdPrefix, 0) == 0) f.provenance.identity.emplace_back(k.substr(std::string(kIdPrefix).size()), v);
  f.provenance.paths[0] = parse_count(f, kCameraPaths);
  f.provenance.paths[1] = parse_count(f, kLightPaths);
  try {
    f.provenance.ranges = parse_ranges(f.metadata.at(kRanges));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  const std::string problem = provenance_problem(f, paths_per_sample);
  if (!problem.empty()) throw std::invalid_argument(path + ": not a film rayfilm wrote as it is (" + problem + ")");
  return f;
}

std::string merge_conflict(const std::vector<FilmFile>& files) {
  for (size_t i = 1; i < files.size(); ++i) {
    const FilmFile &a = files[0], &b = files[i];
    if (a.width != b.width || a.height != b.height)
      return b.path + " is " + std::to_string(b.width) + "x" + std::to_string(b.height) + ", " + a.path + " " +
             std::to_string(a.width) + "x" + std::to_string(a.height);
    std::map<std::string, std::string> ia(a.provenance.identity.begin(), a.provenance.identity.end()),
        ib(b.provenance.identity.begin(), b.provenance.identity.end());
    for (const auto& [k, v] : ia) {
      auto it = ib.find(k);
      const std::string w = it == ib.end() ? "nothing" : it->second;
      if (w != v)
        return "not renders of the same thing: " + k + " is " + v + " in " + a.path + ", " + w + " in " + b.path;
    }
    for (const auto& [k, v] : ib)
      if (!ia.count(k))
        return "not renders of the same thing: " + k + " is " + v + " in " + b.path + ", nothing in " + a.path;
  }
  for (size_t i = 0; i < files.size(); ++i)
    for (size_t j = i + 1; j < files.size(); ++j) {
      IndexRange r;
      if (ranges_overlap(files[i].provenance.ranges, files[j].provenance.ranges, &r))
        return files[i].path + " and " + files[j].path + " hold the same samples (indices " + std::to_string(r.begin) +
               " to " + std::to_string(r.end - 1) + "): merging them would count those twice";
    }
  return "";
}

void add_film_file(const FilmFile& f, Film& film) {
  if (film.width() != f.width || film.height() != f.height)
    throw std::logic_error("add_film_file: the film's size is not the file's");
  // The sums the image came from: pixel = sum x W H / n (Film::scale), n the camera count, else
  // the light count.
  const uint64_t n = f.provenance.paths[0] > 0 ? f.provenance.paths[0] : f.provenance.paths[1];
  const double to_sum = static_cast<double>(n) / (static_cast<double>(f.width) * static_cast<double>(f.height));
  try {
    Imf::InputFile in(f.path.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    const int rows =
        std::max(1, static_cast<int>((size_t{64} << 20) / (sizeof(float4) * static_cast<size_t>(f.width))));
    std::vector<float4> band(static_cast<size_t>(rows) * f.width);
    for (int y0 = 0; y0 < f.height; y0 += rows) {
      const int y1 = std::min(f.height, y0 + rows);
      // the slices' base is the pixel (dw.min.x, dw.min.y + y0) at band[0]
      char* base = reinterpret_cast<char*>(band.data()) - (static_cast<ptrdiff_t>(dw.min.y + y0) * f.width + dw.min.x) *
                                                              static_cast<ptrdiff_t>(sizeof(float4));
      Imf::FrameBuffer fb;
      const size_t xs = sizeof(float4), ys = xs * static_cast<size_t>(f.width);
      fb.insert("R", Imf::Slice(Imf::FLOAT, base + 0 * sizeof(float), xs, ys));
      fb.insert("G", Imf::Slice(Imf::FLOAT, base + 1 * sizeof(float), xs, ys));
      fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
      in.setFrameBuffer(fb);
      in.readPixels(dw.min.y + y0, dw.min.y + y1 - 1);
      const size_t count = static_cast<size_t>(y1 - y0) * f.width;
      for (size_t i = 0; i < count; ++i) {
        float4& v = band[i];
        const auto at = [&] {
          return f.path + ": pixel (" + std::to_string(i % f.width) + ", " + std::to_string(y0 + i / f.width) + ")";
        };
        // a render's pixel is an average of radiance, which a scene bounds at 1e30 (builder.cpp)
        if (!(v.x >= 0 && v.x <= kMaxPixel && v.y >= 0 && v.y <= kMaxPixel && v.z >= 0 && v.z <= kMaxPixel))
          throw std::invalid_argument(at() + " is not a render's (negative, not finite or beyond 1e30)");
        v = make_float4(static_cast<float>(v.x * to_sum), static_cast<float>(v.y * to_sum),
                        static_cast<float>(v.z * to_sum), 0.0f);
        // its sums: the pixel times its path count over the pixels, which a float must hold
        // (3.4e38 times 2 was infinite: fuzz_film_file's first finding)
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
          throw std::invalid_argument(at() + " times its " + std::to_string(n) + " paths overflows a float sum");
      }
      film.add_rows(y0, y1, band.data());
    }
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::invalid_argument(f.path + ": cannot read its pixels (" + e.what() + ")");
  }
  film.add_paths(Estimator::Camera, f.provenance.paths[0]);
  film.add_paths(Estimator::Light, f.provenance.paths[1]);
}

}  // namespace rf
