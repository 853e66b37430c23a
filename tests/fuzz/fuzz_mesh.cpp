// Fuzz target: the mesh readers (PLY in ASCII and binary, OBJ, Mitsuba's serialized), chosen by
// the input's first byte, then the mesh's validation and normals as a scene uses them.
#include <exception>
#include <string>

#include "fuzz_common.h"
#include "scene/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const names[] = {"m.ply", "m.obj", "m.serialized"};
  const std::string path = rf_fuzz::write_file(names[data[0] % 3], data + 1, size - 1);
  try {
    rf::MeshOptions opt;
    rf::Mesh m = rf::load_mesh_file(path, "fuzz.xml:1", opt);
    rf::compute_vertex_normals(m);
  } catch (const std::exception&) {
  }
  return 0;
}
