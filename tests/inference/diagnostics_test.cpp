#include "ird/inference/diagnostics.hpp"

#include <gtest/gtest.h>

namespace ird {
namespace {

std::vector<std::vector<double>> ar1_chains(int m, int n, double rho, double shift_last, std::uint64_t seed) {
  Rng rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<std::vector<double>> chains(m);
  for (int c = 0; c < m; ++c) {
    double x = z(rng) / std::sqrt(1 - rho * rho);
    for (int i = 0; i < n; ++i) {
      x = rho * x + z(rng);
      chains[c].push_back(x + (c == m - 1 ? shift_last : 0.0));
    }
  }
  return chains;
}

TEST(Diagnostics, RhatIsOneForWellMixedChainsAndLargeOtherwise) {
  EXPECT_LT(split_rhat(ar1_chains(4, 5000, 0.0, 0.0, 1)), 1.01);
  EXPECT_GT(split_rhat(ar1_chains(4, 5000, 0.0, 3.0, 2)), 1.2);  // one chain stuck elsewhere
}

TEST(Diagnostics, EssMatchesTheoryForAr1) {
  // ESS of an AR(1) chain is N (1 − ρ) / (1 + ρ).
  const int m = 4, n = 20000;
  double iid = effective_sample_size(ar1_chains(m, n, 0.0, 0.0, 3));
  EXPECT_NEAR(iid / (m * n), 1.0, 0.1);
  double rho = 0.9;
  double ess = effective_sample_size(ar1_chains(m, n, rho, 0.0, 4));
  EXPECT_NEAR(ess / (m * n * (1 - rho) / (1 + rho)), 1.0, 0.2);
}

TEST(Diagnostics, TooFewDrawsGiveNaN) {
  EXPECT_TRUE(std::isnan(split_rhat({{1.0, 2.0}})));
  EXPECT_TRUE(std::isnan(effective_sample_size({{1.0, 2.0}})));
}

}  // namespace
}  // namespace ird
