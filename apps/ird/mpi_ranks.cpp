#include "mpi_ranks.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>

#include "ird/core/common.hpp"

#if IRD_HAVE_MPI
#include <mpi.h>
#endif

namespace ird::cli {

namespace {

// The processes mpirun (or srun) says it started; 0 when not launched by one.
int launched_processes() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(name)) return std::max(1, std::atoi(v));
  return std::getenv("PMIX_RANK") ? 1 : 0;
}

#if IRD_HAVE_MPI
// MPI_COMM_WORLD. Only the main thread calls MPI (the planners' threads never do).
class MpiRanks final : public Ranks {
 public:
  MpiRanks() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::string> gather(std::string mine) const override {
    // Sizes first, then the bytes; counts are int in MPI, so a rank sends at most 2 GB.
    if (mine.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw SystemError("MPI: a rank's results exceed 2 GB; use smaller chunks");
    const int length = static_cast<int>(mine.size());
    std::vector<int> lengths(rank_ == 0 ? size_ : 0), offsets(rank_ == 0 ? size_ : 0);
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string all;
    if (rank_ == 0) {
      long total = 0;
      for (int r = 0; r < size_; ++r) {
        offsets[r] = static_cast<int>(total);
        total += lengths[r];
      }
      if (total > std::numeric_limits<int>::max())
        throw SystemError("MPI: the ranks' results exceed 2 GB; use smaller chunks");
      all.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
    std::vector<std::string> out;
    for (int r = 0; rank_ == 0 && r < size_; ++r) out.push_back(all.substr(offsets[r], lengths[r]));
    return out;
  }
  std::string broadcast(std::string mine) const override {
    if (rank_ == 0 && mine.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw SystemError("MPI: rank 0's results exceed 2 GB; use fewer proxies per run");
    int length = static_cast<int>(mine.size());
    MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD);
    mine.resize(static_cast<std::size_t>(length));
    MPI_Bcast(mine.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD);
    return mine;
  }
  void barrier() const override { MPI_Barrier(MPI_COMM_WORLD); }

 private:
  int rank_ = 0, size_ = 1;
};
#endif

std::unique_ptr<Ranks> started;

}  // namespace

void start_ranks([[maybe_unused]] int* argc, [[maybe_unused]] char*** argv) {
  const int launched = launched_processes();
  if (launched == 0) return;
#if IRD_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  started = std::make_unique<MpiRanks>();
  // Another library's stub MPI (sequential MUMPS exports one) would make every process rank 0
  // of 1, and each would write every output: refuse rather than race.
  if (launched > 1 && started->size() != launched) {
    const int size = started->size();
    started.reset();
    MPI_Finalize();
    throw SystemError("MPI: mpirun started " + std::to_string(launched) + " processes but MPI_Comm_size says " +
                      std::to_string(size) + ": another library's MPI stubs shadow libmpi (link libmpi first)");
  }
#else
  if (launched > 1)
    throw InputError("launched by mpirun with " + std::to_string(launched) +
                     " processes, but this ird was built without MPI (each process would write the same "
                     "outputs): rebuild with -DIRD_WITH_MPI=ON (Debian: libopenmpi-dev), or run one process");
#endif
}

const Ranks& ranks() { return started ? *started : single_process(); }

void stop_ranks([[maybe_unused]] bool failed, [[maybe_unused]] int code) {
#if IRD_HAVE_MPI
  if (!started) return;
  if (failed && started->size() > 1) MPI_Abort(MPI_COMM_WORLD, code);
  started.reset();
  MPI_Finalize();
#endif
}

}  // namespace ird::cli
