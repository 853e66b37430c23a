// world.h with MPI (Open MPI, or any MPI-3 library).
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "mpi/world.h"
#include "util/threads.h"

namespace rf {
namespace {

constexpr int kTagAsk = 11;   // a rank asks for up to N indices (N = 0: it is done)
constexpr int kTagGive = 12;  // rank 0's answer: [begin, end), empty when none are left

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    char msg[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, msg, &len);
    throw std::runtime_error(std::string(what) + " failed: " + std::string(msg, static_cast<size_t>(len)));
  }
}

// The launchers' environment: Open MPI's mpirun, PMIx (Open MPI 5, Slurm), PMI (MPICH, Slurm).
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

// Rank 0 of a dynamic schedule: its own devices take from the queue directly; a thread answers
// the other ranks (the only thread calling MPI meanwhile: MPI_THREAD_SERIALIZED suffices). It
// polls with MPI_Test and a short sleep, so that it costs rank 0 no core.
class ServingSource final : public RankSource {
 public:
  ServingSource(IndexRange all, int size) : m_queue(all.begin, all.end), m_first(all.begin) {
    m_thread = start_thread("rank 0's server of index ranges", [this, size] { serve(size - 1); });
  }
  ~ServingSource() override {  // (an error before finish): the other ranks get no more indices
    m_queue.close();
    if (m_thread.joinable()) m_thread.join();
  }
  bool next(uint32_t want, IndexRange* r) override { return m_queue.next(want, r); }
  void close() override { m_queue.close(); }
  void finish() override {
    if (m_thread.joinable()) m_thread.join();
    if (m_error) std::rethrow_exception(m_error);
  }
  uint64_t handed_out() const override { return m_queue.position() - m_first; }

