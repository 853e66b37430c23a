#include "scene/mesh_io.h"

#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <system_error>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "shared/rf_math.h"

namespace rf {
namespace {

// A number read from a file, for a message: any double (a count of 1e46 or NaN is no integer to cast to).
std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// A polygon of more vertices is not a mesh anyone means; bounding it bounds the fan.
constexpr uint64_t kMaxPolygon = 4096;

[[noreturn]] void fail(const std::string& where, const std::string& path, const std::string& what) {
  throw SceneError(where + ": mesh " + path + ": " + what);
}

std::string lower_ext(const std::string& path) {
  size_t d = path.find_last_of('.'), s = path.find_last_of('/');
  if (d == std::string::npos || (s != std::string::npos && d < s)) return "";
  std::string e = path.substr(d + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::vector<char> read_file(const std::string& path, const std::string& where) {
  struct stat sb;
  if (stat(path.c_str(), &sb) != 0) throw SceneError(where + ": mesh file " + path + " does not exist");
  if (S_ISDIR(sb.st_mode)) throw SceneError(where + ": mesh file " + path + " is a directory");
  if (!S_ISREG(sb.st_mode))
    throw SceneError(where + ": mesh file " + path + " is not a regular file (a FIFO, socket or device)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(where + ": mesh file " + path + " cannot be read: " + std::strerror(errno));
  if (sb.st_size == 0) throw SceneError(where + ": mesh " + path + ": the file is empty");
  std::vector<char> data(static_cast<size_t>(sb.st_size));
  if (!data.empty() && !in.read(data.data(), static_cast<std::streamsize>(data.size())))
    throw SceneError(where + ": mesh file " + path + " cannot be read");
  return data;
}

bool finite3(float3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Appends polygon `idx` (validated against `nv` vertices) as a fan, as Mitsuba does.
void add_polygon(Mesh& m, const uint32_t* idx, size_t n) {
  for (size_t k = 2; k < n; ++k) m.indices.insert(m.indices.end(), {idx[0], idx[k - 1], idx[k]});
}

// ------------------------------------------------------------------------------------------ PLY

enum PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64, kBadType };
int ply_size(PlyType t) {
  static const int s[] = {1, 1, 2, 2, 4, 4, 4, 8};
  return s[t];
}
PlyType ply_type(const std::string& s) {
  static const std::pair<const char*, PlyType> names[] = {
      {"char", kInt8},     {"int8", kInt8},       {"uchar", kUint8},    {"uint8", kUint8},
      {"short", kInt16},   {"int16", kInt16},     {"ushort", kUint16},  {"uint16", kUint16},
      {"int", kInt32},     {"int32", kInt32},     {"uint", kUint32},    {"uint32", kUint32},
      {"float", kFloat32}, {"float32", kFloat32}, {"double", kFloat64}, {"float64", kFloat64}};
  for (const auto& [n, t] : names)
    if (s == n) return t;
  return kBadType;
}

struct PlyProperty {
  std::string name;
  PlyType type = kFloat32;
  PlyType count_type = kBadType;  // a list: the type of its length
};
struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> props;
};

// Reads values from the body of a PLY file, never past its end.
class PlyBody {
 public:
  PlyBody(const char* p, const char* end, int format) : m_p(p), m_end(end), m_format(format) {}
  size_t remaining() const { return static_cast<size_t>(m_end - m_p); }
  bool at_end() {
    if (m_format == 0)
      while (m_p < m_end && std::isspace(static_cast<unsigned char>(*m_p))) ++m_p;
    return m_p == m_end;
  }
  // One value; false at the end of the file or on a malformed number.
  bool read(PlyType t, double& v) {
    if (m_format == 0) {
      while (m_p < m_end && std::isspace(static_cast<unsigned char>(*m_p))) ++m_p;
      if (m_p == m_end) return false;
      char buf[64];
      size_t n = 0;
      while (m_p < m_end && !std::isspace(static_cast<unsigned char>(*m_p))) {
        if (n + 1 >= sizeof(buf)) return false;
        buf[n++] = *m_p++;
      }
      buf[n] = 0;
      char* e = nullptr;
      v = std::strtod(buf, &e);
      return e == buf + n && n > 0;
    }
    const int sz = ply_size(t);
    if (remaining() < static_cast<size_t>(sz)) return false;
    unsigned char b[8];
    std::memcpy(b, m_p, sz);
    m_p += sz;
    if (m_format == 2) std::reverse(b, b + sz);  // big endian
    switch (t) {
      case kInt8:
        v = static_cast<int8_t>(b[0]);
        break;
      case kUint8:
        v = b[0];
        break;
      case kInt16: {
        int16_t x;
        std::memcpy(&x, b, 2);
        v = x;
        break;
      }
      case kUint16: {
        uint16_t x;
        std::memcpy(&x, b, 2);
        v = x;
        break;
      }
      case kInt32: {
        int32_t x;
        std::memcpy(&x, b, 4);
        v = x;
        break;
      }
      case kUint32: {
        uint32_t x;
        std::memcpy(&x, b, 4);
        v = x;
        break;
      }
      case kFloat32: {
        float x;
        std::memcpy(&x, b, 4);
        v = x;
        break;
      }
      default: {
        double x;
        std::memcpy(&x, b, 8);
        v = x;
        break;
      }
    }
    return true;
  }

 private:
  const char* m_p;
  const char* m_end;
  int m_format;  // 0 ascii, 1 binary little endian, 2 binary big endian
};

}  // namespace

Mesh load_ply(const std::string& path, const std::string& where, const MeshOptions& opt) {
  std::vector<char> data = read_file(path, where);
  auto bad = [&](const std::string& what) { fail(where, path, what); };
  // ---- header
  const char* p = data.data();
  const char* end = p + data.size();
  auto next_line = [&](std::string& line) {
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (!nl) return false;
    line.assign(p, nl);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    p = nl + 1;
    return true;
  };
  std::string line;
  if (!next_line(line) || line != "ply") bad("not a PLY file (no 'ply' magic)");
  int format = -1;
  std::vector<PlyElement> elements;
  for (;;) {
    if (static_cast<size_t>(p - data.data()) > (size_t{1} << 20)) bad("the header is longer than 1 MiB");
    if (!next_line(line)) bad("the header has no end_header");
    std::istringstream in(line);
    std::string word;
    in >> word;
    if (word == "end_header") break;
    if (word.empty() || word == "comment" || word == "obj_info") continue;
    if (word == "format") {
      std::string f, version;
      in >> f >> version;
      if (f == "ascii")
        format = 0;
      else if (f == "binary_little_endian")
        format = 1;
      else if (f == "binary_big_endian")
        format = 2;
      else
        bad("unknown format '" + f + "'");
    } else if (word == "element") {
      PlyElement e;
      long long count = -1;
      in >> e.name >> count;
      if (e.name.empty() || count < 0 || in.fail()) bad("malformed line '" + line + "'");
      e.count = static_cast<uint64_t>(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) bad("a property before any element");
      PlyProperty pr;
      std::string t;
      in >> t;
      if (t == "list") {
        std::string ct, it;
        in >> ct >> it >> pr.name;
        pr.count_type = ply_type(ct);
        pr.type = ply_type(it);
        if (pr.count_type == kBadType || pr.type == kBadType || pr.count_type == kFloat32 || pr.count_type == kFloat64)
          bad("malformed list property '" + line + "'");
      } else {
        pr.type = ply_type(t);
        in >> pr.name;
        if (pr.type == kBadType) bad("unknown property type '" + t + "'");
      }
      if (pr.name.empty()) bad("malformed line '" + line + "'");
      elements.back().props.push_back(pr);
    } else {
      bad("unknown header line '" + line + "'");
    }
  }
  if (format < 0) bad("the header has no format line");
  PlyBody body(p, end, format);

  // ---- body
  Mesh m;
  uint64_t vertex_count = 0;
  bool have_vertices = false;
  std::vector<uint32_t> poly;
  for (const PlyElement& e : elements) {
    // Each record holds at least one value per property (a list at least its length): a
    // count the file cannot back is refused before anything is allocated.
    size_t min_record = 0;
    for (const PlyProperty& pr : e.props)
      min_record += format == 0 ? 2 : ply_size(pr.count_type != kBadType ? pr.count_type : pr.type);
    if (min_record > 0 && e.count > body.remaining() / min_record)
      bad("the header declares " + std::to_string(e.count) + " " + e.name + " records, more than the file's " +
          std::to_string(body.remaining()) + " remaining bytes can hold (truncated?)");
    std::vector<double> vals(e.props.size());
    if (e.name == "vertex") {
      if (have_vertices) bad("more than one vertex element");
      have_vertices = true;
      int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, iu = -1, iv = -1;
      for (size_t k = 0; k < e.props.size(); ++k) {
        const std::string& n = e.props[k].name;
        if (e.props[k].count_type != kBadType) continue;
        if (n == "x") ix = static_cast<int>(k);
        if (n == "y") iy = static_cast<int>(k);
        if (n == "z") iz = static_cast<int>(k);
        if (n == "nx") inx = static_cast<int>(k);
        if (n == "ny") iny = static_cast<int>(k);
        if (n == "nz") inz = static_cast<int>(k);
        if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") iu = static_cast<int>(k);
        if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") iv = static_cast<int>(k);
      }
      if (ix < 0 || iy < 0 || iz < 0) bad("the vertex element has no x, y, z");
      const bool normals = inx >= 0 && iny >= 0 && inz >= 0 && !opt.face_normals, uvs = iu >= 0 && iv >= 0;
      vertex_count = e.count;
      if (vertex_count > 0xFFFFFFFFull) bad("more than 2^32 vertices");
      m.positions.reserve(vertex_count);
      for (uint64_t r = 0; r < e.count; ++r) {
        for (size_t k = 0; k < e.props.size(); ++k) {
          const PlyProperty& pr = e.props[k];
          if (pr.count_type != kBadType) {  // a list in a vertex: skipped
            double n;
            if (!body.read(pr.count_type, n) || n < 0 || n > kMaxPolygon)
              bad("truncated or malformed vertex " + std::to_string(r));
            for (int i = 0; i < static_cast<int>(n); ++i)
              if (!body.read(pr.type, vals[k])) bad("truncated at vertex " + std::to_string(r));
            continue;
          }
          if (!body.read(pr.type, vals[k]))
            bad("truncated at vertex " + std::to_string(r) + " of " + std::to_string(e.count));
        }
        float3 pos{static_cast<float>(vals[ix]), static_cast<float>(vals[iy]), static_cast<float>(vals[iz])};
        if (!finite3(pos)) bad("vertex " + std::to_string(r) + " is not finite");
        m.positions.push_back(pos);
        if (normals) {
          float3 n{static_cast<float>(vals[inx]), static_cast<float>(vals[iny]), static_cast<float>(vals[inz])};
          if (!finite3(n)) bad("the normal of vertex " + std::to_string(r) + " is not finite");
          m.normals.push_back(n);
        }
        if (uvs) {
          float u = static_cast<float>(vals[iu]), v = static_cast<float>(vals[iv]);
          if (!std::isfinite(u) || !std::isfinite(v)) bad("the uv of vertex " + std::to_string(r) + " is not finite");
          m.uvs.push_back({u, opt.flip_v ? 1.0f - v : v});
        }
      }
    } else if (e.name == "face") {
      int list = -1;
      for (size_t k = 0; k < e.props.size(); ++k)
        if (e.props[k].count_type != kBadType &&
            (e.props[k].name == "vertex_indices" || e.props[k].name == "vertex_index"))
          list = static_cast<int>(k);
      if (list < 0) bad("the face element has no vertex_indices list");
      if (!have_vertices) bad("faces before the vertices");
      for (uint64_t r = 0; r < e.count; ++r) {
        for (size_t k = 0; k < e.props.size(); ++k) {
          const PlyProperty& pr = e.props[k];
          if (pr.count_type == kBadType) {
            if (!body.read(pr.type, vals[k]))
              bad("truncated at face " + std::to_string(r) + " of " + std::to_string(e.count));
            continue;
          }
          double n;
          if (!body.read(pr.count_type, n))
            bad("truncated at face " + std::to_string(r) + " of " + std::to_string(e.count));
          if (!(n >= 0 && n <= kMaxPolygon) || n != std::floor(n))  // NaN fails too
            bad("face " + std::to_string(r) + " has " + number_text(n) + " vertices");
          const size_t cnt = static_cast<size_t>(n);
          if (static_cast<int>(k) == list) poly.assign(cnt, 0);
          for (size_t i = 0; i < cnt; ++i) {
            double v;
            if (!body.read(pr.type, v))
              bad("truncated at face " + std::to_string(r) + " of " + std::to_string(e.count));
            if (static_cast<int>(k) != list) continue;
            if (!(v >= 0 && v < static_cast<double>(vertex_count)) || v != std::floor(v))
              bad("face " + std::to_string(r) + " has vertex index " + number_text(v) +
                  ", out of range for " + std::to_string(vertex_count) + " vertices");
            poly[i] = static_cast<uint32_t>(v);
          }
          if (static_cast<int>(k) == list && cnt >= 3) add_polygon(m, poly.data(), cnt);
        }
      }
    } else {
      // another element (edges, materials...): read past it. One of no properties holds no
      // bytes, whatever its count: nothing to read (a count of 6e16 spun here for ever:
      // fuzz_mesh's fifth finding).
      if (e.props.empty()) continue;
      for (uint64_t r = 0; r < e.count; ++r)
        for (const PlyProperty& pr : e.props) {
          double n = 1, v;
          if (pr.count_type != kBadType && (!body.read(pr.count_type, n) || n < 0 || n > kMaxPolygon))
            bad("truncated or malformed " + e.name + " " + std::to_string(r));
          for (int i = 0; i < static_cast<int>(n); ++i)
            if (!body.read(pr.type, v)) bad("truncated at " + e.name + " " + std::to_string(r));
        }
    }
  }
  if (!body.at_end()) bad("content after the last element (the header's counts are wrong)");
  if (!have_vertices) bad("no vertex element");
  return m;
}

// ------------------------------------------------------------------------------------------ OBJ

namespace {

// One line's words, split at spaces and tabs; a word starting with '#' ends the line.
size_t obj_words(const char* p, const char* end, std::string_view* out, size_t max) {
  size_t n = 0;
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    if (p == end || *p == '#') break;
    const char* b = p;
    while (p < end && *p != ' ' && *p != '\t') ++p;
    if (n == max) return max + 1;  // more than the caller takes
    out[n++] = std::string_view(b, static_cast<size_t>(p - b));
  }
  return n;
}

// A whole word as a finite number (a leading '+' allowed): "1.5.5", "1e99x", "nan" are not.
bool obj_number(std::string_view w, float* v) {
  if (!w.empty() && w[0] == '+') w.remove_prefix(1);
  if (w.empty()) return false;
  const std::from_chars_result r = std::from_chars(w.data(), w.data() + w.size(), *v);
  return r.ec == std::errc() && r.ptr == w.data() + w.size() && std::isfinite(*v);
}

// An index of a face's corner: positive from the file's start (1 the first), negative from the
// last one defined so far (-1 the last); 0 and numbers past 64 bits are not indices.
bool obj_index(std::string_view w, int64_t* v) {
  if (!w.empty() && w[0] == '+') w.remove_prefix(1);
  if (w.empty()) return false;
  const std::from_chars_result r = std::from_chars(w.data(), w.data() + w.size(), *v);
  return r.ec == std::errc() && r.ptr == w.data() + w.size() && *v != 0;
}

}  // namespace

// rayfilm's own OBJ reader (docs/assets.md, "Meshes"): Debian's tinyobjloader (2.0.0rc10) stores a
// face's vertex count in a byte, so a face of 256 or more vertices was cut to (n mod 256) and
// every later face read from the wrong place, and it wrapped indices past 2^32 and read
// "1.5.5" as 1.5 and garbage as 0. Here every number is a whole word, every index is checked,
// and what a mesh does not use (groups, materials, smoothing, curves) is skipped as Mitsuba
// skips it.
Mesh load_obj(const std::string& path, const std::string& where, const MeshOptions& opt) {
  std::vector<char> data = read_file(path, where);
  const char* p = data.data();
  const char* const end = p + data.size();
  std::vector<float3> pos, nrm;
  std::vector<float2> tex;
  struct Corner {
    int64_t v, t, n;  // 0-based; -1: not given (t, n)
  };
  std::vector<Corner> corners;
  std::vector<uint32_t> face_sizes;
  uint64_t line_no = 0;
  constexpr size_t kMaxWords = kMaxPolygon + 1;
  std::vector<std::string_view> w(kMaxWords + 1);
  std::string joined;  // a line continued by a trailing backslash
  auto at_line = [&](const std::string& what) { fail(where, path, "line " + std::to_string(line_no) + ": " + what); };
  while (p < end) {
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    const char* e = nl ? nl : end;
    ++line_no;
    const char* b = p;
    p = nl ? nl + 1 : end;
    if (e > b && e[-1] == '\r') --e;
    if (e > b && e[-1] == '\\') {  // continues on the next line
      joined.append(b, static_cast<size_t>(e - 1 - b)).push_back(' ');
      continue;
    }
    if (!joined.empty()) {
      joined.append(b, static_cast<size_t>(e - b));
      b = joined.data();
      e = b + joined.size();
    }
    const size_t n = obj_words(b, e, w.data(), kMaxWords);
    const std::string_view key = n > 0 ? w[0] : std::string_view();
    auto numbers = [&](float* out, size_t lo, size_t hi) {
      if (n - 1 < lo || n - 1 > hi)
        at_line("'" + std::string(key) + "' with " + std::to_string(n - 1) + " numbers (expected " +
                std::to_string(lo) + (hi > lo ? " to " + std::to_string(hi) : "") + ")");
      for (size_t k = 1; k < n; ++k)
        if (!obj_number(w[k], &out[k - 1])) at_line("'" + std::string(w[k]) + "' is not a finite number");
    };
    float f[7] = {0, 0, 0, 0, 0, 0, 0};
    if (key == "v") {
      numbers(f, 3, 7);  // x y z, with w, or with a colour (r g b, and its alpha)
      if (n - 1 == 5) at_line("'v' with 5 numbers (expected x y z, x y z w, or x y z r g b)");
      pos.push_back({f[0], f[1], f[2]});
    } else if (key == "vn") {
      numbers(f, 3, 3);
      nrm.push_back({f[0], f[1], f[2]});
    } else if (key == "vt") {
      numbers(f, 1, 3);
      tex.push_back({f[0], f[1]});
    } else if (key == "f") {
      if (n > kMaxPolygon + 1) at_line("a face of more than " + std::to_string(kMaxPolygon) + " vertices");
      if (n - 1 < 3) at_line("a face of " + std::to_string(n - 1) + " vertices (a face needs 3 or more)");
      for (size_t k = 1; k < n; ++k) {
        // v, v/t, v//n or v/t/n
        const std::string_view c = w[k];
        const size_t s1 = c.find('/');
        const size_t s2 = s1 == std::string_view::npos ? s1 : c.find('/', s1 + 1);
        if (s2 != std::string_view::npos && c.find('/', s2 + 1) != std::string_view::npos)
          at_line("'" + std::string(c) + "' is not a face vertex (v, v/t, v//n or v/t/n)");
        const std::string_view sv = c.substr(0, s1);
        const std::string_view st = s1 == std::string_view::npos ? std::string_view() : c.substr(s1 + 1, s2 - s1 - 1);
        const std::string_view sn = s2 == std::string_view::npos ? std::string_view() : c.substr(s2 + 1);
        Corner cr{0, -1, -1};
        int64_t x = 0;
        auto resolve = [&](std::string_view word, size_t defined, const char* what) -> int64_t {
          if (!obj_index(word, &x))
            at_line("'" + std::string(c) + "': '" + std::string(word) + "' is not a " + what + " index");
          // negative: from the last defined so far; positive ones are checked at the end
          if (x < 0 && static_cast<uint64_t>(-(x + 1)) >= defined)
            at_line("'" + std::string(c) + "' refers to " + what + " " + std::to_string(x) + ", before the first");
          return x < 0 ? static_cast<int64_t>(defined) + x : x - 1;
        };
        cr.v = resolve(sv, pos.size(), "vertex");
        if (s1 != std::string_view::npos && !(st.empty() && s2 != std::string_view::npos)) {
          if (st.empty()) at_line("'" + std::string(c) + "' is not a face vertex (v, v/t, v//n or v/t/n)");
          cr.t = resolve(st, tex.size(), "texture coordinate");
        }
        if (s2 != std::string_view::npos) cr.n = resolve(sn, nrm.size(), "normal");
        corners.push_back(cr);
      }
      face_sizes.push_back(static_cast<uint32_t>(n - 1));
    }
    // anything else (o, g, s, usemtl, mtllib, l, p, curves and surfaces) is not part of a mesh
    joined.clear();
  }
  for (const Corner& c : corners) {
    if (c.v >= static_cast<int64_t>(pos.size()))
      fail(where, path, "a face refers to vertex " + std::to_string(c.v + 1) + " of " + std::to_string(pos.size()));
    if (c.n >= static_cast<int64_t>(nrm.size()))
      fail(where, path, "a face refers to normal " + std::to_string(c.n + 1) + " of " + std::to_string(nrm.size()));
    if (c.t >= static_cast<int64_t>(tex.size()))
      fail(where, path,
           "a face refers to texture coordinate " + std::to_string(c.t + 1) + " of " + std::to_string(tex.size()));
  }
  Mesh m;
  // One mesh vertex per distinct (position, uv, normal) triple, as Mitsuba's OBJ reader; a
  // face without texture coordinates gets uv (0, 0) there, and normals are the file's only if
  // every face has them (else all are computed).
  bool all_normals = !opt.face_normals && !corners.empty(), any_uvs = false;
  for (const Corner& c : corners) {
    all_normals = all_normals && c.n >= 0;
    any_uvs = any_uvs || c.t >= 0;
  }
  struct KeyHash {
    size_t operator()(const std::tuple<int64_t, int64_t, int64_t>& k) const {
      const uint64_t h = static_cast<uint64_t>(std::get<0>(k)) * 0x9E3779B97F4A7C15ull ^
                         static_cast<uint64_t>(std::get<1>(k)) * 0xC2B2AE3D27D4EB4Full ^
                         static_cast<uint64_t>(std::get<2>(k)) * 0x165667B19E3779F9ull;
      return static_cast<size_t>(h ^ (h >> 29));
    }
  };
  std::unordered_map<std::tuple<int64_t, int64_t, int64_t>, uint32_t, KeyHash> ids;
  std::vector<uint32_t> poly;
  size_t at = 0;
  for (const uint32_t nf : face_sizes) {
    poly.clear();
    for (size_t k = 0; k < nf; ++k) {
      const Corner& c = corners[at + k];
      const auto key = std::make_tuple(c.v, any_uvs ? c.t : -1, all_normals ? c.n : -1);
      auto it = ids.find(key);
      if (it == ids.end()) {
        if (m.positions.size() >= 0xFFFFFFFFull) fail(where, path, "more than 2^32 distinct vertices");
        const uint32_t id = static_cast<uint32_t>(m.positions.size());
        m.positions.push_back(pos[static_cast<size_t>(c.v)]);
        if (all_normals) m.normals.push_back(nrm[static_cast<size_t>(c.n)]);
        if (any_uvs) {
          const float2 t = c.t >= 0 ? tex[static_cast<size_t>(c.t)] : float2{0, 0};
          m.uvs.push_back({t.x, opt.flip_v ? 1.0f - t.y : t.y});
        }
        it = ids.emplace(key, id).first;
      }
      poly.push_back(it->second);
    }
    at += nf;
    add_polygon(m, poly.data(), nf);
  }
  return m;
}

// ----------------------------------------------------------------------------------- serialized

namespace {

constexpr uint16_t kSerializedMagic = 0x041C;
enum : uint32_t { kHasNormals = 0x0001, kHasTexcoords = 0x0002, kHasColors = 0x0008, kDoublePrecision = 0x2000 };

// Inflates a zlib stream from `src`, reading exactly what is asked.
class Inflater {
 public:
  Inflater(const unsigned char* src, size_t n) {
    std::memset(&m_z, 0, sizeof(m_z));
    m_ok = inflateInit(&m_z) == Z_OK;
    m_z.next_in = const_cast<unsigned char*>(src);
    m_z.avail_in = static_cast<uInt>(std::min<size_t>(n, 0x7FFFFFFF));
  }
  ~Inflater() {
    if (m_ok) inflateEnd(&m_z);
  }
  bool read(void* dst, size_t n) {
    if (!m_ok) return false;
    unsigned char* out = static_cast<unsigned char*>(dst);
    while (n > 0) {
      size_t chunk = std::min<size_t>(n, 1u << 30);
      m_z.next_out = out;
      m_z.avail_out = static_cast<uInt>(chunk);
      while (m_z.avail_out > 0) {
        int r = inflate(&m_z, Z_NO_FLUSH);
        if (r == Z_STREAM_END && m_z.avail_out > 0) return false;
        if (r != Z_OK && r != Z_STREAM_END) return false;
        if (r == Z_OK && m_z.avail_in == 0 && m_z.avail_out > 0) return false;
      }
      out += chunk;
      n -= chunk;
    }
    return true;
  }

