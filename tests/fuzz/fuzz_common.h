// fuzz_common.h: what the fuzz targets share (tests/fuzz/README.md). Each target writes the
// fuzzer's bytes to files in a private directory, because rayfilm's readers take paths (as a
// user gives them), and calls the reader: any exception derived from std::exception is a clean
// refusal; a crash, a sanitizer report, a hang or a blow-up of memory is a finding.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace rf_fuzz {

// A directory of this process's own, made once.
inline const std::string& work_dir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/rayfilm-fuzz-XXXXXX";
    const char* d = mkdtemp(tmpl);
    if (!d) std::abort();
    return std::string(d);
  }();
  return dir;
}

inline std::string write_file(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = work_dir() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

}  // namespace rf_fuzz
