// A tiny two-feature grid problem whose posterior can be computed exactly on a fine θ grid.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "ird/inference/posterior.hpp"
#include "ird/io/world_file.hpp"

namespace ird::test {

inline World two_feature_world() {
  return parse_world(json::parse(R"({
    "format": "ird.environments",
    "domain": {"kind": "grid", "terrains": [{"name": "road", "letter": "r"}, {"name": "grass", "letter": "g"}],
               "random": {"rows": 5, "cols": 5, "min_present": 1, "max_present": 2, "patches": 4}},
    "environments": [
      {"name": "a", "rows": ["rrrrr", "rgggr", "rgggr", "rgggr", "rrrrr"], "start": [0, 0], "goal": [4, 4]},
      {"name": "b", "rows": ["rgrgr", "ggrgg", "rrgrr", "ggrgg", "rgrgr"], "start": [0, 0], "goal": [4, 3]}
    ]})"),
                     "two-feature world");
}

inline constexpr int kBins = 20;

// Marginal histograms (kBins per dimension) of draws over the box.
inline std::vector<std::vector<double>> histograms(const FeatureMatrix& draws, const Box& box) {
  std::vector<std::vector<double>> h(draws.cols(), std::vector<double>(kBins, 0.0));
  for (Eigen::Index i = 0; i < draws.rows(); ++i)
    for (Eigen::Index d = 0; d < draws.cols(); ++d) {
      int b = static_cast<int>((draws(i, d) - box.lower[d]) / (box.upper[d] - box.lower[d]) * kBins);
      h[d][std::clamp(b, 0, kBins - 1)] += 1.0 / static_cast<double>(draws.rows());
    }
  return h;
}

// Exact marginals of exp(log_density) on a fine midpoint grid over a 2-D box.
template <class F>
std::vector<std::vector<double>> exact_marginals(const Box& box, F log_density, int cells_per_bin = 20) {
  const int n = kBins * cells_per_bin;
  std::vector<double> lp(n * n);
  double mx = -INFINITY;
  Vector theta(2);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      theta << box.lower[0] + (i + 0.5) / n * (box.upper[0] - box.lower[0]),
          box.lower[1] + (j + 0.5) / n * (box.upper[1] - box.lower[1]);
      lp[i * n + j] = log_density(theta);
      mx = std::max(mx, lp[i * n + j]);
    }
  std::vector<std::vector<double>> h(2, std::vector<double>(kBins, 0.0));
  double total = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double p = std::exp(lp[i * n + j] - mx);
      h[0][i / cells_per_bin] += p;
      h[1][j / cells_per_bin] += p;
      total += p;
    }
  for (auto& v : h)
    for (double& x : v) x /= total;
  return h;
}

inline double total_variation(const std::vector<double>& p, const std::vector<double>& q) {
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += std::fabs(p[i] - q[i]);
  return 0.5 * s;
}

}  // namespace ird::test
