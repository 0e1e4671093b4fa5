// Item 6: ird::log_sum_exp (a scalar loop over std::exp) against an Eigen expression
// m + log(sum(exp(x − m))) with m = max(x), so a hand-written loop stays only if it wins.
//   BM_LogSumExp_{Ours,Eigen}/n          one range of n scores (random, spread like β θ·φ)
//   BM_LogSumExp_Tables_{Ours,Eigen}     the likelihood's real workload: one log-sum-exp per
//                                        table over its deduplicated atoms' scores (item 3)
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <map>

#include "support.hpp"

namespace ird::bench {
namespace {

/// The Eigen alternative, with the same contract as ird::log_sum_exp.
double eigen_log_sum_exp(const double* x, int n) {
  if (n <= 0) return -std::numeric_limits<double>::infinity();
  const Eigen::Map<const Eigen::ArrayXd> a(x, n);
  const double m = a.maxCoeff();
  if (!std::isfinite(m)) return m;
  return m + std::log((a - m).exp().sum());
}

std::vector<double> random_scores(int n) {
  Rng rng(static_cast<std::uint64_t>(n));
  std::normal_distribution<double> normal(-20.0, 8.0);
  std::vector<double> x(static_cast<std::size_t>(n));
  for (double& v : x) v = normal(rng);
  return x;
}

template <double (*Lse)(const double*, int)>
void BM_LogSumExp(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<double> x = random_scores(n);
  const double expected = ird::log_sum_exp(x.data(), n), got = Lse(x.data(), n);
  if (std::abs(got - expected) > 1e-9 * std::max(1.0, std::abs(expected)))
    state.SkipWithError("log-sum-exp variants disagree");
  for (auto _ : state) {
    double v = Lse(x.data(), n);
    benchmark::DoNotOptimize(v);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_LogSumExp<ird::log_sum_exp>)
    ->Name("BM_LogSumExp_Ours")
    ->RangeMultiplier(4)
    ->Range(16, 4096)
    ->Unit(benchmark::kNanosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_LogSumExp<eigen_log_sum_exp>)
    ->Name("BM_LogSumExp_Eigen")
    ->RangeMultiplier(4)
    ->Range(16, 4096)
    ->Unit(benchmark::kNanosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

/// Scores of the likelihood's atoms at kBoxPoints points: per table, the distinct feature rows
/// (merged as LogLikelihood merges them) scored β θ·φ + log(count/M).
struct TableScores {
  std::vector<int> offsets{0};
  std::vector<std::vector<double>> scores;  // one vector of all atoms' scores per point
};

const TableScores& table_scores() {
  static const TableScores s = [] {
    TableScores out;
    const double beta = demo().config.beta;
    std::vector<std::vector<double>> atoms;
    std::vector<double> logw;
    for (const auto& t : tables()) {
      std::map<std::vector<double>, long> merged;
      for (int i = 0; i < t.num_distinct(); ++i)
        merged[std::vector<double>(t.features.row(i).data(), t.features.row(i).data() + t.features.cols())] +=
            t.counts[i];
      for (const auto& [f, count] : merged) {
        atoms.push_back(f);
        logw.push_back(std::log(static_cast<double>(count) / t.num_proxies()));
      }
      out.offsets.push_back(static_cast<int>(atoms.size()));
    }
    for (const Vector& theta : box_points()) {
      std::vector<double> sc(atoms.size());
      for (std::size_t a = 0; a < atoms.size(); ++a) {
        double dot = 0;
        for (std::size_t d = 0; d < atoms[a].size(); ++d) dot += atoms[a][d] * theta[static_cast<Eigen::Index>(d)];
        sc[a] = beta * dot + logw[a];
      }
      out.scores.push_back(std::move(sc));
    }
    return out;
  }();
  return s;
}

template <double (*Lse)(const double*, int)>
void BM_LogSumExp_Tables(benchmark::State& state) {
  const TableScores& s = table_scores();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::vector<double>& sc = s.scores[i++ % s.scores.size()];
    double v = 0;
    for (std::size_t t = 0; t + 1 < s.offsets.size(); ++t)
      v += Lse(sc.data() + s.offsets[t], s.offsets[t + 1] - s.offsets[t]);
    benchmark::DoNotOptimize(v);
  }
  state.counters["num_atoms"] = s.offsets.back();
  state.counters["tables"] = static_cast<double>(s.offsets.size() - 1);
}
BENCHMARK(BM_LogSumExp_Tables<ird::log_sum_exp>)
    ->Name("BM_LogSumExp_Tables_Ours")
    ->Unit(benchmark::kNanosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_LogSumExp_Tables<eigen_log_sum_exp>)
    ->Name("BM_LogSumExp_Tables_Eigen")
    ->Unit(benchmark::kNanosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace ird::bench
