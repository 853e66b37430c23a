// spectrum.h: <spectrum> values as Mitsuba's RGB variants see them (Properties::get_texture
// and spectrum_list_to_srgb in Mitsuba 3): a constant is a grey, except on an emitter, where
// it is that constant times the sRGB of the flat spectrum (a purple-ish white, so that RGB and
// spectral renders agree); wavelength:value pairs are integrated against the CIE 1931
// matching functions (times D65 except for emitters) and converted to linear sRGB, clamped to
// [0, 1] for reflectances and to >= 0 otherwise.
#pragma once
#include <string>
#include <vector>

#include "shared/rf_platform.h"

namespace rf::mitsuba {

enum class SpectrumUse {
  Reflectance,  // bounded: albedos, reflectances, transmittances
  Unbounded,    // unbounded, reflectance-like: eta and k of conductors
  Emission,     // radiance, intensity, irradiance
};

float3 xyz_to_srgb(double x, double y, double z);

// wavelengths (nm, increasing) with their values; throws std::invalid_argument if malformed.
float3 spectrum_list_to_rgb(const std::vector<double>& wavelengths, const std::vector<double>& values, SpectrumUse use);

// A <spectrum> value attribute: "0.5" or "400:0.1, 500:0.2, ...". Throws std::invalid_argument.
float3 spectrum_value_to_rgb(const std::string& value, SpectrumUse use);

// A spectrum file (Mitsuba's .spd: "wavelength value" per line, # comments). Throws
// std::invalid_argument.
float3 spectrum_file_to_rgb(const std::string& path, SpectrumUse use);

}  // namespace rf::mitsuba
