#include "scene/mitsuba/spectrum.h"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

namespace rf::mitsuba {
namespace {

#include "scene/mitsuba/cie_tables.inc"

constexpr double kCieMin = 360.0, kCieMax = 830.0;
// The largest value a spectrum may hold: as an emission's RGB (builder.cpp), so that its
// integral over the CIE tables stays finite in double and a few records' sums in float.
constexpr double kMaxSpectrumValue = 1e30;
constexpr uint64_t kMaxSpectrumFileBytes = uint64_t{16} << 20;
constexpr size_t kMaxSpectrumSamples = 100000;

// Mitsuba's cie1931_xyz() and cie_d65(): the tables interpolated linearly.
double table_at(const float* t, double w) {
  if (w < kCieMin || w > kCieMax) return 0.0;
  double x = (w - kCieMin) * ((kCieSamples - 1) / (kCieMax - kCieMin));
  int i0 = static_cast<int>(x);
  if (i0 > kCieSamples - 2) i0 = kCieSamples - 2;
  double f = x - i0;
  return t[i0] * (1.0 - f) + t[i0 + 1] * f;
}

// A number as a whole word ("0.5abc", "1e999", "nan" are not), with a leading '+' allowed.
bool number(std::string_view w, double* v) {
  if (!w.empty() && w[0] == '+') w.remove_prefix(1);
  if (w.empty()) return false;
  const std::from_chars_result r = std::from_chars(w.data(), w.data() + w.size(), *v);
  return r.ec == std::errc() && r.ptr == w.data() + w.size() && std::isfinite(*v);
}

// The words of `s` separated by any of `seps`.
std::vector<std::string_view> words(std::string_view s, const char* seps) {
  std::vector<std::string_view> out;
  size_t at = 0;
  while (at < s.size()) {
    at = s.find_first_not_of(seps, at);
    if (at == std::string_view::npos) break;
    const size_t end = std::min(s.size(), s.find_first_of(seps, at));
    out.push_back(s.substr(at, end - at));
    at = end;
  }
  return out;
}

std::string text(std::string_view w) { return w.size() > 40 ? std::string(w.substr(0, 37)) + "..." : std::string(w); }

}  // namespace

float3 xyz_to_srgb(double x, double y, double z) {
  return {static_cast<float>(3.240479 * x - 1.537150 * y - 0.498535 * z),
          static_cast<float>(-0.969256 * x + 1.875991 * y + 0.041556 * z),
          static_cast<float>(0.055648 * x - 0.204043 * y + 1.057311 * z)};
}

float3 spectrum_list_to_rgb(const std::vector<double>& wl, const std::vector<double>& val, SpectrumUse use) {
  // Mitsuba's Properties::Spectrum: at least two entries, wavelengths increasing; values no
  // reflectance, radiance or index of refraction can have (negative) are refused as <rgb>'s are.
  if (wl.size() != val.size()) throw std::invalid_argument("a spectrum needs wavelength:value pairs");
  if (wl.size() < 2)
    throw std::invalid_argument("a spectrum of wavelength:value pairs needs at least two (Mitsuba's rule)");
  for (size_t i = 0; i < wl.size(); ++i) {
    if (!std::isfinite(wl[i]) || !std::isfinite(val[i])) throw std::invalid_argument("a spectrum value is not finite");
    if (!(wl[i] > 0)) throw std::invalid_argument("a wavelength must be positive (nanometres)");
    if (val[i] < 0) throw std::invalid_argument("a spectrum value must not be negative");
    if (val[i] > kMaxSpectrumValue) throw std::invalid_argument("a spectrum value is beyond 1e30");
    if (i > 0 && !(wl[i] > wl[i - 1])) throw std::invalid_argument("the wavelengths of a spectrum must increase");
  }
  if (wl.back() < kCieMin || wl.front() > kCieMax)
    throw std::invalid_argument("the spectrum lies outside the visible range (360 to 830 nm): it would be black");
  const bool d65 = use != SpectrumUse::Emission;
  // Mitsuba's spectrum_list_to_srgb: 1000 steps over the CIE range, the list interpolated
  // linearly between its wavelengths and zero outside them.
  const int steps = 1000;
  double X = 0, Y = 0, Z = 0;
  size_t k = 0;  // the list's interval of w: w only grows, so k does too (linear in steps + pairs)
  for (int i = 0; i < steps; ++i) {
    double w = kCieMin + (static_cast<double>(i) / (steps - 1)) * (kCieMax - kCieMin);
    if (w < wl.front() || w > wl.back()) continue;
    while (k + 2 < wl.size() && wl[k + 1] <= w) ++k;
    double v = ((w - wl[k + 1]) * val[k] + (wl[k] - w) * val[k + 1]) / (wl[k] - wl[k + 1]);
    double weight = v * (d65 ? table_at(kCieD65, w) : 1.0);
    X += table_at(kCieX, w) * weight;
    Y += table_at(kCieY, w) * weight;
    Z += table_at(kCieZ, w) * weight;
  }
  if (X == 0 && Y == 0 && Z == 0 && *std::max_element(val.begin(), val.end()) > 0)
    throw std::invalid_argument("the spectrum falls between the 0.47 nm steps of its integration: it would be black");
  double norm = (kCieMax - kCieMin) * kCieYNormalization / steps;
  float3 rgb = xyz_to_srgb(X * norm, Y * norm, Z * norm);
  auto clampf = [&](float c) {
    c = std::fmax(c, 0.0f);
    return use == SpectrumUse::Reflectance ? std::fmin(c, 1.0f) : c;
  };
  return {clampf(rgb.x), clampf(rgb.y), clampf(rgb.z)};
}

float3 spectrum_value_to_rgb(const std::string& value, SpectrumUse use) {
  const std::vector<std::string_view> items = words(value, ", \t\r\n");
  if (items.size() == 1 && items[0].find(':') == std::string_view::npos) {
    double v = 0;
    if (!number(items[0], &v))
      throw std::invalid_argument("'" + text(value) + "' is not a spectrum (a number, or wavelength:value pairs)");
    if (v < 0) throw std::invalid_argument("a spectrum value must not be negative");
    if (v > kMaxSpectrumValue) throw std::invalid_argument("a spectrum value is beyond 1e30");
    if (use == SpectrumUse::Emission) {
      float3 w = xyz_to_srgb(1.0, 1.0, 1.0);
      return {static_cast<float>(v * w.x), static_cast<float>(v * w.y), static_cast<float>(v * w.z)};
    }
    float c = static_cast<float>(v);
    return {c, c, c};
  }
  if (items.empty()) throw std::invalid_argument("an empty spectrum");
  std::vector<double> wl, val;
  for (std::string_view item : items) {
    const size_t colon = item.find(':');
    double a = 0, b = 0;
    if (colon == std::string_view::npos || !number(item.substr(0, colon), &a) || !number(item.substr(colon + 1), &b))
      throw std::invalid_argument("'" + text(item) + "' is not a wavelength:value pair");
    wl.push_back(a);
    val.push_back(b);
  }
  return spectrum_list_to_rgb(wl, val, use);
}

float3 spectrum_file_to_rgb(const std::string& path, SpectrumUse use) {
  struct stat sb;
  if (stat(path.c_str(), &sb) != 0 || !S_ISREG(sb.st_mode))
    throw std::invalid_argument("spectrum file " + path + " is not a regular file");
  if (static_cast<uint64_t>(sb.st_size) > kMaxSpectrumFileBytes)
    throw std::invalid_argument("spectrum file " + path + " is larger than 16 MiB");
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("spectrum file " + path + " cannot be read");
  std::vector<double> wl, val;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    const std::vector<std::string_view> w = words(line, " \t\r,");
    if (w.empty()) continue;
    double a = 0, b = 0;
    if (w.size() != 2 || !number(w[0], &a) || !number(w[1], &b))
      throw std::invalid_argument(path + ":" + std::to_string(n) + ": expected 'wavelength value', not '" + text(line) +
                                  "'");
    wl.push_back(a);
    val.push_back(b);
    if (wl.size() > kMaxSpectrumSamples) throw std::invalid_argument(path + ": more than 100000 samples");
  }
  try {
    return spectrum_list_to_rgb(wl, val, use);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace rf::mitsuba
