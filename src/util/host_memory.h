// host_memory.h: the memory this process may take, and sizes as users write them.
#pragma once
#include <cstdint>
#include <string>

namespace rf {

// Memory this process may still take: the kernel's MemAvailable, capped by the cgroup's
// limit less its usage where one is set (cgroup v2, memory.max) and by the process's
// address-space limit (ulimit -v, as batch systems set it) less what it maps now, and by
// $RAYFILM_HOST_MEMORY (a size: 8G) where set. Throws std::invalid_argument for a bad size.
uint64_t host_memory_available();

// "512M", "20G", "1.5T", "4096" (bytes), binary units (K, M, G, T, optional B or iB);
// throws std::invalid_argument naming `flag` on anything else.
uint64_t parse_size(const std::string& text, const std::string& flag);

}  // namespace rf