 private:
  z_stream m_z;
  bool m_ok = false;
};

}  // namespace

Mesh load_serialized(const std::string& path, const std::string& where, const MeshOptions& opt) {
  std::vector<char> data = read_file(path, where);
  auto bad = [&](const std::string& what) { fail(where, path, what); };
  const unsigned char* b = reinterpret_cast<const unsigned char*>(data.data());
  const size_t size = data.size();
  auto u16 = [&](size_t at) { return static_cast<uint16_t>(b[at] | (b[at + 1] << 8)); };
  auto u32 = [&](size_t at) {
    uint32_t v;
    std::memcpy(&v, b + at, 4);
    return v;
  };
  if (size < 8 || u16(0) != kSerializedMagic) bad("not a Mitsuba .serialized file");
  const uint16_t version = u16(2);
  if (version != 3 && version != 4) bad("serialized version " + std::to_string(version) + " is not supported (3, 4)");
  if (opt.shape_index < 0) bad("shape_index must not be negative");
  size_t offset = 0;
  if (opt.shape_index > 0) {
    // The end of the file lists where each mesh starts: then their count.
    uint32_t count = u32(size - 4);
    if (static_cast<uint32_t>(opt.shape_index) >= count)
      bad("shape_index " + std::to_string(opt.shape_index) + " is out of range (the file has " + std::to_string(count) +
          " meshes)");
    const size_t entry = version == 4 ? 8 : 4;
    if (static_cast<uint64_t>(count) * entry + 4 > size) bad("the table of meshes at the end of the file is truncated");
    size_t at = size - 4 - entry * (count - static_cast<size_t>(opt.shape_index));
    if (version == 4) {
      uint64_t o;
      std::memcpy(&o, b + at, 8);
      offset = static_cast<size_t>(o);
    } else {
      offset = u32(at);
    }
    if (offset + 4 > size || u16(offset) != kSerializedMagic) bad("the table of meshes points outside the file");
  }
  Inflater z(b + offset + 4, size - offset - 4);
  uint32_t flags = 0;
  if (!z.read(&flags, 4)) bad("truncated or corrupt zlib data");
  if (version == 4) {
    char ch = 1;
    for (int n = 0; ch != 0; ++n) {
      if (n > 65536 || !z.read(&ch, 1)) bad("truncated or corrupt zlib data (shape name)");
    }
  }
  uint64_t nv = 0, nf = 0;
  if (!z.read(&nv, 8) || !z.read(&nf, 8)) bad("truncated or corrupt zlib data");
  const bool dbl = flags & kDoublePrecision;
  const size_t fs = dbl ? 8 : 4;
  // zlib's densest stream still takes about a bit per 1032 bytes: a count the compressed
  // size cannot hold is refused before anything is allocated.
  const double backing = 1100.0 * static_cast<double>(size - offset);
  double need = static_cast<double>(nv) * fs * 3 + static_cast<double>(nf) * 12;
  if (nv > 0xFFFFFFFFull || need > backing)
    bad("the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
        " triangles, more than the file can hold");
  // Arrays grow with the data that actually inflates, a million values at a time, so that a
  // count that passed the bound above but that the stream does not hold costs no more memory
  // than the stream backs.
  const size_t chunk = size_t{1} << 20;
  auto read_floats = [&](std::vector<float>& out, size_t n) {
    std::vector<double> d;
    for (size_t done = 0; done < n;) {
      size_t k = std::min(chunk, n - done);
      out.resize(done + k);
      bool ok;
      if (dbl) {
        d.resize(k);
        ok = z.read(d.data(), k * 8);
        for (size_t i = 0; ok && i < k; ++i) out[done + i] = static_cast<float>(d[i]);
      } else {
        ok = z.read(out.data() + done, k * 4);
      }
      if (!ok) bad("truncated or corrupt zlib data");
      done += k;
    }
  };
  std::vector<float> pos, nrm, uv, col;
  read_floats(pos, nv * 3);
  if (flags & kHasNormals) read_floats(nrm, nv * 3);
  if (flags & kHasTexcoords) read_floats(uv, nv * 2);
  if (flags & kHasColors) read_floats(col, nv * 3);
  std::vector<uint32_t> idx;
  for (size_t done = 0; done < nf * 3;) {
    size_t k = std::min(chunk, nf * 3 - done);
    idx.resize(done + k);
    if (!z.read(idx.data() + done, k * 4)) bad("truncated or corrupt zlib data");
    done += k;
  }
  Mesh m;
  m.positions.resize(nv);
  for (size_t i = 0; i < nv; ++i) {
    m.positions[i] = {pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]};
    if (!finite3(m.positions[i])) bad("vertex " + std::to_string(i) + " is not finite");
  }
  if (!nrm.empty() && !opt.face_normals) {
    m.normals.resize(nv);
    for (size_t i = 0; i < nv; ++i) m.normals[i] = {nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]};
  }
  if (!uv.empty()) {
    m.uvs.resize(nv);
    for (size_t i = 0; i < nv; ++i) m.uvs[i] = {uv[2 * i], opt.flip_v ? 1.0f - uv[2 * i + 1] : uv[2 * i + 1]};
  }
  for (size_t i = 0; i < idx.size(); ++i)
    if (idx[i] >= nv)
      bad("triangle " + std::to_string(i / 3) + " has vertex index " + std::to_string(idx[i]) + ", out of range for " +
          std::to_string(nv) + " vertices");
  m.indices = std::move(idx);
  return m;
}

