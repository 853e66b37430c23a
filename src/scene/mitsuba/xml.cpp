#include "scene/mitsuba/xml.h"

#include <sys/stat.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>
#include <string_view>
#include <unordered_map>

#include "scene/mitsuba/transform.h"

namespace rf::mitsuba {
namespace {

// Mitsuba's limit on nested includes (ParserConfig::max_include_depth), and rayfilm's on
// their total, so that a fan-out of includes cannot take all memory.
constexpr int kMaxIncludeDepth = 15;
constexpr int kMaxFiles = 4096;
constexpr size_t kMaxTotalBytes = size_t{1} << 30;
// Parameter substitution: an attribute at most 16 MiB long once substituted (a spectrum of a
// hundred thousand pairs is about 2 MiB), and at most 2^30 steps for the whole scene (seconds).
constexpr size_t kMaxSubstitutedBytes = size_t{16} << 20;
constexpr uint64_t kMaxSubstitutionWork = uint64_t{1} << 30;
// Objects within objects, nested or by reference: a BSDF wrapping another's wrapper is a few
// levels deep; every stage after the parser follows the chain by recursion.
constexpr size_t kMaxObjectDepth = 100;

// Why `p` cannot be read as a file: "does not exist", "is a directory", "is not a regular file"
// (a FIFO would block the parser forever); empty when it is one.
std::string file_problem(const std::string& p) {
  struct stat sb;
  if (stat(p.c_str(), &sb) != 0) return "does not exist";
  if (S_ISDIR(sb.st_mode)) return "is a directory";
  if (!S_ISREG(sb.st_mode)) return "is not a regular file (a FIFO, socket or device)";
  return "";
}
bool dir_exists(const std::string& p) {
  struct stat sb;
  return stat(p.c_str(), &sb) == 0 && S_ISDIR(sb.st_mode);
}
std::string dir_of(const std::string& path) {
  size_t s = path.find_last_of('/');
  if (s == std::string::npos) return ".";
  return s == 0 ? "/" : path.substr(0, s);
}
std::string join(const std::string& dir, const std::string& name) {
  if (dir.empty() || dir == ".") return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

[[noreturn]] void fail_at(const std::string& file, int line, const std::string& what) {
  throw SceneError(file + ":" + std::to_string(line) + ": " + what);
}

// Mitsuba's camel_to_underscore_case (files of version < 2.0): "intIOR" -> "int_ior".
std::string camel_to_underscore(const std::string& in) {
  std::string r;
  for (size_t i = 0; i < in.size(); ++i) {
    char c = in[i];
    if (i > 0 && std::islower(static_cast<unsigned char>(in[i - 1])) && std::isupper(static_cast<unsigned char>(c))) {
      r += '_';
      r += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      while (i + 1 < in.size() && std::isupper(static_cast<unsigned char>(in[i + 1])))
        r += static_cast<char>(std::tolower(static_cast<unsigned char>(in[++i])));
    } else {
      r += c;
    }
  }
  return r;
}

struct Version {
  int major = 0, minor = 0, patch = 0;
};
bool parse_version(const std::string& s, Version& v) {
  int parts[3] = {0, 0, 0}, n = 0;
  size_t i = 0;
  while (i < s.size() && n < 3) {
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
    long x = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) {
      x = x * 10 + (s[i++] - '0');
      if (x > 100000) return false;
    }
    parts[n++] = static_cast<int>(x);
    if (i < s.size() && s[i] == '.')
      ++i;
    else
      break;
  }
  if (i != s.size() || n == 0) return false;
  v = {parts[0], parts[1], parts[2]};
  return true;
}

const std::set<std::string>& object_tags() {
  static const std::set<std::string> t = {"shape",   "bsdf",    "texture",    "emitter", "sensor", "film",
                                          "rfilter", "sampler", "integrator", "medium",  "phase",  "volume"};
  return t;
}
const std::set<std::string>& property_tags() {
  static const std::set<std::string> t = {"float",    "integer", "boolean", "string",   "rgb",
                                          "spectrum", "point",   "vector",  "transform"};
  return t;
}

// The parameters given on the command line and by <default>s, substituted as Mitsuba does.
struct Parameter {
  std::string key;  // "$name"
  std::string value;
  bool from_command_line = false;
  bool used = false;
};

class Parser {
 public:
  Parser(Document& doc, const std::map<std::string, std::string>& defines) : m_doc(doc) {
    for (const auto& [k, v] : defines) add_parameter(k, v, true);
  }

