#include "film/placement.h"

#include <sys/resource.h>
#include <sys/statfs.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "film/disk_film.h"

namespace rf {
namespace {

constexpr uint64_t kGiB = uint64_t{1} << 30;
constexpr long kTmpfsMagic = 0x01021994;
constexpr long kRamfsMagic = 0x858458f6;


// What the film may not take of what is available: the rest of the process (scene, device
// buffers, the writers' rows) and whatever else the machine runs.
uint64_t memory_margin(uint64_t available) { return std::max<uint64_t>(kGiB, available / 8); }
// Disk left free beside an out-of-core film's files.
uint64_t disk_margin(uint64_t free) { return std::min<uint64_t>(kGiB, free / 20); }

}  // namespace


DiskSpace disk_space(const std::string& dir, const std::string& flag) {
  struct statvfs vs;
  struct statfs fs;
  if (statvfs(dir.c_str(), &vs) != 0 || statfs(dir.c_str(), &fs) != 0)
    throw std::invalid_argument(flag + " " + dir + ": no such directory");
  if (access(dir.c_str(), W_OK | X_OK) != 0) throw std::invalid_argument(flag + " " + dir + ": not writable");
  DiskSpace d;
  d.free = static_cast<uint64_t>(vs.f_bavail) * static_cast<uint64_t>(vs.f_frsize);
  d.in_memory = static_cast<long>(fs.f_type) == kTmpfsMagic || static_cast<long>(fs.f_type) == kRamfsMagic;
  return d;
}


std::string format_bytes(uint64_t b) {
  static const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(b);
  int u = 0;
  while (v >= 1024.0 && u < 4) v /= 1024.0, ++u;
  char buf[48];
  if (u == 0) std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(b));
  else std::snprintf(buf, sizeof buf, v < 10 ? "%.2f %s" : (v < 100 ? "%.1f %s" : "%.0f %s"), v, units[u]);
  return buf;
}

uint64_t memory_film_bytes(int width, int height) {
  return static_cast<uint64_t>(width) * static_cast<uint64_t>(height) * sizeof(float4);
}

FilmPlan plan_film(const FilmRequest& req, uint64_t available, const DiskSpace* disk) {
  FilmPlan plan;
  const std::string size = std::to_string(req.width) + "x" + std::to_string(req.height);
  if (req.memory_limit > available)
    throw std::invalid_argument("--film-memory " + format_bytes(req.memory_limit) + " is more than the " +
                                format_bytes(available) + " of memory available now");
  const uint64_t limit =
      req.memory_limit ? req.memory_limit : (available > memory_margin(available) ? available - memory_margin(available) : 0);
  plan.memory = limit;
  const uint64_t in_memory = memory_film_bytes(req.width, req.height);
  if (in_memory <= limit) {
    plan.why = "in memory: " + format_bytes(in_memory) + " of the " + format_bytes(limit) + " it may use";
    return plan;
  }
  const std::string mem_part = "a " + size + " film needs " + format_bytes(in_memory) + " in memory, more than the " +
                               format_bytes(limit) + " it may use" + (req.memory_limit ? " (--film-memory)" : "");
  if (req.need_dense) throw std::invalid_argument("--film device: " + mem_part + "; use --film host");
  if (!disk) throw std::invalid_argument(mem_part);
  if (disk->in_memory)
    throw std::invalid_argument(mem_part + ", and --film-dir " + req.disk_dir +
                                " is in memory (tmpfs): name a directory on a disk");
  // Records take 16 bytes each on disk until a band is folded into float32 RGB sums (12 bytes a
  // pixel): the disk must hold the smaller of the two.
  const uint64_t sums = static_cast<uint64_t>(req.width) * static_cast<uint64_t>(req.height) * 3 * sizeof(float);
  const uint64_t records = req.max_records > 0 ? req.max_records * sizeof(float4) : sums;
  const uint64_t need = std::min(records, sums);
  const uint64_t budget = disk->free > disk_margin(disk->free) ? disk->free - disk_margin(disk->free) : 0;
  if (need > budget)
    throw std::invalid_argument(mem_part + ", and out of core " + format_bytes(need) + " on disk in " + req.disk_dir +
                                " (--film-dir), where " + format_bytes(disk->free) + " is free");
  const DiskFilm::Layout l = DiskFilm::layout_for(req.width, req.height, limit);
  if (l.band_rows == 0)
    throw std::invalid_argument(mem_part + "; out of core it needs " +
                                format_bytes(static_cast<uint64_t>(req.width) * sizeof(float4) + 4096) +
                                " of memory at least");
  plan.out_of_core = true;
  plan.disk_budget = budget;
  plan.why = "out of core: " + format_bytes(in_memory) + " does not fit in the " + format_bytes(limit) +
             " it may use; up to " + format_bytes(need) + " on disk in " + req.disk_dir + " (" +
             format_bytes(disk->free) + " free)";
  return plan;
}

std::unique_ptr<Film> place_film(const FilmRequest& req, std::string* why) {
  const uint64_t available = host_memory_available();
  FilmPlan plan;
  try {
    plan = plan_film(req, available, nullptr);
  } catch (const std::invalid_argument&) {
    // it does not fit in memory: see what the disk can take
    const DiskSpace disk = disk_space(req.disk_dir, "--film-dir");
    plan = plan_film(req, available, &disk);
  }
  if (why) *why = plan.why;
  if (!plan.out_of_core) return std::make_unique<MemoryFilm>(req.width, req.height, req.huge_pages, req.threads);
  return std::make_unique<DiskFilm>(req.width, req.height, req.disk_dir, plan.memory, plan.disk_budget);
}

}  // namespace rf
