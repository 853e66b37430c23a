// mitsuba_xml.h: Mitsuba 3's XML scene format (docs/guide/scenes.md): the reader and its stages
// are in scene/mitsuba/ (xml.h parses, builder.h builds).
//
// What Mitsuba reads and rayfilm can render loads as Mitsuba loads it; anything else is an
// error that names the file, line and element, as are unknown or unused attributes and
// parameters, wrong types, missing files and undefined ids. What nothing in the scene uses
// is skipped, with a warning in Scene::warnings.
#pragma once
#include <map>
#include <string>

#include "scene/scene.h"
#include "scene/scene_error.h"

namespace rf {

// `defines` are the -D name=value pairs; they override the file's <default> values.
Scene load_mitsuba_xml(const std::string& path, const std::map<std::string, std::string>& defines = {});

// An OBJ or PLY mesh rendered directly: a diffuse material, a camera framing the mesh from the
// front, and an area light behind the camera (docs/guide/scenes.md).
Scene load_mesh_scene(const std::string& path);

}  // namespace rf
