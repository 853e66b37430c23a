#include "scene/mitsuba/builder.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace rf::mitsuba {

// The largest emission a scene may give (float sums of a few records overflow near 3.4e38).
constexpr float kMaxEmission = 1e30f;

float3 Builder::color(Object& o, const std::string& name, float3 def, SpectrumUse use, int* tex) {
  Property* p = o.find(name, {"rgb", "spectrum", "float"});
  if (ObjectPtr t = texture_child(o, name)) {
    if (!tex) t->fail("'" + name + "' cannot be a texture here; give it as <rgb> or <spectrum>");
    if (p) t->fail("'" + name + "' is given twice");
    *tex = texture(t);
    return def;
  }
  if (!p) return def;
  float3 c;
  if (p->kind == "float") {
    float v = parse_number(p->file, p->line, p->value);
    c = {v, v, v};
  } else if (p->kind == "rgb") {
    c = parse_vec3(p->file, p->line, p->value);
  } else {
    try {
      c = p->kind == "spectrum_file" ? spectrum_file_to_rgb(p->value, use) : spectrum_value_to_rgb(p->value, use);
    } catch (const std::invalid_argument& e) {
      o.fail_at(*p, "parameter '" + name + "': " + e.what());
    }
  }
  if (c.x < 0 || c.y < 0 || c.z < 0) o.fail_at(*p, "parameter '" + name + "' must not be negative");
  // An emission near FLT_MAX overflows the film's float sums to infinity after a few records.
  if (use == SpectrumUse::Emission && (c.x > kMaxEmission || c.y > kMaxEmission || c.z > kMaxEmission))
    o.fail_at(*p, "parameter '" + name + "' is beyond 1e30: the image's float sums could not hold it");
  if (use == SpectrumUse::Reflectance && (c.x > 1 || c.y > 1 || c.z > 1)) {
    if (p->kind == "rgb")
      o.fail_at(*p, "parameter '" + name + "' is a reflectance: its values must be between 0 and 1 (as in Mitsuba)");
    // Mitsuba takes a <float> or a constant <spectrum> above 1 as it is: so does rayfilm, saying so
    // where it is a BSDF's (a texture's colours mean what their user makes of them)
    if (o.tag != "texture")
      warn(p->file + ":" + std::to_string(p->line) + ": <" + o.tag + " type=\"" + o.type + "\">: reflectance '" + name +
           "' above 1 (" + p->value + "): the surface gives back more light than it receives");
  }
  return c;
}

float Builder::scalar(Object& o, const std::string& name, float def, int* tex) {
  Property* p = o.find(name, {"float", "integer", "rgb", "spectrum"});
  if (ObjectPtr t = texture_child(o, name)) {
    if (p) t->fail("'" + name + "' is given twice");
    *tex = texture(t);
    // Mitsuba 3.9.1's checkerboard, read as one number (eval_1), gives color0 where the uv
    // parities differ, the other way round from its color (eval): a copy with the colors
    // swapped renders such a scene as Mitsuba does (docs/materials.md, "Textures").
    const TextureDesc& td = m_scene.textures[*tex];
    if (td.type == RF_TEX_CHECKER) {
      auto it = m_scalar_checkerboards.find(*tex);
      if (it == m_scalar_checkerboards.end()) {
        TextureDesc swapped = td;
        std::swap(swapped.color0, swapped.color1);
        m_scene.textures.push_back(swapped);
        it = m_scalar_checkerboards.emplace(*tex, static_cast<int>(m_scene.textures.size()) - 1).first;
      }
      *tex = it->second;
    }
    return def;
  }
  if (!p) return def;
  if (p->kind == "float" || p->kind == "integer") return parse_number(p->file, p->line, p->value);
  float3 c = p->kind == "rgb" ? parse_vec3(p->file, p->line, p->value) : float3{};
  if (p->kind != "rgb") {
    try {
      c = p->kind == "spectrum_file" ? spectrum_file_to_rgb(p->value, SpectrumUse::Reflectance)
                                     : spectrum_value_to_rgb(p->value, SpectrumUse::Reflectance);
    } catch (const std::invalid_argument& e) {
      o.fail_at(*p, "parameter '" + name + "': " + e.what());
    }
  }
  return 0.212671f * c.x + 0.715160f * c.y + 0.072169f * c.z;  // Mitsuba's luminance()
}

void Builder::build() {
  // Definitions are built where something uses them; what nothing uses is skipped (with a
  // word, once each), as Mitsuba would not need it either.
  auto skipped = [&](const Object& o) {
    warn(where(o) + ": <" + o.tag + " type=\"" + o.type + "\"" + (o.id.empty() ? "" : " id=\"" + o.id + "\"") +
         ">: skipped, nothing refers to it");
  };
  std::vector<ObjectPtr> sensors;
  for (auto& o : m_doc.top) {
    const std::string& t = o->tag;
    if (t == "shape") {
      if (o->type == "shapegroup") {
        if (o->references == 0) skipped(*o);  // its shapes are built by the instances that use it
        continue;
      }
      shape(*o);
    } else if (t == "emitter") {
      if (o->type == "area") {
        // built by the shape that refers to it
        if (o->references == 0) o->fail("an area emitter must be nested in a <shape> or referenced by one");
        continue;
      }
      if (o->references > 0) o->fail("only area emitters can be attached to a shape");
      emitter(*o);
    } else if (t == "sensor") {
      sensors.push_back(o);
    } else if (t == "integrator") {
      if (m_have_integrator) o->fail("more than one <integrator>");
      m_have_integrator = true;
      integrator(*o);
    } else if (t == "bsdf" || t == "texture" || t == "medium" || t == "phase" || t == "volume" || t == "film" ||
               t == "sampler" || t == "rfilter") {
      if (o->references == 0) skipped(*o);
    }
  }
  if (sensors.empty()) throw SceneError(m_doc.main_file + ": the scene has no <sensor>; rayfilm needs a camera");
  sensor(*sensors[0]);
  for (size_t i = 1; i < sensors.size(); ++i)
    warn(where(*sensors[i]) + ": <sensor type=\"" + sensors[i]->type +
         "\">: skipped, rayfilm renders the first sensor");
  if (m_scene.meshes.empty()) throw SceneError(m_doc.main_file + ": the scene has no shapes");
  // Mitsuba renders such a scene black without a word; the image is certain before it renders.
  if (!emits_light(m_scene))
    warn(m_doc.main_file + ": nothing in the scene emits light (no emitter, or each at zero): the image is black");
  if (m_scene.materials.empty()) m_scene.materials.push_back(MaterialDesc{});
}

}  // namespace rf::mitsuba
