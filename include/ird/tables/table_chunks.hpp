// Proxy tables built in chunks of consecutive proxies: split across the ranks of an MPI run,
// and kept on disk as they finish, so a killed build resumes where it stopped. The tables are
// exactly build_tables' for any chunk size and any number of ranks (join_tables).
#pragma once

#include <string>
#include <vector>

#include "ird/core/ranks.hpp"
#include "ird/tables/proxy_table.hpp"

namespace ird {

struct ChunkedBuild {
  /// Folder of finished chunks (chunk-<first>-<count>.npz, binary tables files of those proxies);
  /// empty: keep none.
  std::string folder;
  int chunk_proxies = 1000;  ///< proxies per chunk
};

/// Plans chunk c on rank c mod size (reusing a finished chunk found in the folder whose world
/// and proxies are these), then gathers every chunk on rank 0 and joins them there. Returns the
/// tables on rank 0 and an empty vector on the other ranks. A chunk file that does not read as
/// a chunk of these tables (another world, seed or size; a damaged file) is planned again.
std::vector<ProxyTable> build_tables_in_chunks(const EnvironmentSet& envs, const Domain& domain,
                                               const ProxySamples& proxies, const Execution& execution,
                                               const Ranks& ranks, const ChunkedBuild& chunks);

/// Joins tables built over consecutive runs of the same proxies (parts[i] over the run after
/// parts[i - 1]'s, each part one table per environment) into the tables of all of them: exactly
/// what build_tables gives for the whole run at once. (In proxy_table.cpp, beside the builder
/// that build_tables appends its runs with.)
std::vector<ProxyTable> join_tables(std::vector<std::vector<ProxyTable>> parts);

/// The proxies [first, first + count) of `proxies`, with its seed.
ProxySamples proxy_range(const ProxySamples& proxies, int first, int count);

}  // namespace ird
