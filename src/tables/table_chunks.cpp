#include "ird/tables/table_chunks.hpp"

#include <algorithm>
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

// share_plans with each round's re-plans split across the ranks (item i on rank i mod size).
// Every rank holds the joined tables (broadcast from rank 0) and so takes the same decisions;
// a round's plans travel as JSON (doubles round-trip exactly), gathered on rank 0 and
// broadcast back, and every rank (rank 0 too) uses the parsed ones: the tables are the same
// for any rank count.
void share_across_ranks(const EnvironmentSet& envs, const Domain& domain, const ProxySamples& proxies,
                        std::vector<ProxyTable>& tables, const Execution& execution, const Ranks& ranks) {
  if (ranks.size() == 1) {
    share_plans(envs, proxies, tables, execution);
    return;
  }
  // Nothing to share where every plan is a global optimum (the grid): rank 0 says so with no
  // bytes, and no rank plans or sends anything more.
  const bool local = std::any_of(tables.begin(), tables.end(), has_local_optima);
  const std::string bytes = ranks.broadcast(ranks.root() && local ? tables_npz(proxies, tables) : std::string());
  if (bytes.empty()) return;
  if (!ranks.root())
    tables = parse_tables_npz(bytes, "proxy tables: the joined tables from rank 0", domain, envs).second;
  const int rank = ranks.rank(), size = ranks.size();
  Replan replan;
  replan.plans = [&](const Environment& env, const ProxySamples& ps, const ProxyTable& t,
                     const std::vector<Replan::Item>& items) {
    std::vector<Replan::Item> mine;
    for (std::size_t i = rank; i < items.size(); i += size) mine.push_back(items[i]);
    json out = json::array();
    for (const Plan& p : Replan::here(env, ps, t, mine, execution))
      out.push_back({{"trajectory", p.trajectory->to_json()},
                     {"features", to_json_array(p.features)},
                     {"status", plan_status_name(p.status)}});
    const std::vector<std::string> all = ranks.gather(out.dump());
    json by_rank = json::array();
    if (ranks.root())
      for (const std::string& a : all) by_rank.push_back(json::parse(a));
    by_rank = json::parse(ranks.broadcast(ranks.root() ? by_rank.dump() : std::string()));
    std::vector<Plan> plans;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string where = "proxy tables: a shared plan from rank " + std::to_string(i % size);
      const json& j = by_rank.at(i % size).at(i / size);
      plans.push_back(Plan{env.parse_trajectory(j.at("trajectory"), where),
                           require_vector(j.at("features"), where + ": features", domain.num_features()),
                           parse_plan_status(j.at("status").get<std::string>(), where + ": status"),
                           {}});
    }
    return plans;
  };
  share_plans(envs, proxies, tables, execution, replan);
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
  std::vector<ProxyTable> tables;
  if (ranks.root()) {
    for (int c = 0; c < n_chunks; ++c) IRD_CHECK(have[c], "proxy tables: a chunk was never gathered");
    tables = join_tables(std::move(parts));
  }
  // As build_tables does, over the whole tables (a chunk's own sharing would depend on the
  // chunking), with the re-plans split across the ranks.
  share_across_ranks(envs, domain, proxies, tables, execution, ranks);
  if (!ranks.root()) return {};
  return tables;
}

}  // namespace ird