 private:
  void serve(int ranks) {
    try {
      while (ranks > 0) {
        uint32_t want = 0;
        MPI_Request req;
        check(MPI_Irecv(&want, 1, MPI_UINT32_T, MPI_ANY_SOURCE, kTagAsk, MPI_COMM_WORLD, &req), "MPI_Irecv");
        MPI_Status st;
        for (int done = 0; !done;) {
          check(MPI_Test(&req, &done, &st), "MPI_Test");
          if (!done) std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        if (want == 0) {
          --ranks;
          continue;
        }
        IndexRange r;
        uint64_t out[2] = {0, 0};
        if (m_queue.next(want, &r)) out[0] = r.begin, out[1] = r.end;
        check(MPI_Send(out, 2, MPI_UINT64_T, st.MPI_SOURCE, kTagGive, MPI_COMM_WORLD), "MPI_Send");
      }
    } catch (...) {
      m_error = std::current_exception();
      m_queue.close();
    }
  }
  RangeQueue m_queue;
  uint64_t m_first;
  std::thread m_thread;
  std::exception_ptr m_error;
};

// Another rank of a dynamic schedule: each piece asked of rank 0 (one round trip per batch;
// the devices of this rank ask in turn).
class AskingSource final : public RankSource {
 public:
  bool next(uint32_t want, IndexRange* r) override {
    std::lock_guard<std::mutex> g(m_lock);
    if (m_empty) return false;
    uint64_t got[2] = {0, 0};
    check(MPI_Send(&want, 1, MPI_UINT32_T, 0, kTagAsk, MPI_COMM_WORLD), "MPI_Send");
    check(MPI_Recv(got, 2, MPI_UINT64_T, 0, kTagGive, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    if (got[1] <= got[0]) {
      m_empty = true;
      return false;
    }
    *r = {got[0], got[1]};
    return true;
  }
  void close() override {
    std::lock_guard<std::mutex> g(m_lock);
    m_empty = true;
  }
  void finish() override {
    std::lock_guard<std::mutex> g(m_lock);
    const uint32_t done = 0;
    check(MPI_Send(&done, 1, MPI_UINT32_T, 0, kTagAsk, MPI_COMM_WORLD), "MPI_Send");
  }

 private:
  std::mutex m_lock;
  bool m_empty = false;
};

// Static: this rank's pieces r, r + K, ... of kStaticChunk indices, cut to what a device asks.
class InterleavedSource final : public RankSource {
 public:
  InterleavedSource(IndexRange all, int rank, int size)
      : m_all(all), m_rank(rank), m_size(size), m_chunk(static_chunk(all.size(), size)) {}
  bool next(uint32_t want, IndexRange* r) override {
    std::lock_guard<std::mutex> g(m_lock);
    if (m_closed) return false;
    if (m_at >= m_end) {  // the next piece of this rank
      const uint64_t piece = static_cast<uint64_t>(m_rank) + m_pieces * static_cast<uint64_t>(m_size);
      if (piece >= (m_all.size() + m_chunk - 1) / m_chunk) return false;
      m_at = m_all.begin + piece * m_chunk;
      m_end = std::min(m_all.end, m_at + m_chunk);
      ++m_pieces;
    }
    *r = {m_at, std::min(m_end, m_at + want)};
    m_at = r->end;
    return true;
  }
  void close() override {
    std::lock_guard<std::mutex> g(m_lock);
    m_closed = true;
  }
  void finish() override {}

 private:
  std::mutex m_lock;
  IndexRange m_all;
  int m_rank, m_size;
  uint64_t m_chunk;
  uint64_t m_pieces = 0, m_at = 0, m_end = 0;
  bool m_closed = false;
};

// RankShare as one fixed-size message.
struct ShareMessage {
  char host[64];
  int32_t devices;
  uint64_t samples, batches, records, light_bounces;
  double seconds, device_seconds, copy_seconds, contribute_seconds, wait_seconds;
  uint64_t added, empty, zero, rejected_coords, rejected_nonfinite;
};

World* g_world = nullptr;

}  // namespace

bool mpi_available() { return true; }

uint64_t static_chunk(uint64_t total, int ranks) {
  const uint64_t per = total / (16 * static_cast<uint64_t>(ranks > 0 ? ranks : 1));
  uint64_t c = uint64_t{1} << 12;
  while (c * 2 <= per && c < (uint64_t{1} << 18)) c *= 2;
  return c;
}

World& World::init(int* argc, char*** argv) {
  static World w;
  g_world = &w;
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  w.m_host = host;
  if (!launched_by_mpi()) return w;
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
    std::fprintf(stderr, "rayfilm: error: MPI_Init_thread failed\n");
    std::exit(1);
  }
  w.m_mpi = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &w.m_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.m_size);
  if (provided < MPI_THREAD_SERIALIZED && w.m_size > 1) {
    std::fprintf(stderr,
                 "rayfilm: error: %s: the MPI library does not allow calls from several threads in turn "
                 "(MPI_THREAD_SERIALIZED)\n",
                 w.who().c_str());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  return w;
}

World& World::get() {
  if (!g_world) throw std::logic_error("World::get before World::init");
  return *g_world;
}

std::string World::who() const { return "rank " + std::to_string(m_rank) + " (" + m_host + ")"; }

void World::abort(int code) {
  std::fflush(stdout);
  std::fflush(stderr);
  if (m_mpi && m_size > 1) MPI_Abort(MPI_COMM_WORLD, code);
  if (m_mpi) MPI_Finalize();
  std::exit(code);
}

void World::finalize() {
  if (m_mpi) MPI_Finalize();
  m_mpi = false;
}

std::unique_ptr<RankSource> World::make_source(IndexRange all, Schedule schedule) {
  if (schedule == Schedule::Static) return std::make_unique<InterleavedSource>(all, m_rank, m_size);
  if (m_rank == 0) return std::make_unique<ServingSource>(all, m_size);
  return std::make_unique<AskingSource>();
}

ReduceStats World::reduce_film(Film& film) {
  ReduceStats rs;
  if (m_size < 2) return rs;
  const auto tw = std::chrono::steady_clock::now();
  check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
  const auto t0 = std::chrono::steady_clock::now();
  rs.wait_seconds = std::chrono::duration<double>(t0 - tw).count();
  const int w = film.width(), h = film.height();
  const int rows = std::max(1, static_cast<int>(kReduceBandBytes / (sizeof(float4) * static_cast<size_t>(w))));
  const size_t band_px = static_cast<size_t>(rows) * w;
  // rank 0 receives the other ranks' sum (its own part counted as zeros) and adds it to its film
  std::vector<float4> mine(band_px), sum(m_rank == 0 ? band_px : 0);
  for (int y0 = 0; y0 < h; y0 += rows) {
    const int y1 = std::min(h, y0 + rows);
    const size_t n = static_cast<size_t>(y1 - y0) * w;
    if (m_rank == 0)
      std::fill(mine.begin(), mine.begin() + static_cast<ptrdiff_t>(n), make_float4(0, 0, 0, 0));
    else
      film.read_rows(y0, y1, mine.data());
    check(MPI_Reduce(mine.data(), m_rank == 0 ? sum.data() : nullptr, static_cast<int>(4 * n), MPI_FLOAT, MPI_SUM, 0,
                     MPI_COMM_WORLD),
          "MPI_Reduce (the film)");
    if (m_rank == 0) film.add_rows(y0, y1, sum.data());
    rs.bands += 1;
    rs.bytes += n * sizeof(float4);
  }
  uint64_t paths[2] = {film.paths(Estimator::Camera), film.paths(Estimator::Light)}, total[2] = {0, 0};
  if (m_rank == 0) paths[0] = paths[1] = 0;  // rank 0's own are in its film already
  check(MPI_Reduce(paths, total, 2, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD), "MPI_Reduce (the path counts)");
  if (m_rank == 0) {
    film.add_paths(Estimator::Camera, total[0]);
    film.add_paths(Estimator::Light, total[1]);
  }
  rs.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rs;
}

std::vector<RankShare> World::gather(const RankShare& s) {
  if (m_size < 2) return {s};
  ShareMessage m{};
  std::snprintf(m.host, sizeof m.host, "%s", s.host.c_str());
  m.devices = s.devices;
  m.samples = s.samples, m.batches = s.batches, m.records = s.records, m.light_bounces = s.light_bounces;
  m.seconds = s.seconds, m.device_seconds = s.device_seconds, m.copy_seconds = s.copy_seconds;
  m.contribute_seconds = s.contribute_seconds, m.wait_seconds = s.wait_seconds;
  m.added = s.film.added, m.empty = s.film.empty, m.zero = s.film.zero;
  m.rejected_coords = s.film.rejected_coords, m.rejected_nonfinite = s.film.rejected_nonfinite;
  std::vector<ShareMessage> all(m_rank == 0 ? static_cast<size_t>(m_size) : 0);
  check(MPI_Gather(&m, sizeof m, MPI_BYTE, all.data(), sizeof m, MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::vector<RankShare> out;
  for (const ShareMessage& a : all) {
    RankShare r;
    r.host = std::string(a.host, strnlen(a.host, sizeof a.host));
    r.devices = a.devices;
    r.samples = a.samples, r.batches = a.batches, r.records = a.records, r.light_bounces = a.light_bounces;
    r.seconds = a.seconds, r.device_seconds = a.device_seconds, r.copy_seconds = a.copy_seconds;
    r.contribute_seconds = a.contribute_seconds, r.wait_seconds = a.wait_seconds;
    r.film.added = a.added, r.film.empty = a.empty, r.film.zero = a.zero;
    r.film.rejected_coords = a.rejected_coords, r.film.rejected_nonfinite = a.rejected_nonfinite;
    out.push_back(r);
  }
  return out;
}

World::StartAgreement World::agree_to_start(bool failed) {
  if (m_size < 2) return {failed, failed};
  int v[2] = {failed ? 1 : 0, failed && m_rank == 0 ? 1 : 0}, r[2] = {0, 0};
  check(MPI_Allreduce(v, r, 2, MPI_INT, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
  return {r[0] != 0, r[1] != 0};
}

bool World::any(bool mine) {
  if (m_size < 2) return mine;
  int v = mine ? 1 : 0, r = 0;
  check(MPI_Allreduce(&v, &r, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
  return r != 0;
}

}  // namespace rf
