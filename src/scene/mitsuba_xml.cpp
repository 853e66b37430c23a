#include "scene/mitsuba_xml.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <sys/stat.h>
#include <tinyxml2.h>

#include <array>
#include <assimp/Importer.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <set>
#include <sstream>
#include <vector>

#include "scene/image_io.h"
#include "shared/rf_bsdf.h"
#include "shared/rf_math.h"

namespace rf {
namespace {

using Mat4 = std::array<float, 16>;  // row-major

Mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) r[4 * i + j] += a[4 * i + k] * b[4 * k + j];
  return r;
}

float3 xform_point(const Mat4& m, float3 p) {
  float w = m[12] * p.x + m[13] * p.y + m[14] * p.z + m[15];
  return float3{(m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3]) / w, (m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7]) / w,
                (m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]) / w};
}
float3 xform_vector(const Mat4& m, float3 v) {
  return float3{m[0] * v.x + m[1] * v.y + m[2] * v.z, m[4] * v.x + m[5] * v.y + m[6] * v.z,
                m[8] * v.x + m[9] * v.y + m[10] * v.z};
}
// Normals transform by the inverse transpose of the upper 3x3: the cofactor matrix does the same
// up to a positive scale when the determinant is positive (and flips sign otherwise, which
// matches the flipped winding of a mirroring transform).
float3 xform_normal(const Mat4& m, float3 n) {
  const float a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], i = m[10];
  const float c00 = e * i - f * h, c01 = f * g - d * i, c02 = d * h - e * g;
  const float c10 = c * h - b * i, c11 = a * i - c * g, c12 = b * g - a * h;
  const float c20 = b * f - c * e, c21 = c * d - a * f, c22 = a * e - b * d;
  // (M^-1)^T = cofactor(M) / det(M): row i of the cofactor matrix gives component i.
  float3 r{c00 * n.x + c01 * n.y + c02 * n.z, c10 * n.x + c11 * n.y + c12 * n.z, c20 * n.x + c21 * n.y + c22 * n.z};
  float l = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
  return l > 0 ? float3{r.x / l, r.y / l, r.z / l} : r;
}
float det3(const Mat4& m) {
  return m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) + m[2] * (m[4] * m[9] - m[5] * m[8]);
}

