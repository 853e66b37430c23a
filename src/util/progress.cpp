#include "util/progress.h"

#include <unistd.h>

#include <algorithm>

namespace rf {

static std::string fmt_seconds(double s) {
  char b[32];
  if (s < 60)
    std::snprintf(b, sizeof b, "%.1fs", s);
  else if (s < 3600)
    std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(b, sizeof b, "%dh%02dm", static_cast<int>(s) / 3600, (static_cast<int>(s) / 60) % 60);
  return b;
}

Progress::Progress(uint64_t total, std::string unit, bool quiet, FILE* out)
    : m_total(total), m_unit(std::move(unit)), m_quiet(quiet), m_tty(isatty(fileno(out)) != 0), m_out(out) {
  m_start = m_last = std::chrono::steady_clock::now();
}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
}

void Progress::update(uint64_t done) {
  m_done = std::min(done, m_total);
  if (m_quiet || m_done == m_total) return;  // finish() prints the last line
  auto now = std::chrono::steady_clock::now();
  double since = std::chrono::duration<double>(now - m_last).count();
  if (since < (m_tty ? 0.25 : 5.0)) return;
  m_last = now;
  print(false);
}

void Progress::finish() {
  if (m_quiet) return;
  print(true);
}

void Progress::print(bool final_line) {
  double el = elapsed();
  double frac = m_total ? static_cast<double>(m_done) / static_cast<double>(m_total) : 1.0;
  double rate = el > 0 ? static_cast<double>(m_done - std::min(m_first, m_done)) / el : 0.0;
  double eta = rate > 0 ? static_cast<double>(m_total - m_done) / rate : 0.0;
  if (m_tty) {
    const int width = 30;
    int filled = static_cast<int>(frac * width);
    std::string bar(static_cast<size_t>(filled), '=');
    if (filled < width) bar += '>' + std::string(static_cast<size_t>(width - filled - 1), ' ');
    std::fprintf(m_out, "\r[%s] %5.1f%%  %.3f M %s/s  elapsed %s  ETA %s   ", bar.c_str(), 100.0 * frac, rate * 1e-6,
                 m_unit.c_str(), fmt_seconds(el).c_str(), fmt_seconds(eta).c_str());
    if (final_line) std::fputc('\n', m_out);
  } else {
    std::fprintf(m_out, "progress: %.1f%% %llu/%llu %s %.3f M/s elapsed %s eta %s\n", 100.0 * frac,
                 static_cast<unsigned long long>(m_done), static_cast<unsigned long long>(m_total), m_unit.c_str(),
                 rate * 1e-6, fmt_seconds(el).c_str(), fmt_seconds(eta).c_str());
  }
  std::fflush(m_out);
}

}  // namespace rf
