// progress.h: the one progress reporter. On a terminal: a bar redrawn in place with percent,
// rate, elapsed and ETA. Otherwise: one plain, greppable line every few seconds.
#pragma once
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace rf {

class Progress {
 public:
  // `unit` names what is counted ("samples", "light paths"). quiet: print nothing.
  Progress(uint64_t total, std::string unit, bool quiet = false, FILE* out = stderr);
  // The count a resumed task starts from (its rate counts what it does itself).
  void start_from(uint64_t done) { m_done = m_first = done; }
  void update(uint64_t done);
  void finish();
  double elapsed() const;

 private:
  void print(bool final_line);
  uint64_t m_total, m_done = 0, m_first = 0;
  std::string m_unit;
  bool m_quiet, m_tty;
  FILE* m_out;
  std::chrono::steady_clock::time_point m_start, m_last;
};

}  // namespace rf
