// bsdfs.cpp: <bsdf> plugins. Each parser fills a MaterialDesc from Mitsuba's parameters;
// wrappers (twosided, mask, bumpmap, normalmap, blendbsdf) parse their nested BSDFs through
// Builder::bsdf().
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "scene/mitsuba/builder.h"
#include "shared/rf_bsdf.h"

namespace rf::mitsuba {
namespace {

using BsdfParser = std::function<void(Builder&, Object&, MaterialDesc&)>;

// Indices of refraction of Mitsuba's named dielectrics (its `ior` presets, at 589 nm).
const std::map<std::string, float>& ior_presets() {
  static const std::map<std::string, float> m = {
      {"vacuum", 1.0f},      {"helium", 1.00004f},         {"hydrogen", 1.00013f},
      {"air", 1.00028f},     {"carbon dioxide", 1.00045f}, {"water", 1.3330f},
      {"acetone", 1.36f},    {"ethanol", 1.361f},          {"carbon tetrachloride", 1.461f},
      {"glycerol", 1.4729f}, {"benzene", 1.501f},          {"silicone oil", 1.52045f},
      {"bromine", 1.661f},   {"water ice", 1.31f},         {"fused quartz", 1.458f},
      {"pyrex", 1.470f},     {"acrylic glass", 1.49f},     {"polypropylene", 1.49f},
      {"bk7", 1.5046f},      {"sodium chloride", 1.544f},  {"amber", 1.55f},
      {"pet", 1.5750f},      {"diamond", 2.419f}};
  return m;
}

// Index of refraction: a number or one of Mitsuba's named dielectrics.
float get_ior(Object& b, const std::string& name, float def) {
  Property* p = b.find(name, {"float", "string"});
  if (!p) return def;
  if (p->kind == "float") return parse_number(p->file, p->line, p->value);
  auto it = ior_presets().find(p->value);
  if (it == ior_presets().end()) b.fail_at(*p, "unknown index of refraction '" + p->value + "'");
  return it->second;
}

// Mitsuba's defaults: bk7 glass (1.5046) for dielectrics, polypropylene (1.49) for plastics.
float relative_ior(Object& b, float int_default = 1.5046f) {
  float int_ior = get_ior(b, "int_ior", int_default), ext_ior = get_ior(b, "ext_ior", 1.000277f);
  if (!(int_ior > 0 && ext_ior > 0)) b.fail("indices of refraction must be positive");
  if (int_ior == ext_ior) b.fail("int_ior and ext_ior are equal: the interface would be invisible");
  return int_ior / ext_ior;
}

// Microfacet parameters: distribution (Mitsuba's default beckmann), alpha or alpha_u/alpha_v.
void roughness(Object& b, MaterialDesc& md, bool anisotropic_ok) {
  std::string dist = b.get_string("distribution", "beckmann");
  if (dist == "ggx")
    md.distribution = RF_DIST_GGX;
  else if (dist == "beckmann")
    md.distribution = RF_DIST_BECKMANN;
  else
    b.fail("unknown microfacet distribution '" + dist + "' (ggx, beckmann)");
  b.get_bool("sample_visible", true);  // either way the same image
  bool has_uv = b.has("alpha_u") || b.has("alpha_v");
  if (has_uv) {
    if (!anisotropic_ok) b.fail("anisotropic roughness (alpha_u, alpha_v) is not supported by " + b.type);
    if (b.has("alpha")) b.fail("give alpha or alpha_u and alpha_v, not both");
    if (!b.has("alpha_u") || !b.has("alpha_v")) b.fail("give both alpha_u and alpha_v");
    md.alpha_u = b.get_float("alpha_u", 0.1f);
    md.alpha_v = b.get_float("alpha_v", 0.1f);
  } else {
    md.alpha_u = md.alpha_v = b.get_float("alpha", 0.1f);
  }
  if (!(md.alpha_u > 0.0f && md.alpha_u <= 1.0f && md.alpha_v > 0.0f && md.alpha_v <= 1.0f))
    b.fail("roughness must be in (0, 1]");
}

// Conductor optics: a named metal, "none" (a perfect mirror, Mitsuba's default), or eta and k.
void conductor_optics(Builder& bl, Object& b, MaterialDesc& md) {
  bool has_eta = b.has("eta"), has_k = b.has("k");
  std::string mat = b.get_string("material", has_eta || has_k ? "" : "none");
  if (!mat.empty() && (has_eta || has_k)) b.fail("give material or eta and k, not both");
  if (mat.empty()) {
    if (!(has_eta && has_k)) b.fail("give both eta and k");
    md.eta = bl.color(b, "eta", {0, 0, 0}, SpectrumUse::Unbounded);
    md.k = bl.color(b, "k", {1, 1, 1}, SpectrumUse::Unbounded);
  } else if (mat == "none") {
    md.eta = {0, 0, 0};
    md.k = {1, 1, 1};
  } else {
    struct Metal {
      const char* name;
      float3 eta, k;
    };
    static const Metal metals[] = {
#include "scene/metals.inc"
    };
    const Metal* found = nullptr;
    for (const Metal& m : metals)
      if (mat == m.name) found = &m;
    if (!found) b.fail("unknown conductor material '" + mat + "'");
    md.eta = found->eta;
    md.k = found->k;
  }
  md.albedo = bl.color(b, "specular_reflectance", {1, 1, 1}, SpectrumUse::Reflectance);
}

void parse_diffuse(Builder& bl, Object& b, MaterialDesc& md) {
  b.check_children({"texture"});
  md.type = RF_MAT_DIFFUSE;
  md.albedo = bl.color(b, "reflectance", {0.5f, 0.5f, 0.5f}, SpectrumUse::Reflectance, &md.texture);
}

void parse_dielectric(Builder& bl, Object& b, MaterialDesc& md) {
  b.check_children({});
  md.type = b.type == "dielectric" ? RF_MAT_GLASS
                                   : (b.type == "thindielectric" ? RF_MAT_THIN_DIELECTRIC : RF_MAT_ROUGH_DIELECTRIC);
  md.ior = relative_ior(b);
  md.albedo = bl.color(b, "specular_reflectance", {1, 1, 1}, SpectrumUse::Reflectance);
  md.spec = bl.color(b, "specular_transmittance", {1, 1, 1}, SpectrumUse::Reflectance);
  if (md.type == RF_MAT_ROUGH_DIELECTRIC) roughness(b, md, true);
}

void parse_conductor(Builder& bl, Object& b, MaterialDesc& md) {
  b.check_children({});
  md.type = b.type == "conductor" ? RF_MAT_MIRROR : RF_MAT_ROUGH_CONDUCTOR;
  if (md.type == RF_MAT_ROUGH_CONDUCTOR) roughness(b, md, true);
  conductor_optics(bl, b, md);
}

void parse_plastic(Builder& bl, Object& b, MaterialDesc& md) {
  b.check_children({"texture"});
  md.type = b.type == "plastic" ? RF_MAT_PLASTIC : RF_MAT_ROUGH_PLASTIC;
  md.ior = relative_ior(b, 1.49f);
  md.albedo = bl.color(b, "diffuse_reflectance", {0.5f, 0.5f, 0.5f}, SpectrumUse::Reflectance, &md.texture);
  md.spec = bl.color(b, "specular_reflectance", {1, 1, 1}, SpectrumUse::Reflectance);
  md.nonlinear = b.get_bool("nonlinear", false);
  if (md.type == RF_MAT_ROUGH_PLASTIC) roughness(b, md, false);
}

// Mitsuba's `principled` (rf_bsdf_principled.h, docs/materials.md): every parameter a number
// or a texture (of which it takes the luminance), but eta, specular and the sampling rates.
// A principled parameter that may be a texture (its luminance, Scene::textures index in
// p.textures[slot]); a constant must lie in [0, hi].
float principled_weight(Builder& bl, Object& b, MaterialDesc::Principled& p, int slot, const char* name, float def,
                        float hi = 1.0f) {
  int* tex = &p.textures[slot];
  const float v = bl.scalar(b, name, def, tex);
  if (*tex < 0 && !(v >= 0.0f && v <= hi))
    b.fail(std::string("'") + name + "' must be between 0 and " + (hi == 1.0f ? "1" : "2"));
  return v;
}

// A principled parameter that is a number at least 0 (eta, specular, the sampling rates).
float principled_number(Builder& bl, Object& b, const char* name, float def) {
  if (ObjectPtr t = bl.texture_child(b, name)) t->fail(std::string("'") + name + "' is a number, not a texture");
  const float v = b.get_float(name, def);
  if (!(v >= 0.0f && std::isfinite(v))) b.fail(std::string("'") + name + "' must be at least 0");
  return v;
}

void parse_principled(Builder& bl, Object& b, MaterialDesc& md) {
  b.check_children({"texture"});
  md.type = RF_MAT_PRINCIPLED;
  md.albedo = bl.color(b, "base_color", {0.5f, 0.5f, 0.5f}, SpectrumUse::Reflectance, &md.texture);
  MaterialDesc::Principled& p = md.principled;
  auto weight = [&](int slot, const char* name, float def) { return principled_weight(bl, b, p, slot, name, def); };
  auto number = [&](const char* name, float def) { return principled_number(bl, b, name, def); };
  p.roughness = weight(0, "roughness", 0.5f);
  p.anisotropic = weight(1, "anisotropic", 0.0f);
  p.metallic = weight(2, "metallic", 0.0f);
  p.spec_trans = weight(3, "spec_trans", 0.0f);
  p.spec_tint = weight(4, "spec_tint", 0.0f);
  p.sheen = weight(5, "sheen", 0.0f);
  p.sheen_tint = weight(6, "sheen_tint", 0.0f);
  p.clearcoat = weight(7, "clearcoat", 0.0f);
  p.clearcoat_gloss = weight(8, "clearcoat_gloss", 0.0f);
  p.flatness = weight(9, "flatness", 0.0f);
  p.rate_diffuse = number("diffuse_reflectance_sampling_rate", 1.0f);
  p.rate_specular = number("main_specular_sampling_rate", 1.0f);
  p.rate_clearcoat = number("clearcoat_sampling_rate", 1.0f);
  if (p.rate_diffuse + p.rate_specular + p.rate_clearcoat <= 0.0f) b.fail("the sampling rates are all 0");
  const bool transmits = p.spec_trans > 0.0f || p.textures[3] >= 0;
  // (P.2) eta, or `specular`, its Schlick reflectance at normal incidence: one or the other
  for (const char* n : {"eta", "specular"})
    if (ObjectPtr t = bl.texture_child(b, n)) t->fail(std::string("'") + n + "' is a number, not a texture");
  if (b.has("eta") && b.has("specular")) b.fail("give eta or specular, not both");
  if (b.has("eta")) {
    md.ior = number("eta", 1.5f);
    if (!(md.ior > 0.0f)) b.fail("'eta' must be more than 0");
    if (transmits && md.ior == 1.0f) md.ior = 1.001f;  // Mitsuba's: eta 1 cannot transmit
  } else {
    float specular = number("specular", 0.5f);
    if (!(specular < 12.5f)) b.fail("'specular' must be below 12.5 (an eta of at most infinity)");
    if (transmits && specular == 0.0f) specular = 1e-3f;  // Mitsuba's, as for eta 1
    md.ior = 2.0f / (1.0f - std::sqrt(0.08f * specular)) - 1.0f;
  }
  // (P.1) GGX alphas; a textured roughness or anisotropic has them computed at each hit
  const float2 a = principled_alphas(p.roughness, p.anisotropic);
  md.alpha_u = a.x;
  md.alpha_v = a.y;
  md.distribution = RF_DIST_GGX;
}

// Mitsuba's principledthin (rf_bsdf_principled_thin.h, docs/materials.md T): a sheet with no
// inside. Every parameter but the sampling rates may be a texture, eta too (unlike principled).
void parse_principled_thin(Builder& bl, Object& b, MaterialDesc& md) {
  b.check_children({"texture"});
  md.type = RF_MAT_PRINCIPLED_THIN;
  md.two_sided = true;  // symmetric: either side is its front
  md.albedo = bl.color(b, "base_color", {0.5f, 0.5f, 0.5f}, SpectrumUse::Reflectance, &md.texture);
  MaterialDesc::Principled& p = md.principled;
  auto weight = [&](int slot, const char* name, float def, float hi = 1.0f) {
    return principled_weight(bl, b, p, slot, name, def, hi);
  };
  auto number = [&](const char* name, float def) { return principled_number(bl, b, name, def); };
  p.roughness = weight(0, "roughness", 0.5f);
  p.anisotropic = weight(1, "anisotropic", 0.0f);
  p.diff_trans = weight(2, "diff_trans", 0.0f, 2.0f);
  p.spec_trans = weight(3, "spec_trans", 0.0f);
  p.spec_tint = weight(4, "spec_tint", 0.0f);
  p.sheen = weight(5, "sheen", 0.0f);
  p.sheen_tint = weight(6, "sheen_tint", 0.0f);
  p.flatness = weight(9, "flatness", 0.0f);
  p.rate_diffuse = number("diffuse_reflectance_sampling_rate", 1.0f);
  p.rate_specular = number("specular_reflectance_sampling_rate", 1.0f);
  p.rate_transmission = number("specular_transmittance_sampling_rate", 1.0f);
  p.rate_diffuse_transmission = number("diffuse_transmittance_sampling_rate", 1.0f);
  if (p.rate_diffuse + p.rate_specular + p.rate_transmission + p.rate_diffuse_transmission <= 0.0f)
    b.fail("the sampling rates are all 0");
  // eta may be a texture here (Mitsuba's eval_1: its luminance), in the unused clearcoat slot
  md.ior = bl.scalar(b, "eta", 1.5f, &p.textures[7]);
  if (p.textures[7] < 0 && !(md.ior > 0.0f && std::isfinite(md.ior))) b.fail("'eta' must be more than 0");
  const float2 a = principled_alphas(p.roughness, p.anisotropic);  // (P.1)
  md.alpha_u = a.x;
  md.alpha_v = a.y;
  md.distribution = RF_DIST_GGX;
}

// The one nested BSDF of a wrapper.
Object& nested_bsdf(Object& b) {
  auto inner = b.children_of("bsdf");
  if (inner.size() != 1) b.fail("needs exactly one nested <bsdf>");
  return *inner[0];
}

// A wrapper around a blend or a two-faced twosided wraps both of its materials
// (docs/materials.md B.3: each wrapper is linear in the BSDF it wraps, so twosided(blend(a,
// b)) = blend(twosided(a), twosided(b)), and likewise for maps and masks): `f` is applied to
// every material of the tree that is neither, or to `md` itself when it is neither.
void for_each_leaf(Builder& bl, MaterialDesc& md, const std::function<void(MaterialDesc&)>& f) {
  if (md.type != RF_MAT_BLEND && md.type != RF_MAT_TWO_FACED) return f(md);
  for (int k = 0; k < 2; ++k) for_each_leaf(bl, bl.scene().materials[md.blend[k]], f);
}

// The nested BSDFs of a blend or a twosided, in the order Mitsuba gives them: the alphanumeric
// order of their names, unnamed ones named _arg_0, _arg_1... as Mitsuba names them.
std::vector<ObjectPtr> ordered_parts(Object& b) {
  std::vector<std::pair<std::string, ObjectPtr>> parts;
  int unnamed = 0;
  for (Child& c : b.children)
    if (c.object->tag == "bsdf")
      parts.emplace_back(c.name.empty() ? "_arg_" + std::to_string(unnamed++) : c.name, c.object);
  std::stable_sort(parts.begin(), parts.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<ObjectPtr> r;
  for (auto& p : parts) r.push_back(p.second);
  return r;
}

// A material made of two (a blend's, a two-faced twosided's): each part its own material.
void add_parts(Builder& bl, const std::vector<ObjectPtr>& parts, MaterialDesc& md,
               const std::function<void(Object&, MaterialDesc&)>& each = nullptr) {
  md.blend_depth = 1;
  for (int k = 0; k < 2; ++k) {
    MaterialDesc part = bl.bsdf(*parts[k]);
    if (each) each(*parts[k], part);
    md.blend_depth = std::max(md.blend_depth, part.blend_depth + 1);
    if (md.blend_depth > RF_MAX_BLEND_DEPTH)
      parts[k]->fail("blends and twosided nested deeper than " + std::to_string(RF_MAX_BLEND_DEPTH) +
                     " are not supported");
    bl.scene().materials.push_back(part);
    md.blend[k] = static_cast<int>(bl.scene().materials.size()) - 1;
  }
}

// Mitsuba's twosided: one opaque BSDF seen alike from both sides (mirrored on the back), or
// two, the first on the front and the second, mirrored, on the back (a two-faced material,
// resolved by material_at: docs/materials.md B.4).
void parse_twosided(Builder& bl, Object& b, MaterialDesc& md) {
  b.check_children({"bsdf"});
  std::vector<ObjectPtr> parts = ordered_parts(b);
  if (parts.empty() || parts.size() > 2) b.fail("needs one nested <bsdf>, or two (the front's and the back's)");
  auto make_two_sided = [&](Object& inner, MaterialDesc& m) {
    if (inner.type == "twosided") inner.fail("twosided inside twosided");
    for_each_leaf(bl, m, [&](MaterialDesc& leaf) {
      if (leaf.type == RF_MAT_PRINCIPLED_THIN) {  // symmetric already, as Mitsuba's
        if (material_fields(leaf).flags & RF_BSDF_TRANSMISSION)
          inner.fail("twosided is for opaque BSDFs (as in Mitsuba): this principledthin transmits");
        return;
      }
      if (leaf.two_sided) inner.fail("twosided inside twosided");
      // a map inside twosided is mirrored with the frame on the back (rf_bump.h, M.5)
      if (leaf.map != RF_MAP_NONE) leaf.map_flags |= RF_MAPF_MIRRORED;
      MaterialDesc opaque = leaf;
      opaque.opacity = 1.0f, opaque.opacity_texture = -1;
      if (material_fields(opaque).flags & RF_BSDF_TWO_SIDED)
        inner.fail("a transmissive BSDF is two-sided already; twosided is for opaque BSDFs (as in Mitsuba)");
      leaf.two_sided = true;
    });
  };
  if (parts.size() == 1 || parts[0] == parts[1]) {  // the same object twice: Mitsuba's one-BSDF case
    md = bl.bsdf(*parts[0]);
    make_two_sided(*parts[0], md);
    return;
  }
  md.type = RF_MAT_TWO_FACED;
  add_parts(bl, parts, md, make_two_sided);
}

// Mitsuba's bumpmap and normalmap (rf_bump.h, docs/materials.md M): a texture perturbs the
// nested BSDF's shading frame. bumpmap: its one texture child (any name) holds heights, of
// which the gradient of the luminance is taken (a bitmap: Mitsuba has no gradient for other
// textures); normalmap: `normalmap` holds tangent-space normals, a bitmap or a constant (one
// normal everywhere, as Mitsuba allows: a 1x1 bitmap here).
void parse_map(Builder& bl, Object& b, MaterialDesc& md) {
  b.check_children({"bsdf", "texture"});
  Object& inner = nested_bsdf(b);
  int tex_index = -1;
  if (b.type == "normalmap") {
    if (!b.find("normalmap", {"rgb", "float", "spectrum"}) && !bl.texture_child(b, "normalmap"))
      b.fail("needs a <texture name=\"normalmap\"> of tangent-space normals (or an <rgb name=\"normalmap\">)");
    const float3 c = bl.color(b, "normalmap", float3{0.5f, 0.5f, 1.0f}, SpectrumUse::Unbounded, &tex_index);
    if (tex_index >= 0 && bl.scene().textures[tex_index].type != RF_TEX_BITMAP)
      bl.texture_child(b, "normalmap")
          ->fail(
              "a normal map must be a bitmap or a constant (Mitsuba 3.9.1 cannot evaluate a checkerboard's colors "
              "there)");
    if (tex_index < 0) {
      TextureDesc td;
      td.width = td.height = 1;
      td.texels = {c.x, c.y, c.z};
      bl.scene().textures.push_back(std::move(td));
      tex_index = static_cast<int>(bl.scene().textures.size()) - 1;
    }
  } else {
    ObjectPtr tex;
    for (Child& c : b.children)
      if (c.object->tag == "texture") {
        if (tex) c.object->fail("bumpmap takes exactly one texture");
        tex = c.object;
        c.used = true;
      }
    if (!tex) b.fail("needs a <texture> of heights");
    if (tex->type != "bitmap")
      tex->fail("a bump map's heights must be a bitmap (Mitsuba has no gradient of a " + tex->type + ")");
    tex_index = bl.texture(tex);
  }
  md = bl.bsdf(inner);
  if (md.type == RF_MAT_NONE) inner.fail("a null BSDF inside a map is not supported (it has no frame to perturb)");
  const int map = b.type == "bumpmap" ? RF_MAP_BUMP : RF_MAP_NORMAL;
  const float scale = map == RF_MAP_BUMP ? b.get_float("scale", 1.0f) : 1.0f;  // finite: the parser checks
  unsigned flags = 0;
  if (!b.get_bool("flip_invalid_normals", true)) flags |= RF_MAPF_KEEP_INVALID;
  if (!b.get_bool("use_shadowing_function", true)) flags |= RF_MAPF_NO_SHADOWING;
  for_each_leaf(bl, md, [&](MaterialDesc& leaf) {
    if (leaf.type == RF_MAT_NONE) return;  // a blend's null part passes light whatever its frame
    if (leaf.map != RF_MAP_NONE) inner.fail("a bump or normal map inside another is not supported");
    if (leaf.opacity < 1.0f || leaf.opacity_texture >= 0)
      inner.fail("a mask inside a map is not supported (put the mask outside the map)");
    leaf.map = map;
    leaf.map_texture = tex_index;
    leaf.map_scale = scale;
    leaf.map_flags |= flags;
  });
}

// Mitsuba's mask: the nested BSDF where the opacity says so, a pass-through elsewhere.
void parse_mask(Builder& bl, Object& b, MaterialDesc& md) {
  b.check_children({"bsdf", "texture"});
  Object& inner = nested_bsdf(b);
  if (inner.type == "mask" || inner.type == "null") inner.fail("a mask needs an opaque BSDF inside");
  md = bl.bsdf(inner);
  int texture = -1;
  const float opacity = bl.scalar(b, "opacity", 0.5f, &texture);
  if (!(opacity >= 0.0f && opacity <= 1.0f)) b.fail("opacity must be between 0 and 1");
  for_each_leaf(bl, md, [&](MaterialDesc& leaf) {
    if (leaf.type == RF_MAT_NONE) return;  // a blend's null part: a mask of it is null still
    if (leaf.opacity < 1.0f || leaf.opacity_texture >= 0) inner.fail("a mask inside a mask is not supported");
    leaf.opacity = opacity;
    leaf.opacity_texture = texture;
  });
}

// Mitsuba's blendbsdf: (1 - weight) times the first BSDF plus weight times the second
// (ordered_parts). Each becomes a material of its own; the integrators choose one per vertex
// (material_at, docs/materials.md B).
void parse_blend(Builder& bl, Object& b, MaterialDesc& md) {
  b.check_children({"bsdf", "texture"});
  std::vector<ObjectPtr> parts = ordered_parts(b);
  if (parts.size() != 2) b.fail("needs exactly two nested <bsdf> (the blend of weight 0 and of weight 1)");
  md.type = RF_MAT_BLEND;
  md.blend_weight = bl.scalar(b, "weight", 0.5f, &md.blend_texture);
  if (!(md.blend_weight >= 0.0f && md.blend_weight <= 1.0f)) b.fail("weight must be between 0 and 1");
  add_parts(bl, parts, md);
}

// Mitsuba's null: a surface that light passes through unchanged (an emitter's invisible
// carrier): a mask of opacity 0.
void parse_null(Builder&, Object& b, MaterialDesc& md) {
  b.check_children({});
  md.type = RF_MAT_NONE;
  md.opacity = 0.0f;
}

const std::map<std::string, BsdfParser>& bsdf_parsers() {
  static const std::map<std::string, BsdfParser> t = {{"diffuse", parse_diffuse},
                                                      {"dielectric", parse_dielectric},
                                                      {"thindielectric", parse_dielectric},
                                                      {"roughdielectric", parse_dielectric},
                                                      {"conductor", parse_conductor},
                                                      {"roughconductor", parse_conductor},
                                                      {"plastic", parse_plastic},
                                                      {"roughplastic", parse_plastic},
                                                      {"twosided", parse_twosided},
                                                      {"mask", parse_mask},
                                                      {"null", parse_null},
                                                      {"principled", parse_principled},
                                                      {"principledthin", parse_principled_thin},
                                                      {"blendbsdf", parse_blend},
                                                      {"bumpmap", parse_map},
                                                      {"normalmap", parse_map}};
  return t;
}

std::string supported_list() {
  std::string s;
  for (const auto& [name, p] : bsdf_parsers()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

}  // namespace

MaterialDesc Builder::bsdf(Object& b) {
  auto p = bsdf_parsers().find(b.type);
  if (p == bsdf_parsers().end()) b.fail("unsupported BSDF (supported: " + supported_list() + ")");
  MaterialDesc md;
  md.two_sided = false;
  p->second(*this, b, md);
  b.check_used();
  return md;
}

int Builder::material(const ObjectPtr& b) {
  auto it = m_materials.find(b.get());
  if (it != m_materials.end()) return it->second;
  m_scene.materials.push_back(bsdf(*b));
  int idx = static_cast<int>(m_scene.materials.size()) - 1;
  m_materials[b.get()] = idx;
  return idx;
}

int Builder::default_material(bool emits) {
  int& def = emits ? m_default_emitter_material : m_default_material;
  if (def < 0) {
    // Mitsuba's default: diffuse, reflectance 0.5, one-sided; black on an emitter.
    MaterialDesc md;
    md.two_sided = false;
    if (emits) md.albedo = {0, 0, 0};
    m_scene.materials.push_back(md);
    def = static_cast<int>(m_scene.materials.size()) - 1;
  }
  return def;
}

}  // namespace rf::mitsuba
