// Fuzz target: the spectrum readers (scene/mitsuba/spectrum.h): a <spectrum> value attribute
// ("0.5", "400:0.1, 500:0.2") and a spectrum file ("wavelength value" lines, # comments), each
// reduced to RGB for every use (a reflectance, an index of refraction, an emission). A refusal
// is an std::invalid_argument; an accepted spectrum must give finite, non-negative RGB (and a
// reflectance of wavelength:value pairs at most 1: Mitsuba clamps it; a constant is taken as it
// is), which is checked here: a wrong value is a finding, not only a crash.
#include <cmath>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "fuzz_common.h"
#include "scene/mitsuba/spectrum.h"

namespace {

void check(float3 c, rf::mitsuba::SpectrumUse use, bool pairs) {
  for (float v : {c.x, c.y, c.z}) {
    if (!std::isfinite(v) || v < 0.0f) std::abort();
    if (pairs && use == rf::mitsuba::SpectrumUse::Reflectance && v > 1.0f) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using rf::mitsuba::SpectrumUse;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string path = rf_fuzz::write_file("s.spd", data, size);
  for (SpectrumUse use : {SpectrumUse::Reflectance, SpectrumUse::Unbounded, SpectrumUse::Emission}) {
    try {
      check(rf::mitsuba::spectrum_value_to_rgb(text, use), use, text.find(':') != std::string::npos);
    } catch (const std::invalid_argument&) {
    }
    try {
      check(rf::mitsuba::spectrum_file_to_rgb(path, use), use, true);
    } catch (const std::invalid_argument&) {
    }
  }
  return 0;
}