  void parse_main(const std::string& path) {
    m_doc.main_file = path;
    if (const std::string why = file_problem(path); !why.empty()) throw SceneError(path + ": scene file " + why);
    m_doc.search.prepend(dir_of(path));
    m_doc.files.push_back({path, "the scene file"});
    parse_file(path, m_doc.search, nullptr, "", 0);
    resolve_references();
    for (const auto& [order, p] : m_params)
      if (p.from_command_line && !p.used)
        throw SceneError(path + ": -D " + p.key.substr(1) + "=" + p.value + ": the scene has no parameter " + p.key);
  }

 private:
  // ---------------------------------------------------------------- parameters
  // Mitsuba's order of substitution: the longest key first, then in order of definition.
  using Order = std::pair<size_t, uint64_t>;  // (SIZE_MAX - key length, definition number)
  void add_parameter(const std::string& name, const std::string& value, bool cli) {
    Parameter p{"$" + name, value, cli, false};
    const Order at{SIZE_MAX - p.key.size(), m_defined++};
    m_exact = m_exact && name.find('$') == std::string::npos && value.find('$') == std::string::npos;
    m_by_name[name] = at;
    m_lengths.insert(p.key.size());
    m_params.emplace(at, std::move(p));
  }
  bool has_parameter(const std::string& name) const { return m_by_name.count(name) != 0; }

  // Counts work and bytes against the scene's bounds, so that defaults that expand each other
  // (ten of ten copies each: 10^10 bytes from a 1.3 KB file) or a hundred thousand of them end
  // with a located error, not an exhausted machine.
  void charge(const std::string& file, int line, size_t work, size_t bytes, size_t limit) {
    m_work += work;
    if (m_work > kMaxSubstitutionWork)
      fail_at(file, line,
              "substituting <default> values takes more than " + std::to_string(kMaxSubstitutionWork) + " steps (" +
                  std::to_string(m_params.size()) + " parameters)");
    if (bytes > limit)
      fail_at(file, line,
              "substituting <default> values makes this attribute longer than " +
                  std::to_string(kMaxSubstitutedBytes >> 20) + " MiB (defaults that expand each other?)");
  }

  // Mitsuba's substitution: each parameter in order replaces every occurrence of its key not
  // escaped by a backslash, skipping what it put in. Where no name or value holds a '$' and the
  // attribute has no "$$", only the keys found at the attribute's own '$'s can match (values
  // bring in no '$'), so those are all that are tried, in the same order: the same result in
  // time linear in the attribute and the number of key lengths, not in the parameters.
  std::string substitute(const std::string& file, int line, std::string v) {
    if (v.find('$') == std::string::npos) return v;
    const size_t limit = std::max(kMaxSubstitutedBytes, v.size());
    std::vector<Parameter*> candidates;
    if (m_exact && v.find("$$") == std::string::npos) {
      std::vector<Order> found;
      for (size_t pos = v.find('$'); pos != std::string::npos; pos = v.find('$', pos + 1))
        for (const size_t len : m_lengths) {  // shortest first; each a hash lookup
          charge(file, line, len, v.size(), limit);
          if (pos + len > v.size()) break;
          auto it = m_by_name.find(std::string_view(v).substr(pos + 1, len - 1));
          if (it != m_by_name.end()) found.push_back(it->second);
        }
      std::sort(found.begin(), found.end());
      found.erase(std::unique(found.begin(), found.end()), found.end());
      for (const Order& o : found) candidates.push_back(&m_params.at(o));
    } else {
      for (auto& [order, p] : m_params) candidates.push_back(&p);
    }
    std::string out;
    for (Parameter* pp : candidates) {
      Parameter& p = *pp;
      out.clear();
      size_t from = 0;  // v[from, ...) is not yet copied to `out`
      for (size_t pos = v.find(p.key); pos != std::string::npos; pos = v.find(p.key, pos)) {
        out.append(v, from, pos - from);
        if (!out.empty() && out.back() == '\\') {  // what precedes it now, a value put in or not
          out += p.key;                            // escaped: kept as it is
        } else {
          out += p.value;
          p.used = true;
        }
        pos += p.key.size();
        from = pos;
        charge(file, line, p.key.size() + p.value.size(), out.size() + (v.size() - from), limit);
      }
      out.append(v, from, std::string::npos);
      v.swap(out);
      charge(file, line, v.size(), v.size(), limit);
    }
    m_substituted += v.size();
    if (m_substituted > kMaxTotalBytes)
      fail_at(file, line, "the scene's attributes exceed 1 GiB in all once <default> values are substituted");
    for (size_t pos = 0; (pos = v.find('$', pos)) != std::string::npos; ++pos) {
      if (pos > 0 && v[pos - 1] == '\\') continue;
      size_t end = pos + 1;
      while (end < v.size() && (std::isalnum(static_cast<unsigned char>(v[end])) || v[end] == '_')) ++end;
      fail_at(file, line, "undefined variable '" + v.substr(pos, end - pos) + "' (give it a <default> or -D)");
    }
    for (size_t pos = 0; (pos = v.find("\\$", pos)) != std::string::npos; ++pos) v.erase(pos, 1);
    return v;
  }

