// paths.h: where rayfilm writes files (images, checkpoints): checked before any work is done.
#pragma once
#include <string>

namespace rf {

// The directory part of a path ("." for a bare name, "/" for a file in the root).
std::string directory_of(const std::string& path);

// Throws std::invalid_argument starting "FLAG PATH: " when no file could be written at `path`:
// its directory missing or not a directory, the name a directory or another non-regular file,
// longer than the file system allows, or `probe` (the temporary file the writer will use, in
// the same directory) not creatable (a read-only file system, /proc, no write permission).
void check_destination(const std::string& path, const std::string& flag, const std::string& probe);

}  // namespace rf
