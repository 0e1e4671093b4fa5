// Item 5: `ird demo` end to end, i.e. run_experiment on examples/grid/demo.json (shared
// tables and test environments; per simulated designer: its proxies, two posteriors and the
// regret of five policies), all cores, progress off; file writing and plots excluded. One iteration per repetition.
// Target: ≤ 5 s.
#include <benchmark/benchmark.h>

#include "support.hpp"

namespace ird::bench {
namespace {

void BM_Demo(benchmark::State& state) {
  const ExperimentFile& f = demo();
  ExperimentConfig c = f.config;
  for (auto _ : state) {
    ExperimentResult r = run_experiment(f.training, c, {0, false});
    benchmark::DoNotOptimize(r);
  }
  state.counters["designers"] = c.designers;
  state.counters["proxies"] = c.proxies;
  state.counters["test_envs"] = c.test_count;
}
BENCHMARK(BM_Demo)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(3);

}  // namespace
}  // namespace ird::bench
