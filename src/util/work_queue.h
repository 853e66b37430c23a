// work_queue.h: a pool of threads (the native device's workers, the host film's). Jobs run
// in the order they are submitted, one at a time (a job may read what the one before it
// wrote: a light path's next bounce), each split into chunks that the threads take as they
// become free.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace rf {

class WorkQueue {
 public:
  // fn(begin, end, thread) processes items [begin, end) on thread `thread` (0..threads-1).
  using Body = std::function<void(uint32_t, uint32_t, int)>;

  // Throws std::runtime_error naming `what` ("the native device's workers") when the system
  // refuses a thread (util/threads.h).
  explicit WorkQueue(int threads, const std::string& what = "a pool of threads");
  ~WorkQueue();
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  int threads() const { return static_cast<int>(m_threads.size()); }
  // Queues a job over items [0, n) in chunks of `grain`; returns its ticket.
  uint64_t submit(uint32_t n, uint32_t grain, Body body);
  // Blocks until job `ticket` (and so every job before it) has finished. Rethrows what a
  // job threw (the first exception; the jobs after it are skipped).
  void wait(uint64_t ticket);
  // Blocks until every job has finished.
  void wait_all();

 private:
  struct Job {
    uint64_t ticket;
    uint32_t n, grain, next = 0, running = 0;
    Body body;
  };
  void run(int thread);
  void stop();  // ends and joins the threads

  std::mutex m_mutex;
  std::condition_variable m_work, m_done;
  std::deque<Job> m_jobs;
  uint64_t m_submitted = 0, m_finished = 0;
  bool m_stop = false;
  std::exception_ptr m_error;
  std::vector<std::thread> m_threads;
};

}  // namespace rf
