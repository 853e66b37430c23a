#include "util/host_memory.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace rf {
namespace {

uint64_t read_u64_file(const char* path, uint64_t fallback) {
  std::ifstream f(path);
  std::string s;
  if (!(f >> s) || s.empty() || !std::isdigit(static_cast<unsigned char>(s[0]))) return fallback;
  return std::stoull(s);
}

}  // namespace

uint64_t host_memory_available() {
  uint64_t avail = 0;
  std::ifstream f("/proc/meminfo");
  std::string key;
  uint64_t kb;
  std::string unit;
  while (f >> key >> kb) {
    std::getline(f, unit);
    if (key == "MemAvailable:") avail = kb * 1024;
  }
  if (avail == 0) {
    long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0) avail = static_cast<uint64_t>(pages) * static_cast<uint64_t>(page);
  }
  const uint64_t limit = read_u64_file("/sys/fs/cgroup/memory.max", 0);
  if (limit > 0) {
    const uint64_t used = read_u64_file("/sys/fs/cgroup/memory.current", 0);
    avail = std::min(avail, limit > used ? limit - used : 0);
  }
  // An address-space limit (ulimit -v, as batch systems set it) less what the process maps now.
  struct rlimit as {};
  if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
    std::ifstream statm("/proc/self/statm");
    uint64_t pages = 0;
    statm >> pages;
    const uint64_t mapped = pages * static_cast<uint64_t>(sysconf(_SC_PAGE_SIZE));
    const uint64_t cap = static_cast<uint64_t>(as.rlim_cur);
    avail = std::min(avail, cap > mapped ? cap - mapped : 0);
  }
  // A cap of the user's, where the system's limits do not say what a job may take (a batch
  // system's memory request, a shared machine). A value that is no size is an error.
  if (const char* cap = std::getenv("RAYFILM_HOST_MEMORY"); cap && *cap)
    avail = std::min(avail, parse_size(cap, "RAYFILM_HOST_MEMORY"));
  return avail;
}

uint64_t parse_size(const std::string& text, const std::string& flag) {
  auto bad = [&]() -> uint64_t {
    throw std::invalid_argument(flag + " " + text + ": expected a size such as 4096, 512M, 20G or 1.5T");
  };
  size_t i = 0;
  while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) ++i;
  if (i == 0 || i > 20) return bad();
  double v;
  try {
    size_t used = 0;
    v = std::stod(text.substr(0, i), &used);
    if (used != i) return bad();
  } catch (...) {
    return bad();
  }
  std::string unit = text.substr(i);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (unit.size() > 1 && (unit.substr(1) == "B" || unit.substr(1) == "IB")) unit = unit.substr(0, 1);
  double mul = 1;
  if (unit == "" || unit == "B") mul = 1;
  else if (unit == "K") mul = 1024.0;
  else if (unit == "M") mul = 1024.0 * 1024;
  else if (unit == "G") mul = 1024.0 * 1024 * 1024;
  else if (unit == "T") mul = 1024.0 * 1024 * 1024 * 1024;
  else return bad();
  const double bytes = v * mul;
  if (!(bytes >= 1)) throw std::invalid_argument(flag + " " + text + ": the size must be at least 1 byte");
  if (bytes > 1e18) throw std::invalid_argument(flag + " " + text + ": larger than any machine (at most 1e18 bytes)");
  return static_cast<uint64_t>(bytes);
}

}  // namespace rf
