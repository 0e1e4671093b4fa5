// Issue 14, item 1: loading and validating proxy tables, binary (.npz) against JSON, at
// M = 10^3, 10^4, 10^5 proxies × the 5 environments of examples/grid/train5.json (the argument
// is M). Each iteration reads the file from disk (page cache) and checks it as `ird infer -t`
// does: header, shapes, finite values, proxies in the box, every stored feature against the
// environment's own, indices and counts. Target: binary at M = 10^5 ≤ 20 ms.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "ird/io/text_file.hpp"
#include "support.hpp"

namespace ird::bench {
namespace {

// The tables of train5 at M proxies (seed 3), written once per format to a scratch folder.
const std::string& tables_file(int m, bool binary) {
  static std::map<std::pair<int, bool>, std::string> files;
  auto it = files.find({m, binary});
  if (it != files.end()) return it->second;
  const World& w = train5();
  const ProxySamples p = sample_proxies(w.domain->proxy_space(), m, 3);
  const std::vector<ProxyTable> t = build_tables(w.environments, p, {0, false});
  const auto dir = std::filesystem::temp_directory_path() / ("ird-bench-tables-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (bool b : {false, true}) {
    const std::string path = (dir / ("tables-" + std::to_string(m) + (b ? ".npz" : ".json"))).string();
    write_tables_file(path, p, t);
    files[{m, b}] = path;
  }
  return files.at({m, binary});
}

void load(benchmark::State& state, bool binary) {
  const int m = static_cast<int>(state.range(0));
  const std::string& path = tables_file(m, binary);
  const World& w = train5();
  long distinct = 0;
  for (auto _ : state) {
    auto [p, t] = read_tables_file(path, *w.domain, w.environments);
    distinct = 0;
    for (const auto& table : t) distinct += table.num_distinct();
    benchmark::DoNotOptimize(p);
  }
  state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  state.counters["distinct_trajectories"] = static_cast<double>(distinct);
}

void BM_LoadTablesNpz(benchmark::State& state) { load(state, true); }
void BM_LoadTablesJson(benchmark::State& state) { load(state, false); }
BENCHMARK(BM_LoadTablesNpz)
    ->ArgName("M")
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_LoadTablesJson)
    ->ArgName("M")
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// Writing the binary tables (the cache's write after a build), to memory.
void BM_WriteTablesNpz(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const World& w = train5();
  auto [p, t] = read_tables_file(tables_file(m, true), *w.domain, w.environments);
  for (auto _ : state) benchmark::DoNotOptimize(tables_npz(p, t));
}
BENCHMARK(BM_WriteTablesNpz)
    ->ArgName("M")
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace ird::bench
