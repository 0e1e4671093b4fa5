// Item 2: proxy tables of the 5 training environments (examples/grid/train5.json) over 10^4
// proxies, progress off, on 1 and 2 threads (the argument). Target: ≤ 100 ms wall on 2 threads
// (issue 14, item 3; it was ≤ 0.5 s before).
#include <benchmark/benchmark.h>

#include "support.hpp"

namespace ird::bench {
namespace {

void BM_BuildTables(benchmark::State& state) {
  const World& w = train5();
  const ProxySamples& p = proxies();
  const Execution options{static_cast<int>(state.range(0)), false};
  long distinct = 0;
  for (auto _ : state) {
    std::vector<ProxyTable> t = build_tables(w.environments, p, options);
    distinct = 0;
    for (const auto& table : t) distinct += table.num_distinct();
    benchmark::DoNotOptimize(t);
  }
  const long plans = static_cast<long>(w.environments.size()) * p.size();
  state.SetItemsProcessed(state.iterations() * plans);  // planner calls per second
  state.counters["plans"] = static_cast<double>(plans);
  state.counters["distinct_trajectories"] = static_cast<double>(distinct);
}
BENCHMARK(BM_BuildTables)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace ird::bench
