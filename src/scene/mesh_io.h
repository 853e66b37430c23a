// mesh_io.h: triangle meshes from files: PLY and OBJ (rayfilm's own bounded readers)
// and Mitsuba's .serialized (zlib). docs/assets.md says why these readers.
//
// Every reader checks what it reads before it allocates or indexes: counts in headers
// against the bytes the file really has, indices against the vertex count, numbers for
// finiteness. A broken or hostile file is a SceneError naming `where` (the referencing
// file:line) and the mesh file, never a crash or an allocation the file cannot back.
#pragma once
#include <string>

#include "scene/scene.h"
#include "scene/scene_error.h"

namespace rf {

struct MeshOptions {
  bool flip_v = false;          // texture v -> 1 - v (Mitsuba's flip_tex_coords)
  bool face_normals = false;    // drop vertex normals: flat shading
  int shape_index = 0;          // .serialized: which of the file's meshes
  std::string format;           // "ply", "obj" or "serialized"; empty: by the file's extension
  bool compute_normals = true;  // false: leave them to the caller (after its transform, as Mitsuba)
};

// Reads a mesh in opt.format, or by its extension (.ply, .obj, .serialized; case-insensitive).
// Polygons are split into triangle fans, as Mitsuba does. Without vertex normals (and unless
// face_normals), normals are computed as Mitsuba computes them (opt.compute_normals).
Mesh load_mesh_file(const std::string& path, const std::string& where, const MeshOptions& opt = {});

Mesh load_ply(const std::string& path, const std::string& where, const MeshOptions& opt);
Mesh load_obj(const std::string& path, const std::string& where, const MeshOptions& opt);
Mesh load_serialized(const std::string& path, const std::string& where, const MeshOptions& opt);

// Angle-weighted vertex normals (Thuermer and Wuethrich 1998, as Mitsuba's
// recompute_vertex_normals); vertices of no face with area get zero.
void compute_vertex_normals(Mesh& m);

}  // namespace rf
