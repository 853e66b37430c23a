// shapes.cpp: <shape> plugins: meshes from files (obj, ply, serialized), Mitsuba's procedural
// shapes (rectangle, cube, sphere, disk, cylinder; tessellated), and instances of shapegroups.
#include "scene/shapes.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "scene/mesh_io.h"
#include "scene/mitsuba/builder.h"
#include "shared/rf_math.h"
#include "util/host_memory.h"

namespace rf::mitsuba {
namespace {

// A shape's mesh in its local frame, and the transform that places it. A mesh file without
// normals (and without face_normals) sets `smooth`: its normals are computed once it is
// placed, from the placed vertices, as Mitsuba computes them (angle weights change under a
// non-uniform scale).
struct Placed {
  Transform to_world;
  bool smooth = false;
};
using ShapeParser = std::function<Mesh(Builder&, Object&, Placed&)>;

Mesh parse_mesh_file(Builder& b, Object& s, Placed& placed) {
  std::string fn = s.get_string("filename", "");
  if (fn.empty()) s.fail("missing parameter 'filename'");
  MeshOptions opt;
  // Mitsuba flips the v of OBJ texture coordinates by default (flip_tex_coords), not PLY's.
  opt.flip_v = s.get_bool("flip_tex_coords", s.type == "obj");
  opt.face_normals = s.get_bool("face_normals", false);
  if (s.type == "serialized") opt.shape_index = s.get_int("shape_index", 0);
  opt.format = s.type;  // as Mitsuba: the plugin, not the file name, says what the file is
  opt.compute_normals = false;
  placed.to_world = s.get_transform("to_world");
  std::string path = b.input(fn, s, "a mesh");
  Mesh m = load_mesh_file(path, b.where(s), opt);
  placed.smooth = m.normals.empty() && !opt.face_normals;
  return m;
}

Mesh parse_rectangle(Builder&, Object& s, Placed& placed) {
  placed.to_world = s.get_transform("to_world");
  return shapes::rectangle();
}

Mesh parse_cube(Builder&, Object& s, Placed& placed) {
  placed.to_world = s.get_transform("to_world");
  return shapes::cube();
}

Mesh parse_disk(Builder&, Object& s, Placed& placed) {
  placed.to_world = s.get_transform("to_world");
  return shapes::disk();
}

Mesh parse_sphere(Builder&, Object& s, Placed& placed) {
  Property* cp = s.find("center", {"point"});
  float3 c = cp ? cp->vec : float3{0, 0, 0};
  float r = s.get_float("radius", 1.0f);
  if (!(r > 0)) s.fail("radius must be positive");
  // Mitsuba: to_world applies after the centre and radius.
  placed.to_world = s.get_transform("to_world") * affine(mul(translate_matrix(c.x, c.y, c.z), scale_matrix(r, r, r)));
  return shapes::sphere();
}

// Mitsuba's cylinder: from p0 to p1 (or the unit one along z placed by to_world), open ends.
Mesh parse_cylinder(Builder&, Object& s, Placed& placed) {
  Property* a = s.find("p0", {"point"});
  Property* bp = s.find("p1", {"point"});
  float r = s.get_float("radius", 1.0f);
  if (!(r > 0)) s.fail("radius must be positive");
  float3 p0 = a ? a->vec : float3{0, 0, 0}, p1 = bp ? bp->vec : float3{0, 0, 1};
  float3 axis = p1 - p0;
  float len = length(axis);
  if (!(len > 0)) s.fail("p0 and p1 coincide");
  RfFrame f = frame_from_normal(axis * (1.0f / len));
  Mat4 frame = {f.s.x * r, f.t.x * r, axis.x, p0.x, f.s.y * r, f.t.y * r, axis.y, p0.y,
                f.s.z * r, f.t.z * r, axis.z, p0.z, 0,         0,         0,      1};
  placed.to_world = s.get_transform("to_world") * affine(frame);
  return shapes::cylinder();
}

const std::map<std::string, ShapeParser>& shape_parsers() {
  static const std::map<std::string, ShapeParser> t = {
      {"obj", parse_mesh_file},       {"ply", parse_mesh_file},    {"serialized", parse_mesh_file},
      {"rectangle", parse_rectangle}, {"cube", parse_cube},        {"disk", parse_disk},
      {"sphere", parse_sphere},       {"cylinder", parse_cylinder}};
  return t;
}

}  // namespace

void Builder::count_triangles(const Object& s, uint64_t added) {
  // Instances and tessellated shapes are flattened: 300 KB of XML made 3.9 GB of triangles.
  // The scene's triangles are counted as they are made, against the triangle index's range
  // and, with its images, what the host has (kHostBytesPerTriangle: meshes, compiled scene
  // and ray engine).
  m_triangles += added;
  if (m_triangles > static_cast<uint64_t>(kMaxSceneTriangles))
    s.fail("the scene passes " + std::to_string(kMaxSceneTriangles) +
           " triangles here (instances and tessellated shapes count each copy)");
  count_bytes(s, added * kHostBytesPerTriangle);
}

void Builder::count_bytes(const Object& o, uint64_t added) {
  m_host_bytes += added;
  if (m_host_memory == 0) m_host_memory = std::max<uint64_t>(host_memory_available(), 1);
  if (m_host_bytes > m_host_memory)
    o.fail("the scene's " + std::to_string(m_triangles) + " triangles (instances and tessellated shapes count each " +
           "copy) and " + std::to_string(m_texels) + " texels so far need about " + std::to_string(m_host_bytes >> 20) +
           " MiB, more than the " + std::to_string(m_host_memory >> 20) + " MiB the host has for it");
}

void Builder::shape(Object& s, const Transform& instance) {
  if (s.type == "instance") {
    // An instance: every shape of its shapegroup, placed by the instance's to_world.
    s.check_children({"shape"});
    auto groups = s.children_of("shape");
    if (groups.size() != 1 || groups[0]->type != "shapegroup") s.fail("an instance needs one <shapegroup> (by ref)");
    Transform m = instance * s.get_transform("to_world");
    s.check_used();
    Object& g = *groups[0];
    g.check_children({"shape"});
    for (auto& inner : g.children_of("shape")) {
      if (inner->type == "instance" || inner->type == "shapegroup") inner->fail("shapegroups cannot nest");
      shape(*inner, m);
    }
    g.check_used();
    return;
  }
  if (s.type == "shapegroup") s.fail("a shapegroup belongs at the top level, used by <shape type=\"instance\">");
  auto p = shape_parsers().find(s.type);
  if (p == shape_parsers().end())
    s.fail("unsupported shape (supported: obj, ply, serialized, rectangle, cube, sphere, disk, cylinder, instance)");
  for (const Child& c : s.children)
    if (c.object->tag == "medium")
      throw SceneError(c.file + ":" + std::to_string(c.line) + ": <shape type=\"" + s.type +
                       "\">: participating media (its " + (c.name.empty() ? std::string("medium") : c.name) +
                       ") are not supported");
  s.check_children({"bsdf", "emitter"});
  Placed placed;
  Mesh mesh = p->second(*this, s, placed);
  Transform t = instance * placed.to_world;
  const Mat4& m = t.m;
  bool flip = s.get_bool("flip_normals", false);
  float3 lo{0, 0, 0}, hi{0, 0, 0};
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    float3& v = mesh.positions[i];
    v = xform_point(m, v);
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      s.fail("to_world takes vertex " + std::to_string(i) + " beyond float range");
    lo = i == 0 ? v : fmin(lo, v);
    hi = i == 0 ? v : fmax(hi, v);
  }
  // finite vertices whose distances are not (coordinates near 3.4e38): no edge, area or ray
  // between them can be computed
  if (!std::isfinite(length(hi - lo))) s.fail("its extent overflows float (coordinates near 3.4e38)");
  for (float3& n : mesh.normals) n = xform_normal(t, n);
  // A shape nothing can see renders as if it were not there: said, with the likely cause.
  if (triangles_with_area(mesh) == 0)
    warn(where(s) + ": <shape type=\"" + s.type + "\">: all " + std::to_string(mesh.indices.size() / 3) +
         " of its triangles have zero area, so it cannot be seen or lit" +
         (std::fabs(det3(m)) < 1e-30 ? " (its to_world is singular: a scale of 0?)" : ""));
  if (det3(m) < 0) flip = !flip;  // a mirroring transform reverses the winding
  if (flip) {
    for (size_t i = 0; i < mesh.indices.size(); i += 3) std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
    for (float3& n : mesh.normals) n = -n;
  }
  if (placed.smooth) compute_vertex_normals(mesh);
  auto bsdfs = s.children_of("bsdf");
  auto emitters = s.children_of("emitter");
  if (bsdfs.size() > 1) s.fail("more than one <bsdf>");
  if (emitters.size() > 1) s.fail("more than one <emitter>");
  mesh.material = bsdfs.empty() ? default_material(!emitters.empty()) : material(bsdfs[0]);
  if (!emitters.empty()) area_emitter(*emitters[0], mesh);
  s.check_used();
  count_triangles(s, mesh.indices.size() / 3);
  m_scene.meshes.push_back(std::move(mesh));
}

}  // namespace rf::mitsuba
