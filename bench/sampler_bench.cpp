// Item 4: 4 chains × 20,000 Metropolis steps (warm-up 0, 10,000 kept draws × thin 2) over the
// likelihood of item 3 with the uniform prior, on 1 and 2 threads (the argument).
// Target: ≤ 0.5 s.
// BM_SamplerDiagnostics: the split-R̂ and ESS that sample_posterior computes afterwards, per
// dimension, on the calling thread only (not parallel), over the same 4 × 10,000 draws.
#include <benchmark/benchmark.h>

#include "ird/inference/diagnostics.hpp"
#include "support.hpp"

namespace ird::bench {
namespace {

// The measured run: 4 chains × 20,000 steps (no warm-up, 10,000 draws × thin 2), seed 7.
SamplerOptions measured_options() {
  SamplerOptions o;
  o.chains = 4;
  o.warmup = 0;
  o.samples = 10000;
  o.thin = 2;
  o.seed = 7;
  return o;
}

void BM_SamplePosterior(benchmark::State& state) {
  const LogLikelihood& ll = loglik();
  const Prior prior = Prior::uniform(train5().domain->proxy_space());
  SamplerOptions o = measured_options();
  const Execution execution{static_cast<int>(state.range(0)), false};
  double acceptance = 0;
  for (auto _ : state) {
    SamplerResult r = sample_posterior(ll, prior, o, execution);
    acceptance = r.summary.mean_acceptance();
    benchmark::DoNotOptimize(r);
  }
  const long steps = static_cast<long>(o.chains) * (o.warmup + static_cast<long>(o.samples) * o.thin);
  state.SetItemsProcessed(state.iterations() * steps);  // Metropolis steps per second
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["acceptance"] = acceptance;
}
BENCHMARK(BM_SamplePosterior)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// Issue 14, item 2: the Metropolis steps alone. One chain of 20,000 steps keeping only 200 draws
// (thin 100), so the diagnostics afterwards cost microseconds; time per step = time / 20,000.
// Compared in docs/benchmarks.md with the FLOP bound of a step (N·k FMAs + N exps, N atoms).
void BM_MetropolisSteps(benchmark::State& state) {
  const LogLikelihood& ll = loglik();
  const Prior prior = Prior::uniform(train5().domain->proxy_space());
  SamplerOptions o;
  o.chains = 1;
  o.warmup = 0;
  o.samples = 200;
  o.thin = 100;
  o.seed = 7;
  const Execution one{1, false};
  for (auto _ : state) {
    SamplerResult r = sample_posterior(ll, prior, o, one);
    benchmark::DoNotOptimize(r);
  }
  const long steps = static_cast<long>(o.samples) * o.thin;
  state.SetItemsProcessed(state.iterations() * steps);
  state.counters["ns_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["num_atoms"] = ll.num_atoms();
  state.SetLabel(LogLikelihood::kernel_name());
}
BENCHMARK(BM_MetropolisSteps)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// Chains advanced together: 4 chains × 5,000 steps on one thread (200 draws kept, thin 100), the
// chains advanced in groups of 1 (one chain at a time: the per-chain path), 2 or 4 (the
// argument). The draws are identical for every group (tests/inference/metropolis_test.cpp);
// time per step = time / 20,000.
void BM_MetropolisStepsGrouped(benchmark::State& state) {
  const LogLikelihood& ll = loglik();
  const Prior prior = Prior::uniform(train5().domain->proxy_space());
  SamplerOptions o;
  o.chains = 4;
  o.warmup = 0;
  o.samples = 50;
  o.thin = 100;
  o.seed = 7;
  const Execution one{1, false};
  const int group = static_cast<int>(state.range(0));
  long evaluations = 0;
  for (auto _ : state) {
    SamplerResult r = detail::sample_posterior_grouped(ll, prior, o, one, group);
    evaluations = r.summary.evaluations;
    benchmark::DoNotOptimize(r);
  }
  const long steps = static_cast<long>(o.chains) * o.samples * o.thin;
  // The fraction of steps whose proposal lay in the box (the others evaluate no likelihood).
  state.counters["evaluated"] = static_cast<double>(evaluations) / static_cast<double>(steps);
  state.SetItemsProcessed(state.iterations() * steps);
  state.counters["ns_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(LogLikelihood::kernel_name());
}
BENCHMARK(BM_MetropolisStepsGrouped)
    ->ArgName("group")
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_SamplerDiagnostics(benchmark::State& state) {
  const Prior prior = Prior::uniform(train5().domain->proxy_space());
  const SamplerOptions o = measured_options();
  const SamplerResult r = sample_posterior(loglik(), prior, o);
  const FeatureMatrix& draws = r.posterior.draws;
  const int k = static_cast<int>(draws.cols());
  for (auto _ : state) {
    for (int d = 0; d < k; ++d) {
      std::vector<std::vector<double>> per_chain(o.chains);
      for (int c = 0; c < o.chains; ++c)
        for (int i = 0; i < o.samples; ++i)
          per_chain[c].push_back(draws(static_cast<Eigen::Index>(c) * o.samples + i, d));
      double rhat = split_rhat(per_chain), ess = effective_sample_size(per_chain);
      benchmark::DoNotOptimize(rhat);
      benchmark::DoNotOptimize(ess);
    }
  }
  state.counters["min_ess"] = r.summary.ess.minCoeff();
}
BENCHMARK(BM_SamplerDiagnostics)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace ird::bench
