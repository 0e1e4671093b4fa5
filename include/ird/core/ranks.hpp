// The processes of one run, for work that outgrows one machine. The library sees only this
// interface: rank 0 of 1 by default; the `ird` program passes an MPI implementation when it is
// launched under mpirun (apps/ird/mpi_ranks.cpp), so the library itself never links MPI.
#pragma once

#include <string>
#include <vector>

namespace ird {

class Ranks {
 public:
  virtual ~Ranks() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }
  bool root() const { return rank() == 0; }
  /// Rank 0 receives every rank's bytes, in rank order; the other ranks get an empty vector.
  virtual std::vector<std::string> gather(std::string mine) const { return {std::move(mine)}; }
  /// Every rank receives rank 0's bytes (`mine` on rank 0; ignored elsewhere).
  virtual std::string broadcast(std::string mine) const { return mine; }
  /// Returns once every rank has called it.
  virtual void barrier() const {}
};

/// The single process: rank 0 of 1.
inline const Ranks& single_process() {
  static const Ranks ranks;
  return ranks;
}

}  // namespace ird