  // Checks that `e` has only the attributes in `allowed`; returns them substituted.
  std::map<std::string, std::string> attributes(const std::string& file, const tinyxml2::XMLElement* e,
                                                std::initializer_list<const char*> allowed) {
    std::map<std::string, std::string> a;
    for (const tinyxml2::XMLAttribute* at = e->FirstAttribute(); at; at = at->Next()) {
      bool ok = false;
      for (const char* k : allowed) ok = ok || std::string(k) == at->Name();
      if (!ok)
        fail_at(file, e->GetLineNum(), "<" + std::string(e->Name()) + ">: unknown attribute '" + at->Name() + "'");
      a[at->Name()] = substitute(file, e->GetLineNum(), at->Value());
    }
    return a;
  }
  static std::string required(const std::string& file, const tinyxml2::XMLElement* e,
                              const std::map<std::string, std::string>& a, const char* key) {
    auto it = a.find(key);
    if (it == a.end())
      fail_at(file, e->GetLineNum(), "<" + std::string(e->Name()) + ">: missing attribute '" + key + "'");
    return it->second;
  }

  // ---------------------------------------------------------------- files
  // Parses one file into `parent` (nullptr: the scene's top level). `search` is the search
  // path in effect for this file: <path> adds to it, and for an include it is a copy that
  // also holds the including file's folder (Mitsuba's), dropped when the include ends.
  void parse_file(const std::string& path, SearchPath& search, Object* parent, const std::string& name, int depth) {
    if (++m_files > kMaxFiles)
      throw SceneError(path + ": more than " + std::to_string(kMaxFiles) + " scene files included");
    struct stat sb;
    if (stat(path.c_str(), &sb) == 0) m_bytes += static_cast<size_t>(sb.st_size);
    if (m_bytes > kMaxTotalBytes) throw SceneError(path + ": the scene's files exceed 1 GiB in all (includes)");
    auto doc = std::make_unique<tinyxml2::XMLDocument>();
    if (doc->LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
      std::string err = doc->ErrorStr() ? doc->ErrorStr() : "unreadable";
      throw SceneError(path + ":" + std::to_string(doc->ErrorLineNum()) + ": malformed XML: " + err);
    }
    const tinyxml2::XMLElement* root = doc->RootElement();
    if (!root) fail_at(path, 1, "the file has no root element");
    // tinyxml2 keeps what follows the root element; Mitsuba (pugixml) refuses it.
    if (const tinyxml2::XMLElement* second = root->NextSiblingElement())
      fail_at(path, second->GetLineNum(),
              std::string("<") + second->Name() + ">: a second root element (a file holds one <scene>)");
    no_text(path, doc.get());
    std::string tag = root->Name();
    const bool is_scene = tag == "scene";
    if (!is_scene && !object_tags().count(tag))
      fail_at(path, root->GetLineNum(), "<" + tag + ">: the root element must be <scene> or a plugin element");
    if (!parent && depth == 0 && !is_scene) fail_at(path, root->GetLineNum(), "the root element must be <scene>");
    const char* version_attr = root->Attribute("version");
    if (!version_attr)
      fail_at(path, root->GetLineNum(),
              "<" + tag + ">: missing attribute 'version' (Mitsuba requires it, e.g. \"3.0.0\")");
    Version v;
    std::string vs = substitute(path, root->GetLineNum(), version_attr);
    if (!parse_version(vs, v)) fail_at(path, root->GetLineNum(), "<" + tag + ">: '" + vs + "' is not a version number");
    const bool upgrade = v.major < 2;  // Mitsuba 0.x files: parameter names as Mitsuba renames them
    if (is_scene) {
      attributes(path, root, {"version"});
      for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement())
        parse_element(path, e, search, parent, depth, upgrade, true);
    } else {
      ObjectPtr o = parse_object(path, root, search, depth, upgrade, /*root_version=*/true);
      o->name = o->name.empty() ? name : o->name;
      attach(parent, o, path, root->GetLineNum());
    }
    m_docs.push_back(std::move(doc));
  }