// ------------------------------------------------------------------------------------ dispatch

void compute_vertex_normals(Mesh& m) {
  m.normals.assign(m.positions.size(), float3{0, 0, 0});
  for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    const uint32_t id[3] = {m.indices[i], m.indices[i + 1], m.indices[i + 2]};
    float3 n = cross(m.positions[id[1]] - m.positions[id[0]], m.positions[id[2]] - m.positions[id[0]]);
    if (!(dot(n, n) > 0)) continue;
    n = normalize(n);
    for (int k = 0; k < 3; ++k) {
      float3 a = m.positions[id[(k + 1) % 3]] - m.positions[id[k]];
      float3 c = m.positions[id[(k + 2) % 3]] - m.positions[id[k]];
      float la = length(a), lc = length(c);
      if (!(la > 0 && lc > 0)) continue;
      float angle = std::acos(std::fmax(-1.0f, std::fmin(1.0f, dot(a, c) / (la * lc))));
      m.normals[id[k]] += n * angle;
    }
  }
  for (float3& n : m.normals) n = dot(n, n) > 0 ? normalize(n) : float3{0, 0, 0};
}

Mesh load_mesh_file(const std::string& path, const std::string& where, const MeshOptions& opt) {
  std::string ext = opt.format.empty() ? lower_ext(path) : opt.format;
  Mesh m;
  if (ext == "ply")
    m = load_ply(path, where, opt);
  else if (ext == "obj")
    m = load_obj(path, where, opt);
  else if (ext == "serialized")
    m = load_serialized(path, where, opt);
  else
    throw SceneError(where + ": mesh file " + path + ": unknown format (.ply, .obj, .serialized)");
  if (m.indices.empty()) throw SceneError(where + ": mesh " + path + " has no triangles");
  // Every reader checks its positions; the normals and uvs of each are checked here alike (a
  // NaN uv in a .serialized file left its pixels black).
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (!finite3(m.positions[i])) fail(where, path, "vertex " + std::to_string(i) + " is not finite");
  for (size_t i = 0; i < m.normals.size(); ++i)
    if (!finite3(m.normals[i])) fail(where, path, "the normal of vertex " + std::to_string(i) + " is not finite");
  for (size_t i = 0; i < m.uvs.size(); ++i)
    if (!std::isfinite(m.uvs[i].x) || !std::isfinite(m.uvs[i].y))
      fail(where, path, "the uv of vertex " + std::to_string(i) + " is not finite");
  if (opt.face_normals)
    m.normals.clear();
  else if (m.normals.empty() && opt.compute_normals)
    compute_vertex_normals(m);
  return m;
}

}  // namespace rf
