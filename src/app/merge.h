// merge.h: `rayfilm merge`: films of disjoint parts of one render added into one image
// (film/film_file.h; docs/distributed.md).
#pragma once
#include <string>
#include <vector>

namespace rf {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string output, png;
  float exposure = 0.0f;
  std::string exr_compression = "zip";
  std::string film_memory, film_dir;
  bool quiet = false;
};

// Checks every input and the output before reading any pixel; throws std::invalid_argument
// with one line (a file that is not a rayfilm film, films that differ or overlap).
int cmd_merge(const MergeArgs& m);

}  // namespace rf
