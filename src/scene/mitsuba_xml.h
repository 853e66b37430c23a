// mitsuba_xml.h: the documented subset of Mitsuba 3's XML scene format (README, "Scene files").
//
// Anything outside the subset is an error that names the file, line and element, as are
// unknown or unused attributes and parameters, wrong types, missing files and undefined ids:
// a scene that renders in rayfilm renders the same in Mitsuba 3.
#pragma once
#include <map>
#include <stdexcept>
#include <string>

#include "scene/scene.h"

namespace rf {

// A user error in a scene file; what() starts with "FILE:LINE: ".
class SceneError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// `defines` are the -D name=value pairs; they override the file's <default> values.
Scene load_mitsuba_xml(const std::string& path, const std::map<std::string, std::string>& defines = {});

// An OBJ or PLY mesh rendered directly: a diffuse material, a camera framing the mesh from the
// front, and an area light behind the camera (README, "Scene files").
Scene load_mesh_scene(const std::string& path);

// Triangles of a mesh file (OBJ or PLY, through Assimp); normals and texture coordinates
// when the file has them (`flip_v`: v -> 1 - v). Throws SceneError naming `where` (file:line
// of the referencing element, or the path).
Mesh load_mesh_file(const std::string& path, const std::string& where, bool flip_v = false);

}  // namespace rf
