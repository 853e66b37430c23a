// Fuzz target: the checkpoint reader, its header and then (for images up to 512^2) the film,
// the chains' state and the checksum, into an in-memory film.
#include <exception>
#include <string>

#include "film/film.h"
#include "fuzz_common.h"
#include "render/checkpoint.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rf_fuzz::write_file("c.rfck", data, size);
  try {
    const rf::Checkpoint head = rf::read_checkpoint(path);
    if (static_cast<uint64_t>(head.width) * head.height <= 512 * 512) {
      rf::MemoryFilm film(head.width, head.height, false);
      rf::read_checkpoint(path, &film);
    }
  } catch (const std::exception&) {
  }
  return 0;
}