  // Text where only elements belong (stray words, a pasted value outside its attribute) is an
  // error, as in Mitsuba, not silently skipped; comments and whitespace are fine.
  static void no_text(const std::string& file, const tinyxml2::XMLNode* n) {
    for (const tinyxml2::XMLNode* c = n->FirstChild(); c; c = c->NextSibling()) {
      if (const tinyxml2::XMLText* t = c->ToText()) {
        std::string v = t->Value() ? t->Value() : "";
        const size_t b = v.find_first_not_of(" \t\r\n");
        if (b != std::string::npos) {
          v = v.substr(b, v.find_last_not_of(" \t\r\n") - b + 1);
          if (v.size() > 40) v = v.substr(0, 37) + "...";
          fail_at(file, c->GetLineNum(), "unexpected text '" + v + "' (only elements belong here)");
        }
      } else if (c->ToElement()) {
        no_text(file, c);
      }
    }
  }

  void attach(Object* parent, const ObjectPtr& o, const std::string& file, int line) {
    if (parent)
      parent->children.push_back(Child{o->name, o, "", file, line});
    else
      m_doc.top.push_back(o);
  }

  // An element directly inside <scene> (parent null) or inside an object.
  void parse_element(const std::string& file, const tinyxml2::XMLElement* e, SearchPath& search, Object* parent,
                     int depth, bool upgrade, bool scene_level) {
    std::string tag = e->Name();
    int line = e->GetLineNum();
    if (tag == "default") {
      auto a = attributes(file, e, {"name", "value"});
      std::string name = required(file, e, a, "name"), value = required(file, e, a, "value");
      if (name.empty()) fail_at(file, line, "<default>: the name is empty");
      if (!has_parameter(name)) add_parameter(name, value, false);
      return;
    }
    if (tag == "include") {
      auto a = attributes(file, e, {"filename", "name"});
      std::string fn = required(file, e, a, "filename");
      if (depth + 1 >= kMaxIncludeDepth)
        fail_at(file, line,
                "<include>: includes nested more than " + std::to_string(kMaxIncludeDepth) + " deep (a cycle?)");
      SearchPath inner = search;
      inner.prepend(dir_of(file));
      std::string inc = inner.resolve(fn);
      if (const std::string why = file_problem(inc); !why.empty())
        fail_at(file, line,
                "<include>: file " + fn + " " + why +
                    (why == "does not exist" ? " (searched " + inner.describe() + ")" : inc == fn ? "" : " (" + inc + ")"));
      m_doc.files.push_back({inc, file + ":" + std::to_string(line) + ", an include"});
      parse_file(inc, inner, parent, a.count("name") ? a["name"] : "", depth + 1);
      return;
    }
    if (tag == "path") {
      auto a = attributes(file, e, {"value"});
      if (!scene_level || parent) fail_at(file, line, "<path>: only allowed directly inside <scene>");
      std::string p = required(file, e, a, "value");
      std::string dir = p;
      if (p.empty() || p[0] != '/') {
        dir = join(dir_of(file), p);
        if (!dir_exists(dir)) dir = search.resolve(p);
      }
      if (!dir_exists(dir)) fail_at(file, line, "<path>: folder " + p + " does not exist");
      search.prepend(dir);
      return;
    }
    if (tag == "alias") {
      auto a = attributes(file, e, {"id", "as"});
      std::string id = required(file, e, a, "id"), as = required(file, e, a, "as");
      m_aliases.push_back({id, as, file, line});
      return;
    }
    if (tag == "ref") {
      if (!parent) fail_at(file, line, "<ref>: a reference belongs inside an object (a <shape>, <bsdf>, ...)");
      auto a = attributes(file, e, {"id", "name"});
      parent->children.push_back(
          Child{a.count("name") ? a["name"] : "", nullptr, required(file, e, a, "id"), file, line});
      if (e->FirstChildElement()) fail_at(file, line, "<ref>: unexpected child element");
      return;
    }
    if (object_tags().count(tag)) {
      ObjectPtr o = parse_object(file, e, search, depth, upgrade, false);
      attach(parent, o, file, line);
      return;
    }
    if (property_tags().count(tag)) {
      if (!parent) fail_at(file, line, "<" + tag + ">: a parameter belongs inside an object, not directly in <scene>");
      parse_property(file, e, *parent, upgrade, search);
      return;
    }
    if (tag == "translate" || tag == "rotate" || tag == "scale" || tag == "lookat" || tag == "matrix")
      fail_at(file, line, "<" + tag + ">: a transform operation belongs inside <transform>");
    if (!parent)
      fail_at(file, line,
              "<" + tag +
                  ">: not allowed at the top level of a scene (supported: shape, bsdf, texture, emitter, sensor, " +
                  "integrator, default, include, path, alias)");
    fail_at(file, line, "<" + tag + ">: unknown element inside <" + parent->tag + ">");
  }

