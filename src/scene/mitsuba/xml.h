// xml.h: Mitsuba 3's XML scene format as a document of objects (the first of the loader's
// two stages; builder.h turns the document into a Scene).
//
// The document is what Mitsuba's parser makes of the files before it instantiates anything:
// <default> values and -D definitions substituted into every attribute ($name, longest
// name first, \$ escaped), <include>s merged (scene roots into their parent, object roots as
// a child), <path> folders on the search path, <alias>es, references resolved by id anywhere
// in the document (forward ones too), files of version < 2.0 upgraded (camelCase parameter
// names, diffuse_reflectance, uoffset/uscale). Errors name the file and line (SceneError).
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "scene/mitsuba/transform.h"
#include "scene/scene.h"
#include "scene/scene_error.h"

namespace rf::mitsuba {

// Numbers in attribute values, as Mitsuba reads them (whitespace- or comma-separated lists).
// Errors name the file and line.
float parse_number(const std::string& file, int line, const std::string& s);
std::vector<float> parse_list(const std::string& file, int line, const std::string& s);
float3 parse_vec3(const std::string& file, int line, const std::string& s);  // 1 or 3 numbers

// A parameter: <float>, <integer>, <boolean>, <string>, <rgb>, <spectrum>, <point>,
// <vector> or <transform>.
struct Property {
  std::string kind;   // the element's name
  std::string value;  // the substituted value attribute (float ... spectrum)
  float3 vec;         // point, vector
  Transform matrix;   // transform
  std::string file;
  int line = 0;
  bool used = false;  // read by a plugin; everything must be (typos are errors)
};

struct Object;
using ObjectPtr = std::shared_ptr<Object>;

// A nested object or a <ref>, with the name it was given (Mitsuba's parameter name).
struct Child {
  std::string name;
  ObjectPtr object;
  std::string ref_id;  // a <ref>: the id it names
  std::string file;
  int line = 0;
  bool used = false;  // taken by the plugin (Object::check_used reports textures nobody took)
};

// A plugin element: <shape>, <bsdf>, <texture>, <emitter>, <sensor>, <film>, <rfilter>,
// <sampler>, <integrator>, <medium>, <phase> or <volume>.
struct Object {
  std::string tag, type, id, name;
  std::string file;
  int line = 0;
  std::map<std::string, Property> props;
  std::vector<Child> children;
  int references = 0;  // <ref>s that name it

  // "FILE:LINE: <tag type="T">: what"
  [[noreturn]] void fail(const std::string& what) const;
  [[noreturn]] void fail_at(const Property& p, const std::string& what) const;

  // Typed access; each marks the parameter read. Wrong kinds are errors.
  bool has(const std::string& name) const { return props.count(name) != 0; }
  Property* find(const std::string& name, std::initializer_list<const char*> kinds);
  float get_float(const std::string& name, float def);
  int get_int(const std::string& name, int def);
  bool get_bool(const std::string& name, bool def);
  std::string get_string(const std::string& name, const std::string& def);
  Transform get_transform(const std::string& name);
  // Reads and ignores parameters that change nothing rayfilm computes (output formats,
  // sampler internals): `names` is the plugin's own list.
  void accept(std::initializer_list<const char*> names);
  // Every parameter must have been read, and every nested or referenced texture taken:
  // anything left is unsupported, or a typo.
  void check_used() const;

  std::vector<ObjectPtr> children_of(const std::string& tag) const;
  // Only children with these tags (and names, where a list is given) are allowed.
  void check_children(std::initializer_list<const char*> tags) const;
};

// Where relative file names are looked for: the main scene's folder and the <path> folders,
// the most recent first (Mitsuba's FileResolver).
struct SearchPath {
  std::vector<std::string> dirs;
  void prepend(const std::string& dir) { dirs.insert(dirs.begin(), dir); }
  // The first existing dir/name; `name` itself if absolute or found nowhere.
  std::string resolve(const std::string& name) const;
  // The folders, for messages.
  std::string describe() const;
};

struct Document {
  std::string main_file;
  std::vector<ObjectPtr> top;  // the scene's objects in document order (includes merged)
  std::map<std::string, ObjectPtr> ids;
  SearchPath search;  // as it stands after the whole scene (where assets are looked for)
  std::vector<Scene::Input> files;  // the scene files read: the main one and every include
};

// Reads `path` and everything it includes. `defines` (-D name=value) override <default>s;
// a define that no attribute uses is an error, as in Mitsuba.
Document parse_document(const std::string& path, const std::map<std::string, std::string>& defines);

}  // namespace rf::mitsuba
