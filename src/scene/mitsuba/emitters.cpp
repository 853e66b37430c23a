// emitters.cpp: <emitter> plugins: area (attached to a shape), point, spot, directional,
// constant and envmap.
#include <cmath>
#include <functional>
#include <map>

#include "scene/image_io.h"
#include "scene/mitsuba/builder.h"
#include "shared/rf_math.h"

namespace rf::mitsuba {
namespace {

using EmitterParser = std::function<void(Builder&, Object&)>;

void parse_point_or_spot(Builder& b, Object& e) {
  PointLightDesc pl;
  Property* pos = e.type == "point" ? e.find("position", {"point"}) : nullptr;
  Mat4 m = e.get_transform("to_world").m;
  if (pos && e.has("to_world")) e.fail("give position or to_world, not both");
  pl.position = pos ? pos->vec : xform_point(m, {0, 0, 0});
  if (!std::isfinite(pl.position.x) || !std::isfinite(pl.position.y) || !std::isfinite(pl.position.z))
    e.fail("to_world puts the light beyond float range");
  pl.intensity = b.color(e, "intensity", {1, 1, 1}, SpectrumUse::Emission);
  if (e.type == "spot") {
    if (b.texture_child(e, "texture")) e.fail("a spot light projecting a texture is not supported");
    const float3 axis = xform_vector(m, {0, 0, 1});
    if (!(dot(axis, axis) > 0) || !std::isfinite(dot(axis, axis)))
      e.fail("to_world gives the spot light no direction (a scale of 0 along its axis?)");
    pl.axis = normalize(axis);
    pl.cutoff_degrees = e.get_float("cutoff_angle", 20.0f);
    pl.beam_degrees = e.get_float("beam_width", pl.cutoff_degrees * 0.75f);
    if (!(pl.cutoff_degrees > 0 && pl.cutoff_degrees < 90)) e.fail("cutoff_angle must be between 0 and 90 degrees");
    if (!(pl.beam_degrees > 0 && pl.beam_degrees <= pl.cutoff_degrees))
      e.fail("beam_width must be between 0 and cutoff_angle");
  }
  b.scene().point_lights.push_back(pl);
}

void parse_directional(Builder& b, Object& e) {
  DirectionalLightDesc dl;
  Property* dp = e.find("direction", {"vector"});
  Mat4 m = e.get_transform("to_world").m;
  if (dp && e.has("to_world")) e.fail("give direction or to_world, not both");
  dl.direction = dp ? dp->vec : xform_vector(m, {0, 0, 1});
  if (!(dot(dl.direction, dl.direction) > 0)) e.fail("the direction is zero");
  dl.irradiance = b.color(e, "irradiance", {1, 1, 1}, SpectrumUse::Emission);
  b.scene().directional_lights.push_back(dl);
}

void parse_environment(Builder& b, Object& e) {
  EnvironmentDesc& env = b.scene().environment;
  if (env.present) e.fail("more than one environment emitter (constant or envmap)");
  env.present = true;
  if (e.type == "constant") {
    env.radiance = b.color(e, "radiance", {1, 1, 1}, SpectrumUse::Emission);
    return;
  }
  std::string fn = e.get_string("filename", "");
  if (fn.empty()) e.fail("missing parameter 'filename'");
  Image img = read_image(b.input(fn, e, "an environment map"), b.where(e), false);
  b.count_texels(e, static_cast<uint64_t>(img.width) * static_cast<uint64_t>(img.height));
  if (img.width < 2 || img.height < 3) e.fail("the environment map must be at least 2x3 pixels");
  if (img.clamped_texels > 0)
    b.warn(b.where(e) + ": <emitter type=\"envmap\">: " + std::to_string(img.clamped_texels) +
           " negative texel values of " + fn + " read as 0");
  TextureDesc td;
  td.width = img.width;
  td.height = img.height;
  td.texels = std::move(img.rgb);
  b.scene().textures.push_back(std::move(td));
  env.texture = static_cast<int>(b.scene().textures.size()) - 1;
  float sc = e.get_float("scale", 1.0f);
  if (!(sc >= 0.0f)) e.fail("scale must not be negative");
  env.radiance = {sc, sc, sc};
  e.accept({"mis_compensation"});  // a different sampling density, the same image
  Mat4 m = e.get_transform("to_world").m;
  // to_world must be a rotation: its transpose maps world directions into the map's frame
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += m[4 * k + r] * m[4 * k + c];
      if (std::fabs(d - (r == c ? 1.0 : 0.0)) > 1e-3) e.fail("to_world of an envmap must be a rotation");
      env.to_local[3 * r + c] = static_cast<float>(m[4 * c + r]);
    }
}

const std::map<std::string, EmitterParser>& emitter_parsers() {
  static const std::map<std::string, EmitterParser> t = {{"point", parse_point_or_spot},
                                                         {"spot", parse_point_or_spot},
                                                         {"directional", parse_directional},
                                                         {"constant", parse_environment},
                                                         {"envmap", parse_environment}};
  return t;
}

}  // namespace

void Builder::emitter(Object& e) {
  auto p = emitter_parsers().find(e.type);
  if (p == emitter_parsers().end())
    e.fail("unsupported emitter (supported: area in a shape, point, spot, directional, constant, envmap)");
  e.check_children({"texture"});
  e.accept({"sampling_weight"});  // how often NEE picks it: a different density, the same image
  p->second(*this, e);
  e.check_used();
}

void Builder::area_emitter(Object& e, Mesh& mesh) {
  if (e.type != "area") e.fail("only area emitters can be attached to a shape");
  e.check_children({"texture"});
  e.accept({"sampling_weight"});
  mesh.emission = color(e, "radiance", {1, 1, 1}, SpectrumUse::Emission, &mesh.emission_texture);
  if (mesh.emission_texture >= 0) mesh.emission = {1, 1, 1};
  e.check_used();
}

}  // namespace rf::mitsuba
