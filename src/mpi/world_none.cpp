// world.h without MPI: a world of this process alone (a build without an MPI library).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "mpi/world.h"

namespace rf {
namespace {
World* g_world = nullptr;

class OwnSource final : public RankSource {
 public:
  explicit OwnSource(IndexRange all) : m_queue(all.begin, all.end) {}
  bool next(uint32_t want, IndexRange* r) override { return m_queue.next(want, r); }
  void close() override { m_queue.close(); }
  void finish() override {}

 private:
  RangeQueue m_queue;
};
}  // namespace

bool mpi_available() { return false; }

World& World::init(int*, char***) {
  static World w;
  g_world = &w;
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  w.m_host = host;
  if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_RANK"))
    std::fprintf(stderr,
                 "rayfilm: warning: started by an MPI launcher, but this rayfilm was built without MPI: "
                 "each process renders the whole image alone\n");
  return w;
}

World& World::get() {
  if (!g_world) throw std::logic_error("World::get before World::init");
  return *g_world;
}

std::string World::who() const { return "rank 0 (" + m_host + ")"; }
void World::abort(int code) { std::exit(code); }
void World::finalize() {}
std::unique_ptr<RankSource> World::make_source(IndexRange all, Schedule) { return std::make_unique<OwnSource>(all); }
ReduceStats World::reduce_film(Film&) { return {}; }
std::vector<RankShare> World::gather(const RankShare& s) { return {s}; }
bool World::any(bool mine) { return mine; }
World::StartAgreement World::agree_to_start(bool failed) { return {failed, failed}; }

}  // namespace rf