  ObjectPtr parse_object(const std::string& file, const tinyxml2::XMLElement* e, SearchPath& search, int depth,
                         bool upgrade, bool root_version) {
    auto o = std::make_shared<Object>();
    o->tag = e->Name();
    o->line = e->GetLineNum();
    o->file = file;
    auto a = root_version ? attributes(file, e, {"type", "id", "name", "version"})
                          : attributes(file, e, {"type", "id", "name"});
    o->type = required(file, e, a, "type");
    o->id = a.count("id") ? a["id"] : "";
    o->name = a.count("name") ? a["name"] : "";
    if (!o->id.empty()) {
      auto it = m_doc.ids.find(o->id);
      if (it != m_doc.ids.end())
        o->fail("id '" + o->id + "' is defined twice (first at " + it->second->file + ":" +
                std::to_string(it->second->line) + ")");
      m_doc.ids[o->id] = o;
    }
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
      parse_element(file, c, search, o.get(), depth, upgrade, false);
    if (upgrade) upgrade_from_v1(*o);
    return o;
  }

  void parse_property(const std::string& file, const tinyxml2::XMLElement* c, Object& o, bool upgrade,
                      const SearchPath& search) {
    std::string tag = c->Name();
    int line = c->GetLineNum();
    Property p;
    p.kind = tag;
    p.line = line;
    p.file = file;
    std::string name;
    if (tag == "point" || tag == "vector") {
      auto pa = attributes(file, c, {"name", "value", "x", "y", "z"});
      name = required(file, c, pa, "name");
      if (pa.count("value")) {
        if (pa.count("x") || pa.count("y") || pa.count("z"))
          fail_at(file, line, "<" + tag + ">: give either value or x, y, z");
        p.vec = parse_vec3(file, line, pa["value"]);
      } else {
        p.vec = {pa.count("x") ? parse_number(file, line, pa["x"]) : 0.0f,
                 pa.count("y") ? parse_number(file, line, pa["y"]) : 0.0f,
                 pa.count("z") ? parse_number(file, line, pa["z"]) : 0.0f};
      }
    } else if (tag == "transform") {
      auto pa = attributes(file, c, {"name"});
      name = required(file, c, pa, "name");
      p.matrix = Transform{};
      for (const tinyxml2::XMLElement* op = c->FirstChildElement(); op; op = op->NextSiblingElement()) {
        std::map<std::string, std::string> oa;
        for (const tinyxml2::XMLAttribute* at = op->FirstAttribute(); at; at = at->Next())
          oa[at->Name()] = substitute(file, op->GetLineNum(), at->Value());
        if (op->FirstChildElement())
          fail_at(file, op->GetLineNum(), "<" + std::string(op->Name()) + ">: unexpected child element");
        p.matrix = transform_operation(file, op->GetLineNum(), op->Name(), oa) * p.matrix;
      }
    } else if (tag == "spectrum") {
      auto pa = attributes(file, c, {"name", "value", "filename"});
      name = required(file, c, pa, "name");
      if (pa.count("value") == pa.count("filename")) fail_at(file, line, "<spectrum>: give either value or filename");
      if (pa.count("filename")) {
        p.kind = "spectrum_file";
        p.value = search.resolve(pa["filename"]);
        if (const std::string why = file_problem(p.value); !why.empty())
          fail_at(file, line,
                  "<spectrum>: file " + pa["filename"] + " " + why +
                      (why == "does not exist" ? " (searched " + search.describe() + ")" : ""));
        m_doc.files.push_back({p.value, file + ":" + std::to_string(line) + ", a spectrum"});
      } else {
        p.value = pa["value"];
      }
    } else {
      auto pa = attributes(file, c, {"name", "value"});
      name = required(file, c, pa, "name");
      p.value = required(file, c, pa, "value");
    }
    if (tag != "transform" && c->FirstChildElement()) fail_at(file, line, "<" + tag + ">: unexpected child element");
    if (upgrade) name = camel_to_underscore(name);
    if (o.props.count(name)) fail_at(file, line, "parameter '" + name + "' is given twice");
    o.props[name] = p;
  }

