// builder.h: the loader's second stage: a parsed Document (xml.h) becomes a Scene. Each
// plugin family has its own file and a table from plugin name to parser:
//   bsdfs.cpp      <bsdf>          textures.cpp  <texture>
//   emitters.cpp   <emitter>       shapes.cpp    <shape>
//   sensors.cpp    <sensor>, <film>, <rfilter>, <sampler>, <integrator>
// A plugin reads its parameters through Object's typed access and ends with check_used():
// a parameter it did not read is an error (unsupported, or a typo), as in Mitsuba.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "scene/mitsuba/spectrum.h"
#include "scene/mitsuba/xml.h"
#include "scene/scene.h"

namespace rf::mitsuba {

class Builder {
 public:
  Builder(Document& doc, Scene& scene) : m_doc(doc), m_scene(scene) {}
  void build();

  // ---- plugin families
  int material(const ObjectPtr& b);  // bsdfs.cpp: index into Scene::materials (each object once)
  MaterialDesc bsdf(Object& b);      // bsdfs.cpp: one <bsdf> (wrappers recurse)
  int texture(const ObjectPtr& t);   // textures.cpp: index into Scene::textures
  void shape(Object& s, const Transform& instance = Transform{});  // shapes.cpp
  void emitter(Object& e);                   // emitters.cpp: an emitter that is not attached to a shape
  void area_emitter(Object& e, Mesh& mesh);  // emitters.cpp: one attached to `mesh`
  void sensor(Object& s);                    // sensors.cpp (and its film, rfilter and sampler)
  void integrator(Object& i);                // sensors.cpp

  // ---- shared parameter readers
  // A color: <rgb> (1 or 3 values), <spectrum> (a constant, wavelength:value pairs or a file,
  // reduced to RGB as Mitsuba's RGB variants do for `use`) or <float>. Where `tex` is given,
  // a nested or referenced <texture> of that name is accepted too (its index lands in *tex).
  float3 color(Object& o, const std::string& name, float3 def, SpectrumUse use, int* tex = nullptr);
  // A number that may also be a texture (its luminance is used, as Mitsuba's eval_1).
  float scalar(Object& o, const std::string& name, float def, int* tex);
  // The child objects named `name` that are textures; at most one.
  ObjectPtr texture_child(Object& o, const std::string& name);

  void warn(const std::string& what) { m_scene.warnings.push_back(what); }
  // Adds `added` triangles of shape `s` (texels of the image of `o`) to the scene's counts, and
  // the host memory they take; a located error past the bounds (shapes.cpp).
  void count_triangles(const Object& s, uint64_t added);
  void count_texels(const Object& o, uint64_t added) {
    m_texels += added;
    count_bytes(o, added * kHostBytesPerTexel);
  }
  void count_bytes(const Object& o, uint64_t added);
  // A triangle index is an int on the devices (RfHit::tri); and the host memory one takes,
  // from its mesh to the ray engine's structures (about 200 B measured on a 1M-triangle PLY).
  static constexpr int64_t kMaxSceneTriangles = (int64_t{1} << 31) - 1;
  static constexpr uint64_t kHostBytesPerTriangle = 256;
  // A texel: its linear RGB floats in the scene, in the compiled scene's data, on the device.
  static constexpr uint64_t kHostBytesPerTexel = 36;
  Document& doc() { return m_doc; }
  Scene& scene() { return m_scene; }
  // An asset file named by `o`'s parameter, searched along the scene's search path and kept in
  // Scene::inputs as `o`'s (`kind`: "a mesh", "a texture", ...).
  std::string input(const std::string& name, const Object& o, const char* kind) {
    std::string path = m_doc.search.resolve(name);
    m_scene.inputs.push_back({path, where(o) + ", " + kind});
    return path;
  }
  std::string where(const Object& o) const { return o.file + ":" + std::to_string(o.line); }

 private:
  Document& m_doc;
  Scene& m_scene;
  std::map<const Object*, int> m_materials, m_textures;
  std::map<int, int> m_scalar_checkerboards;  // a checkerboard read as one number: its swapped copy
  int m_default_material = -1, m_default_emitter_material = -1;
  bool m_have_sensor = false, m_have_integrator = false;
  uint64_t m_triangles = 0, m_texels = 0, m_host_bytes = 0;  // so far
  uint64_t m_host_memory = 0;                                // 0: not looked up yet

 public:
  int default_material(bool emits);  // Mitsuba's: diffuse 0.5 one-sided; black on an emitter
};

}  // namespace rf::mitsuba
