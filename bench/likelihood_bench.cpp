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

// Issue 14, item 2: the same evaluation by each implementation, side by side: the kernel this
// CPU dispatches to (AVX2 here), the portable scalar kernel (the same bits), and the plain loop
// over std::exp and Eigen's product that the kernels replaced (evaluate_reference).
enum class Path { kDispatched, kScalar, kReference };
void BM_LogLikelihoodPath(benchmark::State& state) {
  const auto path = static_cast<Path>(state.range(0));
  const LogLikelihood& ll = loglik();
  auto ws = ll.workspace();
  const auto& thetas = box_points();
  std::size_t i = 0;
  for (auto _ : state) {
    const Vector& theta = thetas[i++ % thetas.size()];
    double v = path == Path::kDispatched ? ll(theta, ws)
               : path == Path::kScalar   ? ll.evaluate_scalar(theta, ws)
                                         : ll.evaluate_reference(theta, ws);
    benchmark::DoNotOptimize(v);
  }
  state.SetLabel(path == Path::kDispatched ? LogLikelihood::kernel_name()
                 : path == Path::kScalar   ? "scalar"
                                           : "reference (std::exp)");
  state.SetItemsProcessed(state.iterations());
  state.counters["num_atoms"] = ll.num_atoms();
}
BENCHMARK(BM_LogLikelihoodPath)
    ->ArgName("path")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kNanosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace ird::bench
