// Fuzz target: the Mitsuba XML loader with includes, references, defaults and the meshes,
// textures and scene compilation it leads to. The input is split at lines "%%%%" into
// scene.xml and a.xml, b.xml, c.xml, so that <include filename="a.xml"/> reaches a file the
// fuzzer writes too (and a cycle or fan-out of includes can be built). The test scenes' assets
// (cbox_walls.xml, meshes, textures) lie beside them, so that the seeds load whole.
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>

#include "fuzz_common.h"
#include "scene/mitsuba_xml.h"
#include "scene/scene.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // The scene's triangles are bounded by the memory the host has (builder.h): here 1 GiB, so
  // that flattened instances stop well within the fuzzer's 2 GB limit on this process.
  setenv("RAYFILM_HOST_MEMORY", "1G", 1);
  for (const char* f : {"cbox_walls.xml", "tetra.obj", "prism.ply", "checker.png", "checker.jpg", "sky.exr",
                        "bumps.png", "normals.png"})
    std::filesystem::copy_file(std::string(RF_SOURCE_DIR) + "/tests/scenes/" + f, rf_fuzz::work_dir() + "/" + f,
                               std::filesystem::copy_options::overwrite_existing);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char* const names[] = {"scene.xml", "a.xml", "b.xml", "c.xml"};
  const std::string in(reinterpret_cast<const char*>(data), size);
  size_t at = 0;
  for (int k = 0; k < 4; ++k) {
    size_t end = in.find("\n%%%%\n", at);
    const std::string part =
        k == 3 || end == std::string::npos ? in.substr(std::min(at, in.size())) : in.substr(at, end - at);
    rf_fuzz::write_file(names[k], reinterpret_cast<const uint8_t*>(part.data()), part.size());
    at = end == std::string::npos ? in.size() : end + 6;
  }
  try {
    rf::Scene scene = rf::load_mitsuba_xml(rf_fuzz::work_dir() + "/scene.xml", {{"spp", "4"}});
    rf::CompiledScene cs = rf::compile_scene(scene, false);
    (void)cs;
  } catch (const std::exception&) {
  }
  return 0;
}
