// Fuzz target: the reader of films to merge (film/film_file.h: rayfilm merge, Python's
// Film.read): the EXR header's provenance (identity, path counts, index ranges), then, for
// images up to 512^2, the pixels added into a film. A refusal is an std::invalid_argument; a
// film accepted must be one a render could make: its counts the samples of its ranges, every
// sum it adds finite and not negative (checked here, so that a wrong acceptance is a finding).
#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>

#include "film/film.h"
#include "film/film_file.h"
#include "fuzz_common.h"
#include "render/integrator.h"
#include "util/index_range.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rf_fuzz::write_file("f.exr", data, size);
  try {
    const rf::FilmFile f = rf::read_film_file(path, rf::merge_paths_per_sample);
    const uint64_t n = rf::ranges_size(f.provenance.ranges);
    if (n == 0 || (f.provenance.paths[0] != n && f.provenance.paths[1] != n)) std::abort();
    if (static_cast<uint64_t>(f.width) * f.height <= 512 * 512) {
      rf::MemoryFilm film(f.width, f.height, false);
      rf::add_film_file(f, film);
      for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) {
          const float4 s = film.sum(x, y);
          if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.z) || s.x < 0 || s.y < 0 || s.z < 0)
            std::abort();
        }
    }
  } catch (const std::exception&) {
  }
  return 0;
}
