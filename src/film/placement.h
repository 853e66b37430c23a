// placement.h: where a film goes (docs/film.md, "Placement"). In host memory when it fits in
// the memory rayfilm may use, else out of core (disk_film.h) when the disk can take it; if
// neither, the render is refused before it starts, with what it needs and what there is.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "film/film.h"
#include "util/host_memory.h"

namespace rf {


struct DiskSpace {
  uint64_t free = 0;       // bytes an unprivileged writer may still use
  bool in_memory = false;  // a tmpfs or ramfs: its files take memory, not disk
};
// The file system holding `dir`; throws std::invalid_argument naming `flag` when `dir` is
// not a writable directory.
DiskSpace disk_space(const std::string& dir, const std::string& flag);

// 1536 MiB -> "1.5 GiB"
std::string format_bytes(uint64_t bytes);

struct FilmRequest {
  int width = 0, height = 0;
  uint64_t memory_limit = 0;  // --film-memory: 0 = what the system says is available, less a margin
  std::string disk_dir;       // --film-dir: where an out-of-core film keeps its bands
  uint64_t max_records = 0;   // at most this many records will be added (0: unknown)
  bool huge_pages = true;
  int threads = 1;
  bool need_dense = false;    // --film device: the image must be one dense array in memory
};

// Where a film goes, given the memory available and the disk (null: not looked at yet).
// Throws std::invalid_argument with the one-line reason where it fits neither.
struct FilmPlan {
  bool out_of_core = false;
  uint64_t memory = 0;       // what the film may take of host memory
  uint64_t disk_budget = 0;  // out of core: what its band files may take
  std::string why;           // one line on the choice
};
FilmPlan plan_film(const FilmRequest& req, uint64_t available, const DiskSpace* disk);

// The film for a render, or std::invalid_argument with one line saying what the film needs
// and what is available. `why` gets one line on the choice, for the summary.
std::unique_ptr<Film> place_film(const FilmRequest& req, std::string* why);

// Bytes a film of that size needs in memory (16 per pixel).
uint64_t memory_film_bytes(int width, int height);

}  // namespace rf
