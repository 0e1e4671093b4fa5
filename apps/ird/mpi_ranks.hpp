// The ranks of an `ird` run: MPI's world when launched under mpirun (and built with MPI), else
// one process. Commands that split their work (`tables`, `study`) take ranks(); only rank 0
// writes outputs.
#pragma once

#include "ird/core/ranks.hpp"

namespace ird::cli {

/// Starts MPI when the environment shows an mpirun launch (Open MPI's OMPI_COMM_WORLD_SIZE, or
/// PMI_SIZE / PMIX_RANK); otherwise nothing. Throws InputError when mpirun started several
/// processes but this `ird` was built without MPI (each would write the same outputs).
void start_ranks(int* argc, char*** argv);
/// This run's ranks (single_process() before start_ranks or without mpirun).
const Ranks& ranks();
/// Ends MPI (a no-op without it). `failed`: a rank of several failed, so stop all of them
/// (MPI_Abort with `code`) rather than leave the others waiting for it.
void stop_ranks(bool failed = false, int code = 0);

}  // namespace ird::cli
