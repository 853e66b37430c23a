// scene_file.h: a scene from a file, by its extension: Mitsuba 3 XML (with `<default>` values
// overridden), or an OBJ/PLY mesh to look at. What `rayfilm render FILE` and Python's
// rayfilm.load_file read.
#pragma once
#include <map>
#include <string>

#include "scene/scene.h"

namespace rf {

// Throws std::invalid_argument for a file that is missing, a directory, not a regular file (a
// FIFO would block forever), unreadable or of an unknown format, or defines for a mesh;
// SceneError (scene_error.h) for bad content, with its file and line. `defines_flag` names
// the option that sets defines in that message ("-D", Python's keyword arguments).
Scene load_scene_file(const std::string& path, const std::map<std::string, std::string>& defines,
                      const std::string& defines_flag = "-D");

}  // namespace rf