float3 sub(float3 a, float3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
float3 crossv(float3 a, float3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
float dotv(float3 a, float3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
float3 normv(float3 a) {
  float l = std::sqrt(dotv(a, a));
  return {a.x / l, a.y / l, a.z / l};
}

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

struct Property {
  std::string kind;  // element name: float, integer, boolean, string, rgb, spectrum, point, vector, transform
  std::string value;
  float3 vec;
  Mat4 matrix;
  int line = 0;
  bool used = false;
};

// A plugin element (shape, bsdf, ...) with its parameters and nested objects.
struct Object {
  std::string tag, type, id, name;
  int line = 0;
  std::string file;
  std::map<std::string, Property> props;
  std::vector<std::shared_ptr<Object>> children;  // nested objects, and resolved refs
  std::vector<std::string> child_names;           // the `name` attribute each child was given
};
using ObjectPtr = std::shared_ptr<Object>;

class Loader {
 public:
  explicit Loader(const std::map<std::string, std::string>& defines) : m_defines(defines) {}

  Scene load(const std::string& path) {
    m_scene.name = stem(path);
    parse_file(path, /*top=*/true);
    build();
    return std::move(m_scene);
  }

 private:
  // ---------------------------------------------------------------- errors
  [[noreturn]] void fail(const std::string& file, int line, const std::string& what) const {
    throw SceneError(file + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail(const Object& o, const std::string& what) const {
    fail(o.file, o.line, "<" + o.tag + (o.type.empty() ? "" : " type=\"" + o.type + "\"") + ">: " + what);
  }

  static std::string stem(const std::string& path) {
    size_t s = path.find_last_of('/');
    std::string f = s == std::string::npos ? path : path.substr(s + 1);
    size_t d = f.find_last_of('.');
    return d == std::string::npos ? f : f.substr(0, d);
  }
  static std::string dir_of(const std::string& path) {
    size_t s = path.find_last_of('/');
    return s == std::string::npos ? "." : path.substr(0, s);
  }
  std::string resolve(const std::string& base_file, const std::string& rel) const {
    if (!rel.empty() && rel[0] == '/') return rel;
    return dir_of(base_file) + "/" + rel;
  }

  // ---------------------------------------------------------------- attributes
  std::string substitute(const std::string& file, int line, const std::string& v) const {
    std::string out;
    for (size_t i = 0; i < v.size(); ++i) {
      if (v[i] != '$') {
        out += v[i];
        continue;
      }
      size_t j = i + 1;
      while (j < v.size() && (std::isalnum(static_cast<unsigned char>(v[j])) || v[j] == '_')) ++j;
      std::string name = v.substr(i + 1, j - i - 1);
      auto it = m_vars.find(name);
      if (name.empty() || it == m_vars.end()) fail(file, line, "undefined variable '$" + name + "'");
      out += it->second;
      i = j - 1;
    }
    return out;
  }

  // Checks that `e` has only the attributes in `allowed`, and returns them substituted.
  std::map<std::string, std::string> attributes(const std::string& file, const tinyxml2::XMLElement* e,
                                                const std::set<std::string>& allowed) const {
    std::map<std::string, std::string> a;
    for (const tinyxml2::XMLAttribute* at = e->FirstAttribute(); at; at = at->Next()) {
      if (!allowed.count(at->Name()))
        fail(file, e->GetLineNum(), "<" + std::string(e->Name()) + ">: unknown attribute '" + at->Name() + "'");
      a[at->Name()] = substitute(file, e->GetLineNum(), at->Value());
    }
    return a;
  }
  std::string required(const std::string& file, const tinyxml2::XMLElement* e,
                       const std::map<std::string, std::string>& a, const std::string& key) const {
    auto it = a.find(key);
    if (it == a.end()) fail(file, e->GetLineNum(), "<" + std::string(e->Name()) + ">: missing attribute '" + key + "'");
    return it->second;
  }

  // ---------------------------------------------------------------- numbers
  float parse_float(const std::string& file, int line, const std::string& s) const {
    const char* b = s.c_str();
    char* end = nullptr;
    errno = 0;
    float v = std::strtof(b, &end);
    while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
    if (end == b || (end && *end) || errno == ERANGE || !std::isfinite(v))
      fail(file, line, "'" + s + "' is not a number");
    return v;
  }
  std::vector<float> parse_list(const std::string& file, int line, const std::string& s) const {
    std::vector<float> out;
    std::string cur;
    for (char c : s + ",") {
      if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
        if (!cur.empty()) out.push_back(parse_float(file, line, cur));
        cur.clear();
      } else {
        cur += c;
      }
    }
    return out;
  }
  float3 parse_vec3(const std::string& file, int line, const std::string& s) const {
    auto v = parse_list(file, line, s);
    if (v.size() == 1) return {v[0], v[0], v[0]};
    if (v.size() != 3) fail(file, line, "'" + s + "': expected 1 or 3 numbers");
    return {v[0], v[1], v[2]};
  }

  // ---------------------------------------------------------------- transforms
  Mat4 parse_transform(const std::string& file, const tinyxml2::XMLElement* t) const {
    Mat4 m = identity();
    for (const tinyxml2::XMLElement* c = t->FirstChildElement(); c; c = c->NextSiblingElement()) {
      std::string tag = c->Name();
      int line = c->GetLineNum();
      Mat4 step = identity();
      if (tag == "translate" || tag == "scale") {
        auto a = attributes(file, c, {"x", "y", "z", "value"});
        float3 v = tag == "scale" ? float3{1, 1, 1} : float3{0, 0, 0};
        if (a.count("value")) {
          if (a.size() > 1) fail(file, line, "<" + tag + ">: give either value or x, y, z");
          v = parse_vec3(file, line, a["value"]);
        } else {
          if (a.empty()) fail(file, line, "<" + tag + ">: needs value or x, y, z");
          if (a.count("x")) v.x = parse_float(file, line, a["x"]);
          if (a.count("y")) v.y = parse_float(file, line, a["y"]);
          if (a.count("z")) v.z = parse_float(file, line, a["z"]);
        }
        if (tag == "translate") {
          step[3] = v.x, step[7] = v.y, step[11] = v.z;
        } else {
          step[0] = v.x, step[5] = v.y, step[10] = v.z;
        }
      } else if (tag == "rotate") {
        auto a = attributes(file, c, {"x", "y", "z", "value", "angle"});
        float3 axis{0, 0, 0};
        if (a.count("value")) axis = parse_vec3(file, line, a["value"]);
        if (a.count("x")) axis.x = parse_float(file, line, a["x"]);
        if (a.count("y")) axis.y = parse_float(file, line, a["y"]);
        if (a.count("z")) axis.z = parse_float(file, line, a["z"]);
        float ang = parse_float(file, line, required(file, c, a, "angle")) * RF_PI / 180.0f;
        float len = std::sqrt(dotv(axis, axis));
        if (!(len > 0)) fail(file, line, "<rotate>: the axis is zero");
        float3 k{axis.x / len, axis.y / len, axis.z / len};
        float cs = std::cos(ang), sn = std::sin(ang), t1 = 1 - cs;
        // Rodrigues' rotation formula, counter-clockwise about the axis (as Mitsuba).
        step = {t1 * k.x * k.x + cs,
                t1 * k.x * k.y - sn * k.z,
                t1 * k.x * k.z + sn * k.y,
                0,
                t1 * k.x * k.y + sn * k.z,
                t1 * k.y * k.y + cs,
                t1 * k.y * k.z - sn * k.x,
                0,
                t1 * k.x * k.z - sn * k.y,
                t1 * k.y * k.z + sn * k.x,
                t1 * k.z * k.z + cs,
                0,
                0,
                0,
                0,
                1};
      } else if (tag == "matrix") {
        auto a = attributes(file, c, {"value"});
        auto v = parse_list(file, line, required(file, c, a, "value"));
        if (v.size() == 9) {
          step = {v[0], v[1], v[2], 0, v[3], v[4], v[5], 0, v[6], v[7], v[8], 0, 0, 0, 0, 1};
        } else if (v.size() == 16) {
          for (int i = 0; i < 16; ++i) step[i] = v[i];
        } else {
          fail(file, line, "<matrix>: expected 9 or 16 numbers, got " + std::to_string(v.size()));
        }
      } else if (tag == "lookat") {
        auto a = attributes(file, c, {"origin", "target", "up"});
        float3 o = parse_vec3(file, line, required(file, c, a, "origin"));
        float3 tg = parse_vec3(file, line, required(file, c, a, "target"));
        float3 up = a.count("up") ? parse_vec3(file, line, a["up"]) : float3{0, 1, 0};
        float3 dir = sub(tg, o);
        if (!(dotv(dir, dir) > 0)) fail(file, line, "<lookat>: origin and target coincide");
        dir = normv(dir);
        float3 left = crossv(up, dir);
        if (!(dotv(left, left) > 1e-12f)) fail(file, line, "<lookat>: up is parallel to the view direction");
        left = normv(left);
        float3 nup = crossv(dir, left);
        // Mitsuba's look-at frame: columns left, up, forward, origin.
        step = {left.x, nup.x, dir.x, o.x, left.y, nup.y, dir.y, o.y, left.z, nup.z, dir.z, o.z, 0, 0, 0, 1};
      } else {
        fail(file, line, "<" + tag + ">: not a transform operation (translate, rotate, scale, matrix, lookat)");
      }
      if (c->FirstChildElement()) fail(file, line, "<" + tag + ">: unexpected child element");
      m = mul(step, m);  // later operations apply after earlier ones
    }
    return m;
  }

  // ---------------------------------------------------------------- parsing
  void parse_file(const std::string& path, bool top) {
    struct stat sb;
    if (stat(path.c_str(), &sb) != 0) throw SceneError(path + ": scene file does not exist");
    auto doc = std::make_unique<tinyxml2::XMLDocument>();
    if (doc->LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
      std::string err = doc->ErrorStr() ? doc->ErrorStr() : "unreadable";
      throw SceneError(path + ":" + std::to_string(doc->ErrorLineNum()) + ": malformed XML: " + err);
    }
    const tinyxml2::XMLElement* root = doc->RootElement();
    if (!root || std::string(root->Name()) != "scene")
      fail(path, root ? root->GetLineNum() : 1, "the root element must be <scene>");
    auto a = attributes(path, root, {"version"});
    if (top) {
      std::string v = required(path, root, a, "version");
      if (v.rfind("3.", 0) != 0)
        fail(path, root->GetLineNum(), "<scene>: version " + v + " is not a Mitsuba 3 scene (3.x)");
    }
    for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) parse_top(path, e);
    m_docs.push_back(std::move(doc));
  }

  void parse_top(const std::string& file, const tinyxml2::XMLElement* e) {
    std::string tag = e->Name();
    int line = e->GetLineNum();
    if (tag == "default") {
      auto a = attributes(file, e, {"name", "value"});
      std::string name = required(file, e, a, "name");
      if (!m_defines.count(name) && !m_vars.count(name)) m_vars[name] = required(file, e, a, "value");
      return;
    }
    if (tag == "include") {
      auto a = attributes(file, e, {"filename"});
      std::string inc = resolve(file, required(file, e, a, "filename"));
      struct stat sb;
      if (stat(inc.c_str(), &sb) != 0) fail(file, line, "<include>: file " + inc + " does not exist");
      if (m_include_depth > 16) fail(file, line, "<include>: includes nested too deeply (a cycle?)");
      ++m_include_depth;
      parse_file(inc, false);
      --m_include_depth;
      return;
    }
    static const std::set<std::string> objects = {"shape", "bsdf", "sensor", "integrator", "emitter", "texture"};
    if (!objects.count(tag))
      fail(file, line,
           "<" + tag + ">: not allowed at the top level of a scene (supported: " +
               "shape, bsdf, sensor, integrator, default, include)");
    ObjectPtr o = parse_object(file, e);
    if (!o->id.empty()) m_ids[o->id] = o;
    m_top.push_back(o);
  }

  ObjectPtr parse_object(const std::string& file, const tinyxml2::XMLElement* e) {
    auto o = std::make_shared<Object>();
    o->tag = e->Name();
    o->line = e->GetLineNum();
    o->file = file;
    auto a = attributes(file, e, {"type", "id", "name"});
    o->type = required(file, e, a, "type");
    o->id = a.count("id") ? a["id"] : "";
    o->name = a.count("name") ? a["name"] : "";
    if (!o->id.empty()) {
      if (m_all_ids.count(o->id)) fail(*o, "id '" + o->id + "' is defined twice");
      m_all_ids.insert(o->id);
    }
    static const std::set<std::string> objects = {"shape",   "bsdf", "sensor",  "integrator", "emitter",
                                                  "texture", "film", "sampler", "rfilter"};
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      std::string tag = c->Name();
      int line = c->GetLineNum();
      if (objects.count(tag)) {
        ObjectPtr child = parse_object(file, c);
        if (!child->id.empty()) m_ids[child->id] = child;
        o->children.push_back(child);
        o->child_names.push_back(child->name);
        continue;
      }
      if (tag == "ref") {
        auto ra = attributes(file, c, {"id", "name"});
        std::string id = required(file, c, ra, "id");
        auto it = m_ids.find(id);
        if (it == m_ids.end()) fail(file, line, "<ref>: no object with id '" + id + "' is defined before it");
        o->children.push_back(it->second);
        o->child_names.push_back(ra.count("name") ? ra["name"] : "");
        continue;
      }
      Property p;
      p.kind = tag;
      p.line = line;
      std::string name;
      if (tag == "float" || tag == "integer" || tag == "boolean" || tag == "string" || tag == "rgb" ||
          tag == "spectrum") {
        auto pa = attributes(file, c, {"name", "value"});
        name = required(file, c, pa, "name");
        p.value = required(file, c, pa, "value");
      } else if (tag == "point" || tag == "vector") {
        auto pa = attributes(file, c, {"name", "value", "x", "y", "z"});
        name = required(file, c, pa, "name");
        if (pa.count("value")) {
          p.vec = parse_vec3(file, line, pa["value"]);
        } else {
          p.vec = {pa.count("x") ? parse_float(file, line, pa["x"]) : 0.0f,
                   pa.count("y") ? parse_float(file, line, pa["y"]) : 0.0f,
                   pa.count("z") ? parse_float(file, line, pa["z"]) : 0.0f};
        }
      } else if (tag == "transform") {
        auto pa = attributes(file, c, {"name"});
        name = required(file, c, pa, "name");
        p.matrix = parse_transform(file, c);
      } else {
        fail(file, line, "<" + tag + ">: unknown element inside <" + o->tag + ">");
      }
      if (tag != "transform" && c->FirstChildElement()) fail(file, line, "<" + tag + ">: unexpected child element");
      if (o->props.count(name)) fail(file, line, "parameter '" + name + "' is given twice");
      o->props[name] = p;
    }
    return o;
  }

  // ---------------------------------------------------------------- typed access
  Property* find(Object& o, const std::string& name, const std::set<std::string>& kinds) {
    auto it = o.props.find(name);
    if (it == o.props.end()) return nullptr;
    Property& p = it->second;
    if (!kinds.count(p.kind)) {
      std::string k;
      for (const auto& s : kinds) k += (k.empty() ? "" : " or ") + s;
      fail(o.file, p.line, "parameter '" + name + "' must be " + k + ", not " + p.kind);
    }
    p.used = true;
    return &p;
  }
  float get_float(Object& o, const std::string& name, float def) {
    Property* p = find(o, name, {"float", "integer"});
    return p ? parse_float(o.file, p->line, p->value) : def;
  }
  int get_int(Object& o, const std::string& name, int def) {
    Property* p = find(o, name, {"integer"});
    if (!p) return def;
    char* end = nullptr;
    long v = std::strtol(p->value.c_str(), &end, 10);
    if (end == p->value.c_str() || *end || v < -2147483647L || v > 2147483647L)
      fail(o.file, p->line, "'" + p->value + "' is not an integer");
    return static_cast<int>(v);
  }
  bool get_bool(Object& o, const std::string& name, bool def) {
    Property* p = find(o, name, {"boolean"});
    if (!p) return def;
    if (p->value == "true") return true;
    if (p->value == "false") return false;
    fail(o.file, p->line, "'" + p->value + "' is not a boolean (true or false)");
  }
  std::string get_string(Object& o, const std::string& name, const std::string& def) {
    Property* p = find(o, name, {"string"});
    return p ? p->value : def;
  }
  // A color: rgb (1 or 3 values), a constant spectrum, or a float. Where `tex` is given, a
  // nested or referenced <texture> of that name is accepted too (its index lands in *tex).
  float3 get_color(Object& o, const std::string& name, float3 def, int* tex = nullptr) {
    Property* p = find(o, name, {"rgb", "spectrum", "float"});
    for (size_t i = 0; i < o.children.size(); ++i)
      if (o.child_names[i] == name && o.children[i]->tag == "texture") {
        if (!tex) fail(*o.children[i], "'" + name + "' cannot be a texture (only reflectances can); give it as <rgb>");
        if (p) fail(*o.children[i], "'" + name + "' is given twice");
        *tex = texture(o.children[i]);
        return def;
      }
    if (!p) return def;
    if (p->kind == "spectrum" && p->value.find(':') != std::string::npos)
      fail(o.file, p->line, "spectra given by wavelength are not supported; use <rgb> or a constant <spectrum>");
    float3 c = p->kind == "float" ? float3{1, 1, 1} : parse_vec3(o.file, p->line, p->value);
    if (p->kind == "float") c.x = c.y = c.z = parse_float(o.file, p->line, p->value);
    if (c.x < 0 || c.y < 0 || c.z < 0) fail(o.file, p->line, "parameter '" + name + "' must not be negative");
    return c;
  }
  Mat4 get_transform(Object& o, const std::string& name) {
    Property* p = find(o, name, {"transform"});
    return p ? p->matrix : identity();
  }
  // Every parameter must have been read: anything left is unsupported, or a typo.
  void check_used(Object& o) {
    for (auto& [name, p] : o.props)
      if (!p.used) fail(o.file, p.line, "<" + o.tag + " type=\"" + o.type + "\">: unused parameter '" + name + "'");
  }
  std::vector<ObjectPtr> children_of(Object& o, const std::string& tag) {
    std::vector<ObjectPtr> r;
    for (auto& c : o.children)
      if (c->tag == tag) r.push_back(c);
    return r;
  }
  void check_children(Object& o, const std::set<std::string>& allowed) {
    for (auto& c : o.children)
      if (!allowed.count(c->tag)) fail(*c, "not allowed inside <" + o.tag + " type=\"" + o.type + "\">");
  }

  // ---------------------------------------------------------------- plugins
  int material(ObjectPtr b) {
    auto it = m_bsdf_index.find(b.get());
    if (it != m_bsdf_index.end()) return it->second;
    MaterialDesc md = bsdf(*b, false);
    m_scene.materials.push_back(md);
    int idx = static_cast<int>(m_scene.materials.size()) - 1;
    m_bsdf_index[b.get()] = idx;
    return idx;
  }

  // Index of refraction: a number or one of Mitsuba's named dielectrics.
  float get_ior(Object& b, const std::string& name, float def) {
    Property* p = find(b, name, {"float", "string"});
    if (!p) return def;
    if (p->kind == "float") return parse_float(b.file, p->line, p->value);
    auto it = ior_presets().find(p->value);
    if (it == ior_presets().end()) fail(b.file, p->line, "unknown index of refraction '" + p->value + "'");
    return it->second;
  }
  // Mitsuba's defaults: bk7 glass (1.5046) for dielectrics, polypropylene (1.49) for plastics.
  float relative_ior(Object& b, float int_default = 1.5046f) {
    float int_ior = get_ior(b, "int_ior", int_default), ext_ior = get_ior(b, "ext_ior", 1.000277f);
    if (!(int_ior > 0 && ext_ior > 0)) fail(b, "indices of refraction must be positive");
    if (int_ior == ext_ior) fail(b, "int_ior and ext_ior are equal: the interface would be invisible");
    return int_ior / ext_ior;
  }
  // Microfacet parameters: distribution (Mitsuba's default beckmann), alpha or alpha_u/alpha_v.
  void roughness(Object& b, MaterialDesc& md, bool anisotropic_ok) {
    std::string dist = get_string(b, "distribution", "beckmann");
    if (dist == "ggx")
      md.distribution = RF_DIST_GGX;
    else if (dist == "beckmann")
      md.distribution = RF_DIST_BECKMANN;
    else
      fail(b, "unknown microfacet distribution '" + dist + "' (ggx, beckmann)");
    get_bool(b, "sample_visible", true);  // either way the same image
    bool has_uv = b.props.count("alpha_u") || b.props.count("alpha_v");
    if (has_uv) {
      if (!anisotropic_ok) fail(b, "anisotropic roughness (alpha_u, alpha_v) is not supported by " + b.type);
      if (b.props.count("alpha")) fail(b, "give alpha or alpha_u and alpha_v, not both");
      if (!b.props.count("alpha_u") || !b.props.count("alpha_v")) fail(b, "give both alpha_u and alpha_v");
      md.alpha_u = get_float(b, "alpha_u", 0.1f);
      md.alpha_v = get_float(b, "alpha_v", 0.1f);
    } else {
      md.alpha_u = md.alpha_v = get_float(b, "alpha", 0.1f);
    }
    if (!(md.alpha_u > 0.0f && md.alpha_u <= 1.0f && md.alpha_v > 0.0f && md.alpha_v <= 1.0f))
      fail(b, "roughness must be in (0, 1]");
  }
  // Conductor optics: a named metal, "none" (a perfect mirror, Mitsuba's default), or eta and k.
  void conductor(Object& b, MaterialDesc& md) {
    bool has_eta = b.props.count("eta") != 0, has_k = b.props.count("k") != 0;
    std::string mat = get_string(b, "material", has_eta || has_k ? "" : "none");
    if (!mat.empty() && (has_eta || has_k)) fail(b, "give material or eta and k, not both");
    if (mat.empty()) {
      if (!(has_eta && has_k)) fail(b, "give both eta and k");
      md.eta = get_color(b, "eta", {0, 0, 0});
      md.k = get_color(b, "k", {1, 1, 1});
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
      if (!found) fail(b, "unknown conductor material '" + mat + "'");
      md.eta = found->eta;
      md.k = found->k;
    }
    md.albedo = get_color(b, "specular_reflectance", {1, 1, 1});
  }

  MaterialDesc bsdf(Object& b, bool inside_twosided) {
    MaterialDesc md;
    md.two_sided = false;
    if (b.type == "diffuse") {
      check_children(b, {"texture"});
      md.type = RF_MAT_DIFFUSE;
      md.albedo = get_color(b, "reflectance", {0.5f, 0.5f, 0.5f}, &md.texture);
    } else if (b.type == "dielectric" || b.type == "thindielectric" || b.type == "roughdielectric") {
      check_children(b, {});
      md.type = b.type == "dielectric"
                    ? RF_MAT_GLASS
                    : (b.type == "thindielectric" ? RF_MAT_THIN_DIELECTRIC : RF_MAT_ROUGH_DIELECTRIC);
      md.ior = relative_ior(b);
      md.albedo = get_color(b, "specular_reflectance", {1, 1, 1});
      md.spec = get_color(b, "specular_transmittance", {1, 1, 1});
      if (md.type == RF_MAT_ROUGH_DIELECTRIC) roughness(b, md, true);
    } else if (b.type == "conductor") {
      check_children(b, {});
      md.type = RF_MAT_MIRROR;
      conductor(b, md);
    } else if (b.type == "roughconductor") {
      check_children(b, {});
      md.type = RF_MAT_ROUGH_CONDUCTOR;
      roughness(b, md, true);
      conductor(b, md);
    } else if (b.type == "plastic" || b.type == "roughplastic") {
      check_children(b, {"texture"});
      md.type = b.type == "plastic" ? RF_MAT_PLASTIC : RF_MAT_ROUGH_PLASTIC;
      md.ior = relative_ior(b, 1.49f);
      md.albedo = get_color(b, "diffuse_reflectance", {0.5f, 0.5f, 0.5f}, &md.texture);
      md.spec = get_color(b, "specular_reflectance", {1, 1, 1});
      md.nonlinear = get_bool(b, "nonlinear", false);
      if (md.type == RF_MAT_ROUGH_PLASTIC) roughness(b, md, false);
    } else if (b.type == "twosided") {
      if (inside_twosided) fail(b, "twosided inside twosided");
      auto inner = children_of(b, "bsdf");
      check_children(b, {"bsdf"});
      if (inner.size() != 1) fail(b, "needs exactly one nested <bsdf> (different front and back are not supported)");
      md = bsdf(*inner[0], true);
      RfMaterial probe{};
      probe.type = md.type;
      probe.opacity = 1.0f;
      probe.opacity_texture = -1;
      if (bsdf_flags(probe) & RF_BSDF_TWO_SIDED)
        fail(*inner[0], "a dielectric is two-sided already; twosided is for opaque BSDFs");
      md.two_sided = true;
    } else {
      fail(b,
           "unsupported BSDF (supported: diffuse, dielectric, thindielectric, roughdielectric, conductor, "
           "roughconductor, plastic, roughplastic, twosided)");
    }
    // A nested or referenced texture must fill the one textured parameter (a typo is an error).
    const char* slot = md.type == RF_MAT_DIFFUSE ? "reflectance" : "diffuse_reflectance";
    for (size_t i = 0; i < b.children.size(); ++i)
      if (b.children[i]->tag == "texture" && b.child_names[i] != slot)
        fail(*b.children[i],
             "a texture here must be named '" + std::string(slot) + "', not '" + b.child_names[i] + "'");
    check_used(b);
    return md;
  }

  // ---------------------------------------------------------------- textures
  int texture(ObjectPtr t) {
    auto it = m_texture_index.find(t.get());
    if (it != m_texture_index.end()) return it->second;
    Object& o = *t;
    check_children(o, {});
    TextureDesc td;
    if (o.type == "bitmap") {
      std::string fn = get_string(o, "filename", "");
      if (fn.empty()) fail(o, "missing parameter 'filename'");
      bool raw = get_bool(o, "raw", false);
      Image img = read_image(resolve(o.file, fn), o.file + ":" + std::to_string(o.line), raw);
      td.type = RF_TEX_BITMAP;
      td.width = img.width;
      td.height = img.height;
      td.texels = std::move(img.rgb);
      std::string filter = get_string(o, "filter_type", "bilinear");
      if (filter != "bilinear" && filter != "nearest")
        fail(o, "filter_type '" + filter + "' is not bilinear or nearest");
      td.bilinear = filter == "bilinear";
      std::string wrap = get_string(o, "wrap_mode", "repeat");
      if (wrap == "repeat")
        td.wrap = RF_WRAP_REPEAT;
      else if (wrap == "mirror")
        td.wrap = RF_WRAP_MIRROR;
      else if (wrap == "clamp")
        td.wrap = RF_WRAP_CLAMP;
      else
        fail(o, "wrap_mode '" + wrap + "' is not repeat, mirror or clamp");
    } else if (o.type == "checkerboard") {
      td.type = RF_TEX_CHECKER;
      td.color0 = get_color(o, "color0", {0.4f, 0.4f, 0.4f});
      td.color1 = get_color(o, "color1", {0.2f, 0.2f, 0.2f});
    } else {
      fail(o, "unsupported texture (supported: bitmap, checkerboard)");
    }
    Mat4 m = get_transform(o, "to_uv");
    const float uv[6] = {m[0], m[1], m[3], m[4], m[5], m[7]};
    std::copy(uv, uv + 6, td.to_uv);
    check_used(o);
    m_scene.textures.push_back(std::move(td));
    int idx = static_cast<int>(m_scene.textures.size()) - 1;
    m_texture_index[t.get()] = idx;
    return idx;
  }

  void sensor(Object& s) {
    if (s.type != "perspective" && s.type != "thinlens")
      fail(s, "unsupported sensor (supported: perspective, thinlens)");
    check_children(s, {"film", "sampler"});
    CameraDesc& c = m_scene.camera;
    c.fov_degrees = get_float(s, "fov", 39.3077f);
    if (!(c.fov_degrees > 0 && c.fov_degrees < 180)) fail(s, "fov must be between 0 and 180 degrees");
    c.fov_axis = get_string(s, "fov_axis", "x");
    static const std::set<std::string> axes = {"x", "y", "diagonal", "smaller", "larger"};
    if (!axes.count(c.fov_axis)) fail(s, "fov_axis '" + c.fov_axis + "' is not x, y, diagonal, smaller or larger");
    Mat4 m = get_transform(s, "to_world");
    c.eye = xform_point(m, {0, 0, 0});
    float3 fwd = normv(xform_vector(m, {0, 0, 1})), up = normv(xform_vector(m, {0, 1, 0}));
    float3 left = normv(xform_vector(m, {1, 0, 0}));
    c.target = {c.eye.x + fwd.x, c.eye.y + fwd.y, c.eye.z + fwd.z};
    c.up = up;
    // A mirroring to_world turns Mitsuba's left vector into our right one.
    c.mirror = dotv(left, crossv(up, fwd)) < 0;
    if (s.type == "thinlens") {
      // Required here: a thin lens without them would not be the camera the file means.
      if (!s.props.count("aperture_radius") || !s.props.count("focus_distance"))
        fail(s, "a thinlens sensor needs aperture_radius and focus_distance");
      c.lens_radius = get_float(s, "aperture_radius", 0.0f);
      c.focus_distance = get_float(s, "focus_distance", 1.0f);
      if (!(c.lens_radius >= 0.0f)) fail(s, "aperture_radius must not be negative");
      if (!(c.focus_distance > 0.0f)) fail(s, "focus_distance must be positive");
    }
    for (auto& f : children_of(s, "film")) film(*f);
    for (auto& sm : children_of(s, "sampler")) sampler(*sm);
    check_used(s);
  }

  void film(Object& f) {
    if (f.type != "hdrfilm") fail(f, "unsupported film (supported: hdrfilm)");
    check_children(f, {"rfilter"});
    int w = get_int(f, "width", 768), h = get_int(f, "height", 576);
    if (w < 1 || h < 1 || w > 65535 || h > 65535) fail(f, "width and height must be between 1 and 65535");
    m_scene.default_width = w;
    m_scene.default_height = h;
    std::string pf = get_string(f, "pixel_format", "rgb");
    if (pf != "rgb" && pf != "rgba") fail(f, "pixel_format '" + pf + "' is not supported (rgb, rgba)");
    for (auto& r : children_of(f, "rfilter")) {
      if (r->type != "box") fail(*r, "unsupported reconstruction filter (supported: box)");
      check_children(*r, {});
      check_used(*r);
    }
    check_used(f);
  }

  void sampler(Object& s) {
    static const std::set<std::string> types = {"independent", "stratified", "multijitter",
                                                "orthogonal",  "ldsampler",  "low_discrepancy"};
    if (!types.count(s.type)) fail(s, "unknown sampler");
    check_children(s, {});
    int spp = get_int(s, "sample_count", 4);
    if (spp < 1) fail(s, "sample_count must be at least 1");
    m_scene.hints.spp = static_cast<uint64_t>(spp);
    if (s.props.count("seed")) {
      m_scene.hints.seed = static_cast<uint32_t>(get_int(s, "seed", 0));
      m_scene.hints.has_seed = true;
    }
    check_used(s);
  }

  void integrator(Object& i) {
    static const std::map<std::string, std::string> types = {
        {"path", "pt"}, {"ptracer", "lt"}, {"ibpt", "ibpt"}, {"bdpt", "ibpt"}};
    auto it = types.find(i.type);
    if (it == types.end()) fail(i, "unsupported integrator (supported: path, ptracer, ibpt, bdpt)");
    check_children(i, {});
    m_scene.hints.integrator = it->second;
    int md = get_int(i, "max_depth", -1);
    if (md == 0 || md < -1) fail(i, "max_depth must be -1 (unlimited) or at least 1");
    m_scene.hints.max_depth = md == -1 ? 1024 : md;
    int rr = get_int(i, "rr_depth", 5);
    if (rr < 1) fail(i, "rr_depth must be at least 1");
    m_scene.hints.rr_depth = rr;
    if (get_bool(i, "hide_emitters", false)) fail(i, "hide_emitters is not supported");
    check_used(i);
  }

  void shape(Object& s) {
    check_children(s, {"bsdf", "emitter"});
    Mesh mesh;
    Mat4 m = get_transform(s, "to_world");
    bool flip = get_bool(s, "flip_normals", false);
    if (s.type == "obj" || s.type == "ply") {
      std::string fn = get_string(s, "filename", "");
      if (fn.empty()) fail(s, "missing parameter 'filename'");
      std::string where = s.file + ":" + std::to_string(s.line);
      // Mitsuba flips the v of OBJ texture coordinates by default (flip_tex_coords), not PLY's.
      bool flip_v = s.type == "obj" ? get_bool(s, "flip_tex_coords", true) : false;
      mesh = load_mesh_file(resolve(s.file, fn), where, flip_v);
      if (get_bool(s, "face_normals", false)) mesh.normals.clear();
    } else if (s.type == "rectangle") {
      mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
      mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      mesh.indices = {0, 1, 2, 0, 2, 3};
    } else if (s.type == "cube") {
      // Mitsuba's unit cube: 24 vertices (4 per face, flat), its texture coordinates and winding.
      static const float P[24][3] = {{1, -1, -1}, {1, -1, 1},   {-1, -1, 1}, {-1, -1, -1}, {1, 1, -1},   {-1, 1, -1},
                                     {-1, 1, 1},  {1, 1, 1},    {1, -1, -1}, {1, 1, -1},   {1, 1, 1},    {1, -1, 1},
                                     {1, -1, 1},  {1, 1, 1},    {-1, 1, 1},  {-1, -1, 1},  {-1, -1, 1},  {-1, 1, 1},
                                     {-1, 1, -1}, {-1, -1, -1}, {1, 1, -1},  {1, -1, -1},  {-1, -1, -1}, {-1, 1, -1}};
      static const float T[4][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
      for (int v = 0; v < 24; ++v) {
        mesh.positions.push_back({P[v][0], P[v][1], P[v][2]});
        mesh.uvs.push_back({T[v % 4][0], T[v % 4][1]});
      }
      for (uint32_t f = 0; f < 6; ++f)
        mesh.indices.insert(mesh.indices.end(), {4 * f, 4 * f + 1, 4 * f + 2, 4 * f + 3, 4 * f, 4 * f + 2});
    } else if (s.type == "disk") {
      // Mitsuba's uv: (radius, angle / 2 pi). The rim's first vertex is repeated at angle 2 pi
      // and the centre once per segment (at its middle angle), so that v does not wrap inside a
      // triangle.
      const int n = 128;
      for (int k = 0; k <= n; ++k) {
        float a = 2.0f * RF_PI * k / n;
        mesh.positions.push_back({k == n ? 1.0f : std::cos(a), k == n ? 0.0f : std::sin(a), 0});
        mesh.normals.push_back({0, 0, 1});
        mesh.uvs.push_back({1.0f, static_cast<float>(k) / n});
      }
      for (int k = 0; k < n; ++k) {
        uint32_t c = static_cast<uint32_t>(mesh.positions.size());
        mesh.positions.push_back({0, 0, 0});
        mesh.normals.push_back({0, 0, 1});
        mesh.uvs.push_back({0.0f, (k + 0.5f) / n});
        mesh.indices.insert(mesh.indices.end(), {c, static_cast<uint32_t>(k), static_cast<uint32_t>(k + 1)});
      }
    } else if (s.type == "sphere") {
      Property* cp = find(s, "center", {"point"});
      float3 c = cp ? cp->vec : float3{0, 0, 0};
      float r = get_float(s, "radius", 1.0f);
      if (!(r > 0)) fail(s, "radius must be positive");
      const int rings = 64, segs = 128;
      for (int i = 0; i <= rings; ++i) {
        float th = RF_PI * i / rings;
        for (int j = 0; j <= segs; ++j) {
          float ph = 2.0f * RF_PI * j / segs;
          float3 nn{std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
          mesh.positions.push_back({c.x + r * nn.x, c.y + r * nn.y, c.z + r * nn.z});
          mesh.normals.push_back(nn);
          mesh.uvs.push_back(
              {static_cast<float>(j) / segs, static_cast<float>(i) / rings});  // (phi / 2 pi, theta / pi)
        }
      }
      for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segs; ++j) {
          uint32_t a = i * (segs + 1) + j, b = a + segs + 1;
          mesh.indices.insert(mesh.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    } else {
      fail(s, "unsupported shape (supported: obj, ply, rectangle, cube, sphere, disk)");
    }
    for (float3& p : mesh.positions) p = xform_point(m, p);
    for (float3& n : mesh.normals) n = xform_normal(m, n);
    if (det3(m) < 0) flip = !flip;  // a mirroring transform reverses the winding
    if (flip) {
      for (size_t i = 0; i < mesh.indices.size(); i += 3) std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
      for (float3& n : mesh.normals) n = {-n.x, -n.y, -n.z};
    }
    auto bsdfs = children_of(s, "bsdf");
    if (bsdfs.size() > 1) fail(s, "more than one <bsdf>");
    if (bsdfs.empty()) {
      // Mitsuba's default: diffuse, reflectance 0.5, one-sided; black on an emitter.
      bool emits = !children_of(s, "emitter").empty();
      int& def = emits ? m_default_emitter_material : m_default_material;
      if (def < 0) {
        MaterialDesc md;
        md.two_sided = false;
        if (emits) md.albedo = {0, 0, 0};
        m_scene.materials.push_back(md);
        def = static_cast<int>(m_scene.materials.size()) - 1;
      }
      mesh.material = def;
    } else {
      mesh.material = material(bsdfs[0]);
    }
    auto emitters = children_of(s, "emitter");
    if (emitters.size() > 1) fail(s, "more than one <emitter>");
    if (!emitters.empty()) {
      Object& e = *emitters[0];
      if (e.type != "area") fail(e, "only area emitters can be attached to a shape");
      check_children(e, {});
      mesh.emission = get_color(e, "radiance", {1, 1, 1});
      check_used(e);
    }
    check_used(s);
    m_scene.meshes.push_back(std::move(mesh));
  }

  void emitter(Object& e) {
    if (e.type == "area") fail(e, "an area emitter must be nested in a <shape>");
    if (e.type == "directional") {
      check_children(e, {});
      DirectionalLightDesc dl;
      Property* dp = find(e, "direction", {"vector"});
      Mat4 m = get_transform(e, "to_world");
      if (dp && e.props.count("to_world")) fail(e, "give direction or to_world, not both");
      dl.direction = dp ? dp->vec : xform_vector(m, {0, 0, 1});
      if (!(dotv(dl.direction, dl.direction) > 0)) fail(e, "the direction is zero");
      dl.irradiance = get_color(e, "irradiance", {1, 1, 1});
      check_used(e);
      m_scene.directional_lights.push_back(dl);
      return;
    }
    if (e.type == "constant" || e.type == "envmap") {
      check_children(e, {});
      if (m_scene.environment.present) fail(e, "more than one environment emitter (constant or envmap)");
      EnvironmentDesc& env = m_scene.environment;
      env.present = true;
      if (e.type == "constant") {
        env.radiance = get_color(e, "radiance", {1, 1, 1});
      } else {
        std::string fn = get_string(e, "filename", "");
        if (fn.empty()) fail(e, "missing parameter 'filename'");
        Image img = read_image(resolve(e.file, fn), e.file + ":" + std::to_string(e.line), false);
        if (img.width < 2 || img.height < 3) fail(e, "the environment map must be at least 2x3 pixels");
        TextureDesc td;
        td.width = img.width;
        td.height = img.height;
        td.texels = std::move(img.rgb);
        m_scene.textures.push_back(std::move(td));
        env.texture = static_cast<int>(m_scene.textures.size()) - 1;
        float sc = get_float(e, "scale", 1.0f);
        if (!(sc >= 0.0f)) fail(e, "scale must not be negative");
        env.radiance = {sc, sc, sc};
        Mat4 m = get_transform(e, "to_world");
        // to_world must be a rotation: its transpose maps world directions into the map's frame
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            double d = 0;
            for (int k = 0; k < 3; ++k) d += m[4 * k + r] * m[4 * k + c];
            if (std::fabs(d - (r == c ? 1.0 : 0.0)) > 1e-3) fail(e, "to_world of an envmap must be a rotation");
            env.to_local[3 * r + c] = m[4 * c + r];
          }
      }
      check_used(e);
      return;
    }
    if (e.type != "point" && e.type != "spot")
      fail(e, "unsupported emitter (supported: area in a shape, point, spot, directional, constant, envmap)");
    check_children(e, {});
    PointLightDesc pl;
    Property* pos = e.type == "point" ? find(e, "position", {"point"}) : nullptr;
    Mat4 m = get_transform(e, "to_world");
    if (pos && e.props.count("to_world")) fail(e, "give position or to_world, not both");
    pl.position = pos ? pos->vec : xform_point(m, {0, 0, 0});
    pl.intensity = get_color(e, "intensity", {1, 1, 1});
    if (e.type == "spot") {
      pl.axis = normv(xform_vector(m, {0, 0, 1}));
      pl.cutoff_degrees = get_float(e, "cutoff_angle", 20.0f);
      pl.beam_degrees = get_float(e, "beam_width", pl.cutoff_degrees * 0.75f);
      if (!(pl.cutoff_degrees > 0 && pl.cutoff_degrees < 90)) fail(e, "cutoff_angle must be between 0 and 90 degrees");
      if (!(pl.beam_degrees > 0 && pl.beam_degrees <= pl.cutoff_degrees))
        fail(e, "beam_width must be between 0 and cutoff_angle");
    }
    check_used(e);
    m_scene.point_lights.push_back(pl);
  }

  void build() {
    bool have_sensor = false;
    for (auto& o : m_top) {
      if (o->tag == "shape") {
        shape(*o);
      } else if (o->tag == "bsdf") {
        material(o);  // also checks a BSDF that no shape references
      } else if (o->tag == "sensor") {
        if (have_sensor) fail(*o, "more than one <sensor>");
        have_sensor = true;
        sensor(*o);
      } else if (o->tag == "integrator") {
        integrator(*o);
      } else if (o->tag == "emitter") {
        emitter(*o);
      } else if (o->tag == "texture") {
        texture(o);  // also checks a texture that no BSDF references
      }
    }
    if (!have_sensor) throw SceneError(m_scene.name + ": the scene has no <sensor>; rayfilm needs a camera");
    if (m_scene.meshes.empty()) throw SceneError(m_scene.name + ": the scene has no shapes");
    if (m_scene.materials.empty()) m_scene.materials.push_back(MaterialDesc{});
  }

  const std::map<std::string, std::string>& m_defines;
  std::map<std::string, std::string> m_vars = m_defines;
  Scene m_scene;
  std::vector<std::unique_ptr<tinyxml2::XMLDocument>> m_docs;
  std::vector<ObjectPtr> m_top;
  std::map<std::string, ObjectPtr> m_ids;
  std::set<std::string> m_all_ids;
  std::map<const Object*, int> m_bsdf_index;
  std::map<const Object*, int> m_texture_index;
  int m_default_material = -1;
  int m_default_emitter_material = -1;
  int m_include_depth = 0;
};

}  // namespace

Mesh load_mesh_file(const std::string& path, const std::string& where, bool flip_v) {
  struct stat sb;
  if (stat(path.c_str(), &sb) != 0) throw SceneError(where + ": mesh file " + path + " does not exist");
  Assimp::Importer imp;
  const aiScene* sc = imp.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                             aiProcess_SortByPType | aiProcess_PreTransformVertices);
  if (!sc || !sc->mRootNode)
    throw SceneError(where + ": cannot read mesh " + path + ": " + std::string(imp.GetErrorString()));
  Mesh m;
  bool all_normals = true, all_uvs = true;
  for (unsigned mi = 0; mi < sc->mNumMeshes; ++mi) {
    all_normals = all_normals && sc->mMeshes[mi]->HasNormals();
    all_uvs = all_uvs && sc->mMeshes[mi]->HasTextureCoords(0);
  }
  for (unsigned mi = 0; mi < sc->mNumMeshes; ++mi) {
    const aiMesh* am = sc->mMeshes[mi];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      m.positions.push_back({am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z});
      if (all_normals) m.normals.push_back({am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z});
      if (all_uvs) {
        const aiVector3D& t = am->mTextureCoords[0][v];
        m.uvs.push_back({t.x, flip_v ? 1.0f - t.y : t.y});
      }
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      m.indices.insert(m.indices.end(), {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (m.indices.empty()) throw SceneError(where + ": mesh " + path + " has no triangles");
  if (m.normals.empty()) {
    // As Mitsuba does for meshes without normals (unless face_normals is set): vertex normals
    // from the adjacent faces weighted by their angle at the vertex (Thuermer and Wuethrich,
    // "Computing vertex normals from polygonal facets", JGT 1998).
    m.normals.assign(m.positions.size(), float3{0, 0, 0});
    for (size_t i = 0; i < m.indices.size(); i += 3) {
      const uint32_t id[3] = {m.indices[i], m.indices[i + 1], m.indices[i + 2]};
      float3 n = crossv(sub(m.positions[id[1]], m.positions[id[0]]), sub(m.positions[id[2]], m.positions[id[0]]));
      if (!(dotv(n, n) > 0)) continue;
      n = normv(n);
      for (int k = 0; k < 3; ++k) {
        float3 a = sub(m.positions[id[(k + 1) % 3]], m.positions[id[k]]);
        float3 b = sub(m.positions[id[(k + 2) % 3]], m.positions[id[k]]);
        float la = std::sqrt(dotv(a, a)), lb = std::sqrt(dotv(b, b));
        if (!(la > 0 && lb > 0)) continue;
        float angle = std::acos(std::fmax(-1.0f, std::fmin(1.0f, dotv(a, b) / (la * lb))));
        float3& acc = m.normals[id[k]];
        acc = {acc.x + n.x * angle, acc.y + n.y * angle, acc.z + n.z * angle};
      }
    }
    for (float3& n : m.normals) n = dotv(n, n) > 0 ? normv(n) : float3{0, 0, 0};
  }
  return m;
}

Scene load_mitsuba_xml(const std::string& path, const std::map<std::string, std::string>& defines) {
  return Loader(defines).load(path);
}

Scene load_mesh_scene(const std::string& path) {
  Scene s;
  size_t sl = path.find_last_of('/');
  s.name = path.substr(sl == std::string::npos ? 0 : sl + 1);
  s.name = s.name.substr(0, s.name.find_last_of('.'));
  Mesh mesh = load_mesh_file(path, path);
  MaterialDesc md;
  md.albedo = {0.7f, 0.7f, 0.7f};
  md.two_sided = true;
  s.materials = {md, MaterialDesc{}};
  mesh.material = 0;
  float3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  for (const float3& p : mesh.positions) {
    lo = {std::fmin(lo.x, p.x), std::fmin(lo.y, p.y), std::fmin(lo.z, p.z)};
    hi = {std::fmax(hi.x, p.x), std::fmax(hi.y, p.y), std::fmax(hi.z, p.z)};
  }
  float3 c{(lo.x + hi.x) / 2, (lo.y + hi.y) / 2, (lo.z + hi.z) / 2};
  float3 ext = sub(hi, lo);
  float radius = 0.5f * std::sqrt(dotv(ext, ext));
  if (!(radius > 0)) throw SceneError(path + ": the mesh has no extent");
  // Camera on +z of the bounding sphere (y up), far enough for the sphere to fill the view.
  s.camera.fov_degrees = 40.0f;
  float dist = radius / std::sin(0.5f * 40.0f * RF_PI / 180.0f) * 1.05f;
  s.camera.eye = {c.x, c.y + 0.3f * radius, c.z + dist};
  s.camera.target = c;
  s.camera.up = {0, 1, 0};
  // A square area light behind and above the camera, facing the mesh.
  Mesh light;
  light.material = 1;
  light.emission = {3.0f, 3.0f, 3.0f};
  float3 lc{c.x + 0.5f * dist, c.y + 1.2f * dist, c.z + dist};
  float3 w = normv(sub(c, lc)), u = normv(crossv(w, float3{0, 1, 0})), v = crossv(u, w);
  float hs = radius;
  auto P = [&](float a, float b) {
    return float3{lc.x + a * u.x + b * v.x, lc.y + a * u.y + b * v.y, lc.z + a * u.z + b * v.z};
  };
  light.positions = {P(-hs, -hs), P(-hs, hs), P(hs, hs), P(hs, -hs)};
  light.indices = {0, 1, 2, 0, 2, 3};
  // wind so that the normal cross(e1, e2) points along w (toward the mesh)
  float3 e1 = sub(light.positions[1], light.positions[0]), e2 = sub(light.positions[2], light.positions[0]);
  if (dotv(crossv(e1, e2), w) < 0) light.indices = {0, 2, 1, 0, 3, 2};
  s.meshes = {mesh, light};
  return s;
}

}  // namespace rf
