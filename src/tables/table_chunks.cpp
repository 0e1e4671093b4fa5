#include "ird/tables/table_chunks.hpp"

#include <filesystem>
#include <iostream>
#include <optional>

#include "ird/io/npz.hpp"

namespace fs = std::filesystem;

namespace ird {

ProxySamples proxy_range(const ProxySamples& proxies, int first, int count) {
  IRD_CHECK(first >= 0 && count >= 1 && first + count <= proxies.size(), "proxy_range: outside the proxies");
  ProxySamples part;
  part.seed = proxies.seed;
  part.weights = proxies.weights.middleRows(first, count);
  return part;
}

namespace {

std::string chunk_path(const std::string& folder, int first, int count) {
  return (fs::path(folder) / ("chunk-" + std::to_string(first) + "-" + std::to_string(count) + ".npz")).string();
}

// A finished chunk from an earlier run, if the file is one of exactly these tables: the same
// environments (parse_tables checks names and fingerprints) and the same proxies, bit for bit.
std::optional<std::vector<ProxyTable>> finished_chunk(const std::string& path, const Domain& domain,
                                                      const EnvironmentSet& envs, const ProxySamples& part) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  try {
    auto [proxies, tables] = read_tables_file(path, domain, envs);
    if (proxies.seed == part.seed && proxies.weights == part.weights) return std::move(tables);
    std::cerr << "proxy tables: " << path << " holds other proxies; planning that chunk again\n";
  } catch (const InputError& e) {
    std::cerr << "proxy tables: " << path << " is not a chunk of these tables (" << e.what()
              << "); planning that chunk again\n";
  }
  return std::nullopt;
}

}  // namespace

std::vector<ProxyTable> build_tables_in_chunks(const EnvironmentSet& envs, const Domain& domain,
                                               const ProxySamples& proxies, const Execution& execution,
                                               const Ranks& ranks, const ChunkedBuild& chunks) {
  if (chunks.chunk_proxies < 1)
    throw InputError("proxy tables: chunk size: expected at least 1 proxy, got " +
                     std::to_string(chunks.chunk_proxies));
  const int m = proxies.size(), size = chunks.chunk_proxies, n_chunks = (m + size - 1) / size;
  if (!chunks.folder.empty()) {
    std::error_code ec;
    fs::create_directories(chunks.folder, ec);
    if (ec) throw InputError("proxy tables: chunk folder " + chunks.folder + ": " + ec.message());
  }
  // This rank's chunks, in order. Rank 0 keeps its own; the others send theirs as one .npz
  // archive whose members are binary tables files of their proxies ("7.npz" for chunk 7):
  // the bytes a chunk file holds, parsed on rank 0 with the file's checks.
  std::vector<std::vector<ProxyTable>> parts(n_chunks);
  std::vector<char> have(n_chunks, 0);
  NpzWriter sent;
  int n_sent = 0;
  int reused = 0;
  for (int c = ranks.rank(); c < n_chunks; c += ranks.size()) {
    const int first = c * size, count = std::min(size, m - first);
    const ProxySamples part = proxy_range(proxies, first, count);
    const std::string path = chunks.folder.empty() ? std::string() : chunk_path(chunks.folder, first, count);
    std::optional<std::vector<ProxyTable>> tables;
    if (!path.empty()) tables = finished_chunk(path, domain, envs, part);
    const bool planned = !tables;
    reused += !planned;
    if (planned) tables = plan_tables(envs, part, execution);              // shared below, once joined
    if (!path.empty() && planned) write_tables_file(path, part, *tables);  // atomic: whole chunks only
    if (ranks.root()) {
      parts[c] = std::move(*tables);
      have[c] = 1;
    } else {
      sent.add_raw(std::to_string(c) + ".npz", tables_npz(part, *tables));
      ++n_sent;
    }
  }
  if (reused > 0)
    std::cerr << "proxy tables: " << reused << " finished chunks reused from " << chunks.folder
              << (ranks.size() > 1 ? " by rank " + std::to_string(ranks.rank()) : std::string()) << "\n";
  std::vector<std::string> gathered =
      ranks.gather(n_sent > 0 ? sent.finish() : std::string());  // libzip writes no empty archive
  if (!ranks.root()) return {};

  // Rank 0: the other ranks' chunks, then all of them joined in chunk order.
  for (std::size_t r = 1; r < gathered.size(); ++r) {
    if (gathered[r].empty()) continue;  // a rank with no chunk (fewer chunks than ranks)
    const std::string where = "proxy tables: chunks from rank " + std::to_string(r);
    const NpzReader archive(gathered[r], where);
    for (const std::string& name : archive.names()) {
      const int c = std::stoi(name);
      IRD_CHECK(c >= 0 && c < n_chunks && !have[c], "proxy tables: a chunk gathered twice");
      const std::string bytes = archive.raw(name, gathered[r].size());
      parts[c] = parse_tables_npz(bytes, where + ", chunk " + name, domain, envs).second;
      have[c] = 1;
    }
  }
  for (int c = 0; c < n_chunks; ++c) IRD_CHECK(have[c], "proxy tables: a chunk was never gathered");
  std::vector<ProxyTable> tables = join_tables(std::move(parts));
  // As build_tables does, over the whole tables (a chunk's own sharing would depend on the chunking).
  share_plans(envs, proxies, tables, execution);
  return tables;
}

}  // namespace ird
