// world.h: the processes of one render started by an MPI launcher (mpirun, srun). Each rank
// renders its share of the sample indices on its own devices into its own film; the films are
// then added into rank 0's band by band, and rank 0 writes the image and the summary
// (docs/distributed.md). Without a launcher, or in a build without MPI, the world is this
// process alone and nothing here talks to anyone.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "film/film.h"
#include "render/index_source.h"

namespace rf {

// How the ranks share the indices: Dynamic, rank 0 hands out the next piece to whoever asks
// (the default: fast and slow nodes and devices finish together); Static, rank r takes the
// pieces r, r + K, r + 2K, ... of static_chunk(total, K) indices without any message.
enum class Schedule { Dynamic, Static };
// The static schedule's piece: about 16 per rank, a power of two from 2^12 to 2^18.
uint64_t static_chunk(uint64_t total, int ranks);
// The most film the reduction moves in one collective (and holds twice at rank 0).
constexpr size_t kReduceBandBytes = size_t{64} << 20;

// A source of indices shared by the ranks; finish() once this rank's render is done (rank 0:
// waits until every rank is, serving their requests meanwhile).
class RankSource : public IndexSource {
 public:
  virtual void finish() = 0;
  // Indices handed out to all ranks so far (rank 0 of a dynamic schedule; else 0).
  virtual uint64_t handed_out() const { return 0; }
};

// One rank's part of the render, for rank 0's summary.
struct RankShare {
  std::string host;
  int devices = 0;
  uint64_t samples = 0, batches = 0, records = 0, light_bounces = 0;
  double seconds = 0, device_seconds = 0, copy_seconds = 0, contribute_seconds = 0, wait_seconds = 0;
  ContributeStats film;  // what its film did with the records
};

struct ReduceStats {
  int bands = 0;
  double wait_seconds = 0;  // for the slowest rank to finish its share
  double seconds = 0;       // the reduction itself
  uint64_t bytes = 0;       // film bytes each rank sent
};

class World {
 public:
  // Starts MPI if this process was started by an MPI launcher (its environment says so);
  // otherwise a world of one. Call once, first thing in main.
  static World& init(int* argc, char*** argv);
  static World& get();

  int rank() const { return m_rank; }
  int size() const { return m_size; }
  bool distributed() const { return m_size > 1; }
  // Started by an MPI launcher (and MPI initialized), even as a world of one.
  bool launched() const { return m_mpi; }
  const std::string& host() const { return m_host; }
  // "rank 2 (node7)" for messages.
  std::string who() const;

  // Stops every rank (MPI_Abort) after this rank printed why; a world of one just exits.
  [[noreturn]] void abort(int code);
  void finalize();

  // The source of indices [all.begin, all.end) for this rank.
  std::unique_ptr<RankSource> make_source(IndexRange all, Schedule schedule);
  // Adds every rank's film into rank 0's (other ranks' films are left as they were), by
  // bands of rows of at most kReduceBandBytes, with their path counts. Collective.
  ReduceStats reduce_film(Film& film);
  // Every rank's share, at rank 0 (empty elsewhere). Collective.
  std::vector<RankShare> gather(const RankShare& mine);
  // Whether any rank says yes (a stopped render). Collective.
  bool any(bool mine);
  // Where a render starts, every rank says whether it failed before (its error in hand): a
  // failure anywhere stops them all there without MPI_Abort, and, where rank 0 failed, rank 0
  // alone says why (the ranks read the same files and options: one line, not one per rank).
  // Collective: the ranks that failed call it from their error, the others before the render.
  struct StartAgreement {
    bool any_failed = false, root_failed = false;
  };
  StartAgreement agree_to_start(bool failed);

 private:
  World() = default;
  int m_rank = 0, m_size = 1;
  bool m_mpi = false;
  std::string m_host;
};

// Whether this build can run under MPI.
bool mpi_available();

}  // namespace rf
