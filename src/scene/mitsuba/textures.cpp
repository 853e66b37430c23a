// textures.cpp: <texture> plugins (Mitsuba's bitmap and checkerboard).
#include <functional>
#include <map>

#include "scene/image_io.h"
#include "scene/mitsuba/builder.h"

namespace rf::mitsuba {
namespace {

using TextureParser = std::function<void(Builder&, Object&, TextureDesc&)>;

void parse_bitmap(Builder& b, Object& o, TextureDesc& td) {
  std::string fn = o.get_string("filename", "");
  if (fn.empty()) o.fail("missing parameter 'filename'");
  bool raw = o.get_bool("raw", false);
  Image img = read_image(b.input(fn, o, "a texture"), b.where(o), raw);
  b.count_texels(o, static_cast<uint64_t>(img.width) * static_cast<uint64_t>(img.height));
  td.type = RF_TEX_BITMAP;
  td.width = img.width;
  td.height = img.height;
  td.texels = std::move(img.rgb);
  if (img.clamped_texels > 0)
    b.warn(b.where(o) + ": <texture type=\"bitmap\">: " + std::to_string(img.clamped_texels) +
           " negative texel values of " + fn + " read as 0");
  std::string filter = o.get_string("filter_type", "bilinear");
  if (filter != "bilinear" && filter != "nearest") o.fail("filter_type '" + filter + "' is not bilinear or nearest");
  td.bilinear = filter == "bilinear";
  static const std::map<std::string, int> wraps = {
      {"repeat", RF_WRAP_REPEAT}, {"mirror", RF_WRAP_MIRROR}, {"clamp", RF_WRAP_CLAMP}};
  std::string wrap = o.get_string("wrap_mode", "repeat");
  auto it = wraps.find(wrap);
  if (it == wraps.end()) o.fail("wrap_mode '" + wrap + "' is not repeat, mirror or clamp");
  td.wrap = it->second;
  o.accept({"format", "accel"});  // storage precision and lookup acceleration: the same texels
}

void parse_checkerboard(Builder& b, Object& o, TextureDesc& td) {
  td.type = RF_TEX_CHECKER;
  td.color0 = b.color(o, "color0", {0.4f, 0.4f, 0.4f}, SpectrumUse::Reflectance);
  td.color1 = b.color(o, "color1", {0.2f, 0.2f, 0.2f}, SpectrumUse::Reflectance);
}

const std::map<std::string, TextureParser>& texture_parsers() {
  static const std::map<std::string, TextureParser> t = {{"bitmap", parse_bitmap},
                                                         {"checkerboard", parse_checkerboard}};
  return t;
}

}  // namespace

int Builder::texture(const ObjectPtr& t) {
  auto it = m_textures.find(t.get());
  if (it != m_textures.end()) return it->second;
  Object& o = *t;
  auto p = texture_parsers().find(o.type);
  if (p == texture_parsers().end()) o.fail("unsupported texture (supported: bitmap, checkerboard)");
  o.check_children({});
  TextureDesc td;
  p->second(*this, o, td);
  Mat4 m = o.get_transform("to_uv").m;
  const float uv[6] = {static_cast<float>(m[0]), static_cast<float>(m[1]), static_cast<float>(m[3]),
                       static_cast<float>(m[4]), static_cast<float>(m[5]), static_cast<float>(m[7])};
  std::copy(uv, uv + 6, td.to_uv);
  o.check_used();
  m_scene.textures.push_back(std::move(td));
  int idx = static_cast<int>(m_scene.textures.size()) - 1;
  m_textures[t.get()] = idx;
  return idx;
}

ObjectPtr Builder::texture_child(Object& o, const std::string& name) {
  ObjectPtr found;
  for (Child& c : o.children)
    if (c.name == name && c.object->tag == "texture") {
      if (found) c.object->fail("'" + name + "' is given twice");
      found = c.object;
      c.used = true;
    }
  return found;
}

}  // namespace rf::mitsuba
