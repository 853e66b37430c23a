#include "scene/image_io.h"

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "scene/image_decoder.h"
#include "scene/scene_error.h"

namespace rf {
namespace {

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

using DecodeFn = bool (*)(const std::string&, uint64_t, DecodedImage&, std::string&);

// The decoder (image_decoder.h): one linked into the program (the fuzz target's), else the
// module, loaded once: $RAYFILM_IMAGE_MODULE, else beside the library or program holding this
// code, else where the build put it.
DecodeFn decoder(std::string& why) {
  static std::string failure;
  static const DecodeFn fn = []() -> DecodeFn {
    if (auto linked = reinterpret_cast<DecodeFn>(dlsym(RTLD_DEFAULT, "rf_decode_image_v1"))) return linked;
    std::vector<std::string> tries;
    if (const char* env = std::getenv("RAYFILM_IMAGE_MODULE"); env && *env) tries.push_back(env);
    // beside the library this code is in (the Python package's extension module), then the program
    Dl_info self{};
    if (dladdr(reinterpret_cast<void*>(&read_image), &self) != 0 && self.dli_fname) {
      const std::string lib = self.dli_fname;
      if (lib.find('/') != std::string::npos) tries.push_back(lib.substr(0, lib.find_last_of('/')) + "/librayfilm_images.so");
    }
    char exe[4096];
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
      std::string dir(exe, static_cast<size_t>(n));
      dir = dir.substr(0, dir.find_last_of('/'));
      tries.push_back(dir + "/librayfilm_images.so");
      tries.push_back(dir + "/../lib/rayfilm/librayfilm_images.so");
    }
#ifdef RF_IMAGE_MODULE_PATH
    tries.push_back(RF_IMAGE_MODULE_PATH);
#endif
    for (const std::string& t : tries) {
      void* h = dlopen(t.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!h) {
        if (failure.empty()) failure = dlerror();
        continue;
      }
      if (auto f = reinterpret_cast<DecodeFn>(dlsym(h, "rf_decode_image_v1"))) return f;
      failure = t + " has no rf_decode_image_v1";
    }
    if (failure.empty()) failure = "librayfilm_images.so not found";
    return nullptr;
  }();
  why = failure;
  return fn;
}

}  // namespace

Image read_image(const std::string& path, const std::string& where, bool raw) {
  const std::string at = (where.empty() ? "" : where + ": ") + "image " + path;
  struct stat sb;
  if (stat(path.c_str(), &sb) != 0) throw SceneError(at + " does not exist");
  if (S_ISDIR(sb.st_mode)) throw SceneError(at + " is a directory");
  if (!S_ISREG(sb.st_mode)) throw SceneError(at + ": not a regular file (a FIFO, socket or device)");
  std::string why;
  const DecodeFn decode = decoder(why);
  if (!decode) throw SceneError(at + ": rayfilm's image module could not be loaded (" + why + ")");
  DecodedImage d;
  std::string error;
  if (!decode(path, static_cast<uint64_t>(sb.st_size), d, error)) throw SceneError(at + ": " + error);
  const bool encoded = !d.floating && !raw;  // 8- and 16-bit: sRGB unless raw
  Image img;
  img.width = d.width;
  img.height = d.height;
  img.rgb = std::move(d.rgb);
  for (size_t i = 0; i < img.rgb.size(); ++i) {
    float v = img.rgb[i];
    if (!std::isfinite(v))
      throw SceneError(at + ": texel (" + std::to_string(i / 3 % d.width) + ", " + std::to_string(i / 3 / d.width) +
                       ") is not finite");
    if (v < 0.0f) {
      ++img.clamped_texels;
      v = 0.0f;
    }
    img.rgb[i] = encoded ? srgb_to_linear(v) : v;
  }
  return img;
}

}  // namespace rf
