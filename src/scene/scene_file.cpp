// scene_file.cpp: loading a scene file by its extension (scene_file.h).
#include "scene/scene_file.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "scene/mitsuba_xml.h"

namespace rf {

Scene load_scene_file(const std::string& path, const std::map<std::string, std::string>& defines,
                      const std::string& defines_flag) {
  struct stat sb;
  if (stat(path.c_str(), &sb) != 0) throw std::invalid_argument("scene file " + path + " does not exist");
  if (S_ISDIR(sb.st_mode)) throw std::invalid_argument("scene file " + path + " is a directory");
  if (!S_ISREG(sb.st_mode))  // opening a FIFO would wait for a writer forever
    throw std::invalid_argument("scene file " + path + " is not a regular file (a FIFO, socket or device)");
  if (!std::ifstream(path))
    throw std::invalid_argument("scene file " + path + " cannot be read: " + std::strerror(errno));
  std::string ext = path.substr(path.find_last_of('.') + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "xml") return load_mitsuba_xml(path, defines);
  if (ext == "obj" || ext == "ply") {
    if (!defines.empty()) throw std::invalid_argument(defines_flag + " applies to XML scene files only");
    return load_mesh_scene(path);
  }
  throw std::invalid_argument("scene file " + path + ": unknown format (use .xml, .obj or .ply)");
}

}  // namespace rf
