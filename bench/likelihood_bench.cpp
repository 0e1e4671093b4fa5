// Item 3: one log-likelihood evaluation (LogLikelihood::operator() with a Workspace) over the
// 5 tables of item 2 after deduplication, independent design (one observation per table).
// θ cycles over kBoxPoints points of the proxy box. Target: ≤ 2 µs.
#include <benchmark/benchmark.h>

#include "support.hpp"

namespace ird::bench {
namespace {

void BM_LogLikelihood(benchmark::State& state) {
  const LogLikelihood& ll = loglik();
  auto ws = ll.workspace();
  const auto& thetas = box_points();
  std::size_t i = 0;
  for (auto _ : state) {
    double v = ll(thetas[i++ % thetas.size()], ws);
    benchmark::DoNotOptimize(v);
  }
  long distinct = 0;
  for (const auto& t : tables()) distinct += t.num_distinct();
  state.SetItemsProcessed(state.iterations());
  state.counters["num_atoms"] = ll.num_atoms();
  state.counters["distinct_trajectories"] = static_cast<double>(distinct);
}
BENCHMARK(BM_LogLikelihood)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace ird::bench
