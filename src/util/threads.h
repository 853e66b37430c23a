// threads.h: starting a thread where the system may refuse one (its limit on processes or on
// virtual memory, as batch systems set with ulimit -u and -v): a clear error instead of the
// std::system_error that, thrown while other threads run, ended the process in std::terminate.
#pragma once
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>

namespace rf {

// The most threads any option may ask for (--threads, --film-threads, bench film --threads,
// Python's threads): more than any machine rayfilm runs on has cores, few enough to start.
constexpr int kMaxThreads = 4096;

// The message for a thread that could not be started for `what` ("the native device's
// workers"), after `started` of `wanted` were.
inline std::string thread_refused(const std::string& what, int started, int wanted, const std::system_error& e) {
  return "cannot start " +
         (wanted > 1 ? "thread " + std::to_string(started + 1) + " of " + std::to_string(wanted)
                     : std::string("a thread")) +
         " for " + what + ": " + e.code().message() +
         " (the system's limit on threads or on memory, ulimit -u and -v; fewer threads may do)";
}

// std::thread(f), or std::runtime_error saying what could not be started.
template <class F>
std::thread start_thread(const std::string& what, F&& f) {
  try {
    return std::thread(std::forward<F>(f));
  } catch (const std::system_error& e) {
    throw std::runtime_error(thread_refused(what, 0, 1, e));
  }
}

}  // namespace rf
