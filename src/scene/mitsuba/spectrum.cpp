#include "scene/mitsuba/spectrum.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rf::mitsuba {
namespace {

#include "scene/mitsuba/cie_tables.inc"

constexpr double kCieMin = 360.0, kCieMax = 830.0;

// Mitsuba's cie1931_xyz() and cie_d65(): the tables interpolated linearly.
double table_at(const float* t, double w) {
  if (w < kCieMin || w > kCieMax) return 0.0;
  double x = (w - kCieMin) * ((kCieSamples - 1) / (kCieMax - kCieMin));
  int i0 = static_cast<int>(x);
  if (i0 > kCieSamples - 2) i0 = kCieSamples - 2;
  double f = x - i0;
  return t[i0] * (1.0 - f) + t[i0 + 1] * f;
}

std::vector<double> numbers(const std::string& s) {
  std::vector<double> v;
  std::istringstream in(s);
  double x;
  while (in >> x) v.push_back(x);
  return v;
}

}  // namespace

float3 xyz_to_srgb(double x, double y, double z) {
  return {static_cast<float>(3.240479 * x - 1.537150 * y - 0.498535 * z),
          static_cast<float>(-0.969256 * x + 1.875991 * y + 0.041556 * z),
          static_cast<float>(0.055648 * x - 0.204043 * y + 1.057311 * z)};
}

float3 spectrum_list_to_rgb(const std::vector<double>& wl, const std::vector<double>& val, SpectrumUse use) {
  if (wl.empty() || wl.size() != val.size()) throw std::invalid_argument("a spectrum needs wavelength:value pairs");
  for (size_t i = 0; i < wl.size(); ++i) {
    if (!std::isfinite(wl[i]) || !std::isfinite(val[i])) throw std::invalid_argument("a spectrum value is not finite");
    if (i > 0 && !(wl[i] > wl[i - 1])) throw std::invalid_argument("the wavelengths of a spectrum must increase");
  }
  const bool d65 = use != SpectrumUse::Emission;
  // Mitsuba's spectrum_list_to_srgb: 1000 steps over the CIE range, the list interpolated
  // linearly between its wavelengths and zero outside them.
  const int steps = 1000;
  double X = 0, Y = 0, Z = 0;
  for (int i = 0; i < steps; ++i) {
    double w = kCieMin + (static_cast<double>(i) / (steps - 1)) * (kCieMax - kCieMin);
    if (w < wl.front() || w > wl.back()) continue;
    size_t k = 0;
    while (k + 2 < wl.size() && wl[k + 1] <= w) ++k;
    double v = wl.size() == 1 ? val[0] : ((w - wl[k + 1]) * val[k] + (wl[k] - w) * val[k + 1]) / (wl[k] - wl[k + 1]);
    double weight = v * (d65 ? table_at(kCieD65, w) : 1.0);
    X += table_at(kCieX, w) * weight;
    Y += table_at(kCieY, w) * weight;
    Z += table_at(kCieZ, w) * weight;
  }
  double norm = (kCieMax - kCieMin) * kCieYNormalization / steps;
  float3 rgb = xyz_to_srgb(X * norm, Y * norm, Z * norm);
  auto clampf = [&](float c) {
    c = std::fmax(c, 0.0f);
    return use == SpectrumUse::Reflectance ? std::fmin(c, 1.0f) : c;
  };
  return {clampf(rgb.x), clampf(rgb.y), clampf(rgb.z)};
}

float3 spectrum_value_to_rgb(const std::string& value, SpectrumUse use) {
  if (value.find(':') == std::string::npos) {
    std::vector<double> v = numbers(value);
    if (v.size() != 1 || !std::isfinite(v[0]))
      throw std::invalid_argument("'" + value + "' is not a spectrum (a number, or wavelength:value pairs)");
    if (use == SpectrumUse::Emission) {
      float3 w = xyz_to_srgb(1.0, 1.0, 1.0);
      return {static_cast<float>(v[0] * w.x), static_cast<float>(v[0] * w.y), static_cast<float>(v[0] * w.z)};
    }
    float c = static_cast<float>(v[0]);
    return {c, c, c};
  }
  std::vector<double> wl, val;
  std::string item;
  std::istringstream in(value);
  while (std::getline(in, item, ',')) {
    size_t colon = item.find(':');
    std::vector<double> a = numbers(colon == std::string::npos ? item : item.substr(0, colon));
    std::vector<double> b = colon == std::string::npos ? std::vector<double>{} : numbers(item.substr(colon + 1));
    if (a.size() != 1 || b.size() != 1) throw std::invalid_argument("'" + item + "' is not a wavelength:value pair");
    wl.push_back(a[0]);
    val.push_back(b[0]);
  }
  return spectrum_list_to_rgb(wl, val, use);
}

float3 spectrum_file_to_rgb(const std::string& path, SpectrumUse use) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("spectrum file " + path + " cannot be read");
  std::vector<double> wl, val;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::vector<double> v = numbers(line);
    if (v.empty()) continue;
    if (v.size() != 2) throw std::invalid_argument(path + ":" + std::to_string(n) + ": expected 'wavelength value'");
    wl.push_back(v[0]);
    val.push_back(v[1]);
    if (wl.size() > 100000) throw std::invalid_argument(path + ": too many samples");
  }
  return spectrum_list_to_rgb(wl, val, use);
}

}  // namespace rf::mitsuba