  // Mitsuba's upgrade of objects from files of version < 2.0 (besides the camelCase names).
  static void upgrade_from_v1(Object& o) {
    if (o.type == "diffuse" && o.props.count("diffuse_reflectance") && !o.props.count("reflectance")) {
      o.props["reflectance"] = o.props["diffuse_reflectance"];
      o.props.erase("diffuse_reflectance");
    }
    for (Child& c : o.children)
      if (o.type == "diffuse" && c.name == "diffuse_reflectance") c.name = "reflectance";
    const char* uv[4] = {"uoffset", "voffset", "uscale", "vscale"};
    bool any = false;
    for (const char* k : uv) any = any || o.props.count(k);
    if (!any) return;
    double v[4] = {0, 0, 1, 1};
    int line = 0;
    std::string file = o.file;
    for (int i = 0; i < 4; ++i) {
      auto it = o.props.find(uv[i]);
      if (it == o.props.end()) continue;
      line = it->second.line;
      v[i] = parse_number(it->second.file, it->second.line, it->second.value);
      o.props.erase(it);
    }
    Property t;
    t.kind = "transform";
    t.file = file;
    t.line = line;
    t.matrix = affine(mul(scale_matrix(v[2], v[3], 1.0), translate_matrix(v[0], v[1], 0.0)));
    o.props["to_uv"] = t;
  }

