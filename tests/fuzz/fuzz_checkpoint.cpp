// Fuzz target: the checkpoint reader, its header and then (for images up to 512^2) the film,
// the chains' state and the checksum, into an in-memory film.
//
// A mutated checkpoint almost never passes its CRC, so the checks behind it (the counts
// against each other and the integrator, the pixels, the chains' state: what an edit with the
// checksum recomputed reaches) would go unfuzzed. The custom mutator below mutates a
// checkpoint's header or body and then rebuilds its size, trailer and CRC, three times in four;
// the rest are plain byte mutations (what an accident does). A checkpoint read whole must be
// one a render could have written: checked here, so that a wrong acceptance is a finding.
#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "film/film.h"
#include "fuzz_common.h"
#include "render/checkpoint.h"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  std::minstd_rand rng(seed);
  constexpr size_t kTrailer = 16;
  uint64_t h = 0;
  if (size >= 16 + kTrailer && std::memcmp(data, "RFCHKPT\n", 8) == 0 && rng() % 4 != 0) {
    std::memcpy(&h, data + 8, 8);
    if (h <= size - 16 - kTrailer) {
      std::vector<uint8_t> header(data + 16, data + 16 + h), body(data + 16 + h, data + size - kTrailer);
      std::vector<uint8_t>& part = rng() % 10 < 7 ? header : body;
      const size_t used = part.size();
      part.resize(used * 2 + 64);
      part.resize(LLVMFuzzerMutate(part.data(), used, part.size()));
      std::vector<uint8_t> out(data, data + 8);
      const uint64_t hn = header.size();
      out.insert(out.end(), reinterpret_cast<const uint8_t*>(&hn), reinterpret_cast<const uint8_t*>(&hn) + 8);
      out.insert(out.end(), header.begin(), header.end());
      out.insert(out.end(), body.begin(), body.end());
      const uint64_t end = out.size();
      const uint32_t crc = static_cast<uint32_t>(crc32_z(crc32_z(0L, Z_NULL, 0), out.data() + 8, end - 8));
      out.insert(out.end(), reinterpret_cast<const uint8_t*>(&end), reinterpret_cast<const uint8_t*>(&end) + 8);
      out.insert(out.end(), reinterpret_cast<const uint8_t*>(&crc), reinterpret_cast<const uint8_t*>(&crc) + 4);
      out.insert(out.end(), {'E', 'N', 'D', '\n'});
      if (out.size() <= max_size) {
        std::memcpy(data, out.data(), out.size());
        return out.size();
      }
    }
  }
  return LLVMFuzzerMutate(data, size, max_size);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rf_fuzz::write_file("c.rfck", data, size);
  try {
    const rf::Checkpoint head = rf::read_checkpoint(path);
    if (head.state.done > head.samples) std::abort();
    if (static_cast<uint64_t>(head.width) * head.height <= 512 * 512) {
      rf::MemoryFilm film(head.width, head.height, false);
      const rf::Checkpoint ck = rf::read_checkpoint(path, &film);
      for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) {
          const float4 s = film.sum(x, y);
          if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.z) || s.x < 0 || s.y < 0 || s.z < 0)
            std::abort();
        }
      for (float u : ck.state.chain_state.samples)
        if (!(u >= 0.0f && u <= 1.0f)) std::abort();
    }
  } catch (const std::exception&) {
  }
  return 0;
}
