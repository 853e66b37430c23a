#include "util/work_queue.h"

#include <algorithm>
#include <stdexcept>

#include "util/threads.h"

namespace rf {

WorkQueue::WorkQueue(int threads, const std::string& what) {
  const int n = std::max(1, threads);
  try {
    for (int i = 0; i < n; ++i) m_threads.emplace_back([this, i] { run(i); });
  } catch (const std::system_error& e) {
    const int started = static_cast<int>(m_threads.size());
    stop();  // the ones that started end before the error leaves
    throw std::runtime_error(thread_refused(what, started, n, e));
  }
}

WorkQueue::~WorkQueue() { stop(); }

void WorkQueue::stop() {
  {
    std::lock_guard<std::mutex> lock(m_mutex);
    m_stop = true;
  }
  m_work.notify_all();
  for (std::thread& t : m_threads)
    if (t.joinable()) t.join();
}

uint64_t WorkQueue::submit(uint32_t n, uint32_t grain, Body body) {
  uint64_t ticket;
  {
    std::lock_guard<std::mutex> lock(m_mutex);
    ticket = ++m_submitted;
    if (n == 0)  // nothing to do: one chunk that does nothing keeps the tickets in order
      m_jobs.push_back({ticket, 1, 1, 0, 0, [](uint32_t, uint32_t, int) {}});
    else
      m_jobs.push_back({ticket, n, std::max<uint32_t>(1, grain), 0, 0, std::move(body)});
  }
  m_work.notify_all();
  return ticket;
}

void WorkQueue::run(int thread) {
  std::unique_lock<std::mutex> lock(m_mutex);
  for (;;) {
    // The front job, while it has chunks left. A job whose chunks are all taken holds the
    // next one back until its last chunk is done.
    m_work.wait(lock, [&] { return m_stop || (!m_jobs.empty() && m_jobs.front().next < m_jobs.front().n); });
    if (m_stop) return;
    Job& job = m_jobs.front();  // stays valid: a running job is never popped
    const uint32_t begin = job.next, end = std::min(job.n, begin + job.grain);
    job.next = end;
    job.running += 1;
    const bool skip = m_error != nullptr;  // after a failure, the queued work is dropped
    lock.unlock();
    std::exception_ptr error;
    if (!skip) {
      try {
        job.body(begin, end, thread);
      } catch (...) {
        error = std::current_exception();
      }
    }
    lock.lock();
    if (error && !m_error) m_error = error;
    job.running -= 1;
    if (job.next >= job.n && job.running == 0) {
      m_finished = job.ticket;
      m_jobs.pop_front();
      m_done.notify_all();
      m_work.notify_all();
    }
  }
}

void WorkQueue::wait(uint64_t ticket) {
  std::unique_lock<std::mutex> lock(m_mutex);
  m_done.wait(lock, [&] { return m_finished >= ticket; });
  if (m_error) {
    // the jobs after the failed one are being skipped: let them go, then report
    m_done.wait(lock, [&] { return m_finished >= m_submitted; });
    std::exception_ptr e = m_error;
    m_error = nullptr;
    std::rethrow_exception(e);
  }
}

void WorkQueue::wait_all() {
  uint64_t last;
  {
    std::lock_guard<std::mutex> lock(m_mutex);
    last = m_submitted;
  }
  wait(last);
}

}  // namespace rf