  // ---------------------------------------------------------------- references
  void resolve_references() {
    for (const auto& al : m_aliases) {
      auto it = m_doc.ids.find(al.id);
      if (it == m_doc.ids.end()) fail_at(al.file, al.line, "<alias>: no object with id '" + al.id + "'");
      if (m_doc.ids.count(al.as)) fail_at(al.file, al.line, "<alias>: id '" + al.as + "' exists already");
      m_doc.ids[al.as] = it->second;
    }
    std::function<void(Object&)> resolve = [&](Object& o) {
      for (Child& c : o.children) {
        if (c.object) {
          resolve(*c.object);
          continue;
        }
        auto it = m_doc.ids.find(c.ref_id);
        if (it == m_doc.ids.end()) fail_at(c.file, c.line, "<ref>: no object with id '" + c.ref_id + "'");
        c.object = it->second;
        c.object->references += 1;
      }
    };
    for (auto& o : m_doc.top) resolve(*o);
    // A reference cycle (a bsdf that names itself, directly or not) would recurse forever, and
    // a chain of references 100000 deep overflowed the stack of every stage that follows it:
    // both are refused here, by a walk with a stack of its own.
    std::map<const Object*, int> state;      // 1: on the path, 2: done
    std::map<const Object*, size_t> height;  // of a done object: the longest chain below it, itself included
    struct Step {
      const Object* o;
      size_t next;  // the child to look at next
    };
    std::vector<Step> path;
    auto refuse = [&](const Child& c, bool cycle) {
      const std::string file = c.file, id = c.ref_id;
      const int line = c.line;
      unlink_references();
      if (cycle) fail_at(file, line, "<ref>: '" + id + "' refers back to itself (a reference cycle)");
      fail_at(file, line, "objects nested or referenced more than " + std::to_string(kMaxObjectDepth) + " deep here");
    };
    for (auto& top : m_doc.top) {
      if (state[top.get()] != 0) continue;
      path.push_back({top.get(), 0});
      state[top.get()] = 1;
      while (!path.empty()) {
        Step& s = path.back();
        if (s.next == s.o->children.size()) {  // every child done: this one's height
          size_t h = 1;
          for (const Child& c : s.o->children) {
            h = std::max(h, 1 + height[c.object.get()]);
            if (h > kMaxObjectDepth) refuse(c, false);
          }
          height[s.o] = h;
          state[s.o] = 2;
          path.pop_back();
          continue;
        }
        const Child& c = s.o->children[s.next++];
        const int seen = state[c.object.get()];
        if (seen == 1) refuse(c, true);
        if (seen == 0) {
          state[c.object.get()] = 1;
          path.push_back({c.object.get(), 0});
        }
      }
    }
  }

  // Drops what every <ref> points to, so that a cycle of shared objects is freed when the
  // document is (before the error that reports the cycle).
  void unlink_references() {
    std::vector<ObjectPtr> all;
    for (auto& kv : m_doc.ids) all.push_back(kv.second);
    for (auto& o : m_doc.top) all.push_back(o);
    std::set<const Object*> seen;
    while (!all.empty()) {
      ObjectPtr o = all.back();
      all.pop_back();
      if (!o || !seen.insert(o.get()).second) continue;
      for (Child& c : o->children) {
        if (!c.ref_id.empty())
          c.object.reset();
        else
          all.push_back(c.object);
      }
    }
  }

  struct Alias {
    std::string id, as, file;
    int line;
  };
  Document& m_doc;
  std::map<Order, Parameter> m_params;  // in the order they are substituted
  struct NameHash {
    using is_transparent = void;
    size_t operator()(std::string_view s) const { return std::hash<std::string_view>()(s); }
  };
  std::unordered_map<std::string, Order, NameHash, std::equal_to<>> m_by_name;
  std::set<size_t> m_lengths;  // of the keys, '$' included
  uint64_t m_defined = 0;
  bool m_exact = true;  // no name or value holds a '$' (substitute's fast path)
  uint64_t m_work = 0, m_substituted = 0;
  std::vector<Alias> m_aliases;
  std::vector<std::unique_ptr<tinyxml2::XMLDocument>> m_docs;
  int m_files = 0;
  size_t m_bytes = 0;
};

}  // namespace

float parse_number(const std::string& file, int line, const std::string& s) {
  const char* b = s.c_str();
  char* end = nullptr;
  errno = 0;
  float v = std::strtof(b, &end);
  while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
  if (end == b || (end && *end) || errno == ERANGE || !std::isfinite(v))
    fail_at(file, line, "'" + s + "' is not a number");
  return v;
}

