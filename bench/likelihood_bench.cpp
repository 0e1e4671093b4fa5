// Item 3: one log-likelihood evaluation (LogLikelihood::operator() with a Workspace) over the
// 5 tables of item 2 after deduplication, independent design (one observation per table).
// θ cycles over kBoxPoints points of the proxy box. Target: ≤ 2 µs.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>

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

// Chains advanced together: the likelihood at 4 points (4 chains' proposals) per iteration, by
// 4 evaluations one after the other (path 0, the dispatched kernel as the sampler used it before)
// or one grouped pass over the atoms (path 1: the AVX2 grouped kernel here; path 2: the portable
// grouped kernel, lse_scalar at each point). Time per point = time / 4 (items_per_second counts
// points). The values are bit for bit the same in all three (tests/inference/likelihood_kernel_test.cpp).
// The points (second argument): 0, kBoxPoints points spread over the proxy box; 1, the sampler's
// own proposals, as the sampler meets them: 4 chains' successive proposals (a posterior run of
// BM_MetropolisStepsGrouped's settings, every step's 4 proposals in turn).
const std::vector<Vector>& proposal_points() {
  static const std::vector<Vector> points = [] {
    const Prior prior = Prior::uniform(train5().domain->proxy_space());
    SamplerOptions o;
    o.chains = 4;
    o.warmup = 0;
    o.samples = 256;
    o.thin = 1;
    o.seed = 7;
    const SamplerResult r = sample_posterior(loglik(), prior, o, {1, false});
    // The kept states, step by step across the chains (step i of chain c at 4i + c); a step's
    // proposal is near its state, so these stand for the proposals without the sampler's code.
    std::vector<Vector> v;
    for (int i = 0; i < o.samples; ++i)
      for (int c = 0; c < o.chains; ++c) v.push_back(r.posterior.draws.row(c * o.samples + i).transpose());
    return v;
  }();
  return points;
}

void BM_LogLikelihoodGroup(benchmark::State& state) {
  const int path = static_cast<int>(state.range(0));
  const LogLikelihood& ll = loglik();
  auto ws = ll.workspace();
  const auto& thetas = state.range(1) == 0 ? box_points() : proposal_points();
  std::size_t i = 0;
  double values[LogLikelihood::kGroup];
  for (auto _ : state) {
    const Vector* points[LogLikelihood::kGroup];
    for (const Vector*& p : points) p = &thetas[i++ % thetas.size()];
    if (path == 0) {
      for (int c = 0; c < LogLikelihood::kGroup; ++c) values[c] = ll(*points[c], ws);
    } else if (path == 1) {
      ll.evaluate_group(points, LogLikelihood::kGroup, values, ws);
    } else {
      ll.evaluate_group_scalar(points, LogLikelihood::kGroup, values, ws);
    }
    benchmark::DoNotOptimize(values);
  }
  std::string label = path == 0   ? std::string("4 x one point, ") + LogLikelihood::kernel_name()
                      : path == 1 ? std::string("grouped, ") + LogLikelihood::kernel_name()
                                  : std::string("grouped, scalar");
  state.SetLabel(label + (state.range(1) == 0 ? ", box points" : ", posterior states"));
  state.SetItemsProcessed(state.iterations() * LogLikelihood::kGroup);
  state.counters["ns_per_point"] =
      benchmark::Counter(static_cast<double>(LogLikelihood::kGroup),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LogLikelihoodGroup)
    ->ArgNames({"path", "points"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kNanosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// What a vector log could at most save: the kernel's per-table logs of one evaluation (one glibc
// log per table, 5 here), on sums like the kernel's (between 1 and the table's atom count).
void BM_TableLogs(benchmark::State& state) {
  const int tables = static_cast<int>(train5().environments.size());
  std::vector<double> sums;
  Rng rng(5);
  std::uniform_real_distribution<double> u(1.0, 20.0);
  for (int i = 0; i < 1024; ++i) sums.push_back(u(rng));
  std::size_t i = 0;
  for (auto _ : state) {
    double total = 0;
    for (int t = 0; t < tables; ++t) total += std::log(sums[i++ & 1023]);
    benchmark::DoNotOptimize(total);
  }
  state.counters["logs"] = tables;
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TableLogs)->Unit(benchmark::kNanosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace ird::bench
