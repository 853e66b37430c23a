// teapot_ply: writes rayfilm's tessellated Newell teapot (object space, z up) as a binary PLY
// with vertex normals, the mesh of the teapot parity scene (tests/scenes/teapot.xml), so that
// Mitsuba 3 and rayfilm render the very same triangles. Usage: teapot_ply OUT.ply
#include <cstdio>
#include <cstring>

#include "scene/builtin.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: teapot_ply OUT.ply\n");
    return 2;
  }
  rf::Mesh m = rf::tessellate_teapot(12);
  FILE* f = std::fopen(argv[1], "wb");
  if (!f) {
    std::perror(argv[1]);
    return 1;
  }
  std::fprintf(f,
               "ply\nformat binary_little_endian 1.0\nelement vertex %zu\nproperty float x\nproperty float y\n"
               "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face %zu\n"
               "property list uchar int vertex_indices\nend_header\n",
               m.positions.size(), m.indices.size() / 3);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const float v[6] = {m.positions[i].x, m.positions[i].y, m.positions[i].z,
                        m.normals[i].x,   m.normals[i].y,   m.normals[i].z};
    std::fwrite(v, sizeof(float), 6, f);
  }
  for (size_t i = 0; i < m.indices.size(); i += 3) {
    unsigned char n = 3;
    const int idx[3] = {static_cast<int>(m.indices[i]), static_cast<int>(m.indices[i + 1]),
                        static_cast<int>(m.indices[i + 2])};
    std::fwrite(&n, 1, 1, f);
    std::fwrite(idx, sizeof(int), 3, f);
  }
  return std::fclose(f) == 0 ? 0 : 1;
}
