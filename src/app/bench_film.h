// bench_film.h: `rayfilm bench film`, the host film's throughput in records per second by
// image size, record order and contribution method, each as a fraction of the random
// read-modify-write rate this machine reaches over the same memory (docs/film.md).
#pragma once
#include <string>
#include <vector>

namespace rf {

struct FilmBenchOptions {
  std::vector<std::string> sizes = {"1024", "4096", "16384", "32768x16384"};
  size_t records = size_t{1} << 22;  // records per timed pass
  int repeats = 5;                   // passes; the median is reported
  int threads = 0;                   // rayfilm's contribution threads (0: every core)
  bool json = false;
};

// Runs the benchmark and prints its table (or JSON) to stdout; returns the exit status.
int bench_film(const FilmBenchOptions& opt);

}  // namespace rf