std::vector<float> parse_list(const std::string& file, int line, const std::string& s) {
  std::vector<float> out;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
      if (!cur.empty()) out.push_back(parse_number(file, line, cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

float3 parse_vec3(const std::string& file, int line, const std::string& s) {
  auto v = parse_list(file, line, s);
  if (v.size() == 1) return {v[0], v[0], v[0]};
  if (v.size() != 3) fail_at(file, line, "'" + s + "': expected 1 or 3 numbers");
  return {v[0], v[1], v[2]};
}

std::string SearchPath::resolve(const std::string& name) const {
  if (!name.empty() && name[0] == '/') return name;
  for (const std::string& d : dirs) {
    std::string p = join(d, name);
    struct stat sb;
    if (stat(p.c_str(), &sb) == 0) return p;
  }
  return dirs.empty() ? name : join(dirs.back(), name);
}

std::string SearchPath::describe() const {
  std::string s;
  for (const std::string& d : dirs) s += (s.empty() ? "" : ", ") + d;
  return s.empty() ? "." : s;
}

void Object::fail(const std::string& what) const {
  mitsuba::fail_at(file, line, "<" + tag + (type.empty() ? "" : " type=\"" + type + "\"") + ">: " + what);
}
void Object::fail_at(const Property& p, const std::string& what) const {
  mitsuba::fail_at(p.file, p.line, "<" + tag + " type=\"" + type + "\">: " + what);
}

Property* Object::find(const std::string& name, std::initializer_list<const char*> kinds) {
  auto it = props.find(name);
  if (it == props.end()) return nullptr;
  Property& p = it->second;
  bool ok = false;
  std::string k;
  for (const char* kind : kinds) {
    ok = ok || p.kind == kind || (p.kind == "spectrum_file" && std::string(kind) == "spectrum");
    k += (k.empty() ? "" : " or ") + std::string(kind);
  }
  if (!ok) fail_at(p, "parameter '" + name + "' must be " + k + ", not " + p.kind);
  p.used = true;
  return &p;
}

float Object::get_float(const std::string& name, float def) {
  Property* p = find(name, {"float", "integer"});
  return p ? parse_number(p->file, p->line, p->value) : def;
}

int Object::get_int(const std::string& name, int def) {
  Property* p = find(name, {"integer"});
  if (!p) return def;
  const char* b = p->value.c_str();
  while (std::isspace(static_cast<unsigned char>(*b))) ++b;
  char* end = nullptr;
  errno = 0;
  long v = std::strtol(b, &end, 10);
  while (end && std::isspace(static_cast<unsigned char>(*end))) ++end;
  if (end == b || *end) fail_at(*p, "'" + p->value + "' is not an integer");
  if (errno == ERANGE || v < -2147483647L || v > 2147483647L)
    fail_at(*p, "'" + p->value + "' is outside the integers a parameter holds (-2147483647 to 2147483647)");
  return static_cast<int>(v);
}

bool Object::get_bool(const std::string& name, bool def) {
  Property* p = find(name, {"boolean"});
  if (!p) return def;
  std::string v = p->value;
  for (char& c : v) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (v == "true") return true;
  if (v == "false") return false;
  fail_at(*p, "'" + p->value + "' is not a boolean (true or false)");
}

std::string Object::get_string(const std::string& name, const std::string& def) {
  Property* p = find(name, {"string"});
  return p ? p->value : def;
}

Transform Object::get_transform(const std::string& name) {
  Property* p = find(name, {"transform"});
  return p ? p->matrix : Transform{};
}

void Object::accept(std::initializer_list<const char*> names) {
  for (const char* n : names) {
    auto it = props.find(n);
    if (it != props.end()) it->second.used = true;
  }
}

void Object::check_used() const {
  for (const auto& [name, p] : props)
    if (!p.used) fail_at(p, "unused parameter '" + name + "' (not supported, or misspelt)");
  for (const Child& c : children)
    if (!c.used && c.object->tag == "texture")
      mitsuba::fail_at(c.file, c.line,
                       "<" + tag + " type=\"" + type + "\">: '" + c.name +
                           "' is not a parameter that takes a texture here (not supported, or misspelt)");
}

std::vector<ObjectPtr> Object::children_of(const std::string& t) const {
  std::vector<ObjectPtr> r;
  for (const Child& c : children)
    if (c.object->tag == t) r.push_back(c.object);
  return r;
}

void Object::check_children(std::initializer_list<const char*> tags) const {
  for (const Child& c : children) {
    bool ok = false;
    for (const char* t : tags) ok = ok || c.object->tag == t;
    if (ok) continue;
    if (!c.ref_id.empty())
      mitsuba::fail_at(c.file, c.line,
                       "<ref id=\"" + c.ref_id + "\">: a <" + c.object->tag + "> is not allowed inside <" + tag +
                           " type=\"" + type + "\">");
    c.object->fail("not allowed inside <" + tag + " type=\"" + type + "\">");
  }
}

Document parse_document(const std::string& path, const std::map<std::string, std::string>& defines) {
  Document doc;
  Parser(doc, defines).parse_main(path);
  return doc;
}

}  // namespace rf::mitsuba
