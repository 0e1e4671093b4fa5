// Each statistic against a textbook worked example with published results and against a
// second formulation computed here from its own formula.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "ird/analysis/distributions.hpp"
#include "ird/analysis/statistics.hpp"

namespace ird::analysis {
namespace {

// Montgomery, Design and Analysis of Experiments (8th ed.), Example 3.1: plasma etch rate
// (Å/min) at four RF powers, five wafers each. Published: SS_treatments = 66,870.55,
// SS_E = 5,339.20, F0 = 66.80 on (3, 16) df, MS_E = 333.70; Tukey (Example 3.7):
// T_0.05 = q_0.05(4, 16)·sqrt(MS_E/5) = 4.05 · 8.17 = 33.09, every pair of powers differs.
const double kEtch[4][5] = {
    {575, 542, 530, 539, 570}, {565, 593, 590, 579, 610}, {600, 651, 610, 637, 629}, {725, 700, 715, 685, 710}};

// Student's sleep data (Cushny & Peebles 1905; R's `sleep`): extra hours of sleep of 10
// patients under two drugs. Published (R: t.test(paired = TRUE)): t = −4.0621, df = 9,
// p = 0.002833, mean difference −1.58.
const std::vector<double> kSleep1{0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0};
const std::vector<double> kSleep2{1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4};

Factor factor(const std::string& name, int levels) {
  Factor f{name, {}};
  for (int l = 0; l < levels; ++l) f.levels.push_back(std::to_string(l + 1));
  return f;
}

TEST(Summary, MeanSdSem) {
  const Summary s = summarize({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5);
  EXPECT_NEAR(s.sd, std::sqrt(32.0 / 7), 1e-12);
  EXPECT_NEAR(s.sem, std::sqrt(32.0 / 7) / std::sqrt(8.0), 1e-12);
  const Summary one = summarize({3});
  EXPECT_EQ(one.n, 1);
  EXPECT_DOUBLE_EQ(one.mean, 3);
  EXPECT_TRUE(std::isnan(one.sem));
}

TEST(PairedT, StudentsSleepData) {
  const PairedT t = paired_t(kSleep1, kSleep2);
  ASSERT_TRUE(t.ok) << t.why;
  EXPECT_NEAR(t.t, -4.0621, 5e-5);
  EXPECT_EQ(t.df, 9);
  EXPECT_NEAR(t.p, 0.002833, 2e-6);
  EXPECT_NEAR(t.mean_diff, -1.58, 1e-12);
}

TEST(PairedT, TooSmallIsSaidSo) {
  EXPECT_FALSE(paired_t({1}, {2}).ok);
  EXPECT_NE(paired_t({1}, {2}).why.find("fewer than 2"), std::string::npos);
  const PairedT same = paired_t({1, 2, 3}, {0, 1, 2});  // every difference is 1
  EXPECT_FALSE(same.ok);
  EXPECT_NE(same.why.find("no variance"), std::string::npos);
}

TEST(FactorialAnova, OneWayMontgomeryEtch) {
  std::vector<double> y;
  std::vector<std::vector<int>> levels;
  for (int g = 0; g < 4; ++g)
    for (double v : kEtch[g]) {
      y.push_back(v);
      levels.push_back({g});
    }
  const auto effects = factorial_anova(y, {factor("power", 4)}, levels, false);
  ASSERT_EQ(effects.size(), 1u);
  ASSERT_TRUE(effects[0].ok) << effects[0].why;
  EXPECT_NEAR(effects[0].F, 66.80, 0.005);
  EXPECT_EQ(effects[0].df1, 3);
  EXPECT_EQ(effects[0].df2, 16);
  // partial η² = SS_treatments / (SS_treatments + SS_E) with the published sums.
  EXPECT_NEAR(effects[0].eta2_partial, 66870.55 / (66870.55 + 5339.20), 1e-6);
}

// Montgomery, Example 5.1: battery life (hours), material type (3) × temperature (3), four
// batteries per cell. Published: F = 7.91 (material), 28.97 (temperature), 3.56
// (interaction), on (2, 27), (2, 27), (4, 27) df.
TEST(FactorialAnova, TwoWayMontgomeryBattery) {
  const double life[3][3][4] = {{{130, 155, 74, 180}, {34, 40, 80, 75}, {20, 70, 82, 58}},
                                {{150, 188, 159, 126}, {136, 122, 106, 115}, {25, 70, 58, 45}},
                                {{138, 110, 168, 160}, {174, 120, 150, 139}, {96, 104, 82, 60}}};
  std::vector<double> y;
  std::vector<std::vector<int>> levels;
  for (int m = 0; m < 3; ++m)
    for (int t = 0; t < 3; ++t)
      for (double v : life[m][t]) {
        y.push_back(v);
        levels.push_back({m, t});
      }
  const auto e = factorial_anova(y, {factor("material", 3), factor("temperature", 3)}, levels, false);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].name, "material");
  EXPECT_EQ(e[1].name, "temperature");
  EXPECT_EQ(e[2].name, "material:temperature");
  EXPECT_NEAR(e[0].F, 7.91, 0.005);
  EXPECT_NEAR(e[1].F, 28.97, 0.005);
  EXPECT_NEAR(e[2].F, 3.56, 0.005);
  EXPECT_EQ(e[2].df1, 4);
  EXPECT_EQ(e[2].df2, 27);
}

// Unbalanced 2×2: Type III tests are the cell-mean contrasts L = Σ c·m with
// SS = L² / Σ c²/n (a second formulation, from the cell means alone).
TEST(FactorialAnova, UnbalancedTypeThreeEqualsCellMeanContrasts) {
  Rng rng(7);
  std::normal_distribution<double> noise(0, 1);
  const int n[2][2] = {{3, 7}, {5, 4}};
  std::vector<double> y;
  std::vector<std::vector<int>> levels;
  double sum[2][2] = {}, sse = 0;
  std::vector<std::vector<std::vector<double>>> cell(2, std::vector<std::vector<double>>(2));
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int i = 0; i < n[a][b]; ++i) {
        const double v = 10 + 2 * a - b + 1.5 * a * b + noise(rng);
        y.push_back(v);
        levels.push_back({a, b});
        cell[a][b].push_back(v);
        sum[a][b] += v;
      }
  double m[2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      m[a][b] = sum[a][b] / n[a][b];
      for (double v : cell[a][b]) sse += (v - m[a][b]) * (v - m[a][b]);
    }
  const double mse = sse / (y.size() - 4);
  auto contrast_F = [&](const double c[2][2]) {
    double L = 0, w = 0;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        L += c[a][b] * m[a][b];
        w += c[a][b] * c[a][b] / n[a][b];
      }
    return L * L / w / mse;
  };
  const double cA[2][2] = {{0.5, 0.5}, {-0.5, -0.5}}, cB[2][2] = {{0.5, -0.5}, {0.5, -0.5}},
               cAB[2][2] = {{1, -1}, {-1, 1}}, c0[2][2] = {{0.25, 0.25}, {0.25, 0.25}};
  const auto e = factorial_anova(y, {factor("a", 2), factor("b", 2)}, levels, true);
  ASSERT_EQ(e.size(), 4u);
  EXPECT_NEAR(e[0].F, contrast_F(c0), 1e-8 * contrast_F(c0));
  EXPECT_NEAR(e[1].F, contrast_F(cA), 1e-8 * std::max(1.0, contrast_F(cA)));
  EXPECT_NEAR(e[2].F, contrast_F(cB), 1e-8 * std::max(1.0, contrast_F(cB)));
  EXPECT_NEAR(e[3].F, contrast_F(cAB), 1e-8 * std::max(1.0, contrast_F(cAB)));
  EXPECT_EQ(e[0].df2, static_cast<double>(y.size() - 4));
}

TEST(FactorialAnova, TooSmallDesignsAreSaidSo) {
  // An empty cell.
  auto e = factorial_anova({1, 2, 3, 4}, {factor("a", 2), factor("b", 2)}, {{0, 0}, {0, 1}, {1, 0}, {1, 0}}, false);
  for (const auto& x : e) {
    EXPECT_FALSE(x.ok);
    EXPECT_NE(x.why.find("empty cell (a = 2, b = 2)"), std::string::npos) << x.why;
  }
  // One participant per cell: no error degrees of freedom.
  e = factorial_anova({1, 2}, {factor("a", 2)}, {{0}, {1}}, false);
  EXPECT_FALSE(e[0].ok);
  EXPECT_NE(e[0].why.find("no error degrees of freedom"), std::string::npos);
  // No variation within cells.
  e = factorial_anova({1, 1, 2, 2}, {factor("a", 2)}, {{0}, {0}, {1}, {1}}, false);
  EXPECT_FALSE(e[0].ok);
  EXPECT_NE(e[0].why.find("no variation"), std::string::npos);
}

TEST(MixedAnova, OneWithinFactorIsPairedTSquared) {
  const auto e = mixed_anova(kSleep1, kSleep2, {}, std::vector<std::vector<int>>(10));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].name, "condition");
  ASSERT_TRUE(e[0].ok);
  EXPECT_NEAR(e[0].F, 4.0621 * 4.0621, 0.001);
  EXPECT_NEAR(e[0].F, std::pow(paired_t(kSleep1, kSleep2).t, 2), 1e-9);
  EXPECT_EQ(e[0].df1, 1);
  EXPECT_EQ(e[0].df2, 9);
  EXPECT_NEAR(e[0].p, 0.002833, 2e-6);
}

// A between-only split-plot: the between effect is the one-way ANOVA of participants' means;
// with Montgomery's etch rates as the means, F = 66.80 as published, whatever the split.
TEST(MixedAnova, BetweenEffectIsOneWayAnovaOfMeans) {
  Rng rng(3);
  std::uniform_real_distribution<double> spread(-40, 40);
  std::vector<double> first, second;
  std::vector<std::vector<int>> levels;
  for (int g = 0; g < 4; ++g)
    for (double v : kEtch[g]) {
      const double d = spread(rng);
      first.push_back(v + d);
      second.push_back(v - d);
      levels.push_back({g});
    }
  const auto e = mixed_anova(first, second, {factor("power", 4)}, levels);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[1].name, "power");
  EXPECT_NEAR(e[1].F, 66.80, 0.005);
  EXPECT_EQ(e[2].name, "condition:power");
}

// Balanced split-plot against the classical sums of squares (Winer; Kirk's SPF-p.q with
// q = 2), computed here from cell, participant and grand means.
TEST(MixedAnova, BalancedEqualsClassicalSplitPlot) {
  Rng rng(11);
  std::normal_distribution<double> noise(0, 1);
  const int groups = 3, per = 6, N = groups * per;
  std::vector<double> y[2];
  std::vector<std::vector<int>> levels;
  std::vector<double> subject_offset(N);
  for (int i = 0; i < N; ++i) {
    const int g = i / per;
    const double s = 2 * noise(rng);
    levels.push_back({g});
    y[0].push_back(5 + s + 0.8 * g + noise(rng));
    y[1].push_back(6 + s - 0.5 * g + noise(rng));
  }
  // Means.
  double grand = 0, cell[3][2] = {}, group[3] = {}, cond[2] = {};
  std::vector<double> subj(N);
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < 2; ++k) {
      grand += y[k][i] / (2 * N);
      cell[levels[i][0]][k] += y[k][i] / per;
      group[levels[i][0]] += y[k][i] / (2 * per);
      cond[k] += y[k][i] / N;
      subj[i] += y[k][i] / 2;
    }
  double ss_a = 0, ss_sa = 0, ss_b = 0, ss_ab = 0, ss_bsa = 0;
  for (int g = 0; g < groups; ++g) ss_a += 2 * per * std::pow(group[g] - grand, 2);
  for (int i = 0; i < N; ++i) ss_sa += 2 * std::pow(subj[i] - group[levels[i][0]], 2);
  for (int k = 0; k < 2; ++k) ss_b += N * std::pow(cond[k] - grand, 2);
  for (int g = 0; g < groups; ++g)
    for (int k = 0; k < 2; ++k) ss_ab += per * std::pow(cell[g][k] - group[g] - cond[k] + grand, 2);
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < 2; ++k) {
      const int g = levels[i][0];
      ss_bsa += std::pow(y[k][i] - subj[i] - cell[g][k] + group[g], 2);
    }
  const double df_sa = N - groups;
  const double F_a = ss_a / (groups - 1) / (ss_sa / df_sa), F_b = ss_b / (ss_bsa / df_sa),
               F_ab = ss_ab / (groups - 1) / (ss_bsa / df_sa);
  const auto e = mixed_anova(y[0], y[1], {factor("group", 3)}, levels);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_NEAR(e[0].F, F_b, 1e-9 * F_b);
  EXPECT_NEAR(e[1].F, F_a, 1e-9 * std::max(1.0, F_a));
  EXPECT_NEAR(e[2].F, F_ab, 1e-9 * std::max(1.0, F_ab));
  EXPECT_EQ(e[0].df2, df_sa);
  EXPECT_EQ(e[2].df1, 2);
}

TEST(Tukey, MontgomeryEtchAllPairsDiffer) {
  std::vector<double> y;
  std::vector<int> g;
  for (int i = 0; i < 4; ++i)
    for (double v : kEtch[i]) {
      y.push_back(v);
      g.push_back(i);
    }
  const Tukey t = tukey_hsd(y, g, 4);
  ASSERT_TRUE(t.ok) << t.why;
  EXPECT_NEAR(t.mse, 333.70, 0.005);
  EXPECT_EQ(t.df, 16);
  ASSERT_EQ(t.pairs.size(), 6u);
  // The published critical difference: T = 4.05 · sqrt(MSE/5) = 33.09 with the table's q rounded
  // to 4.05 (the exact q is 4.046, T = 33.05); a pair is significant exactly when |diff| > T.
  EXPECT_NEAR(qtukey(0.95, 4, 16), 4.05, 0.005);
  EXPECT_NEAR(4.05 * std::sqrt(t.mse / 5), 33.09, 0.005);
  for (const auto& c : t.pairs) {
    EXPECT_GT(std::abs(c.diff), 33.09);
    EXPECT_LT(c.p_adjusted, 0.05);
    EXPECT_NEAR(c.q, std::abs(c.diff) / std::sqrt(t.mse / 5), 1e-9);
  }
  // Means 551.2, 587.4, 625.4, 707.0: the closest pair (1 vs 2) is 36.2 apart.
  EXPECT_NEAR(t.pairs[0].diff, 551.2 - 587.4, 1e-9);
}

TEST(Tukey, TwoGroupsIsTheTwoSampleT) {
  // With two groups the Tukey p is the pooled two-sample t-test's p.
  const std::vector<double> y{3.1, 2.4, 5.0, 4.2, 3.3, 6.1, 5.5, 7.0, 4.9};
  const std::vector<int> g{0, 0, 0, 0, 0, 1, 1, 1, 1};
  const Tukey t = tukey_hsd(y, g, 2);
  ASSERT_TRUE(t.ok);
  const Summary a = summarize({3.1, 2.4, 5.0, 4.2, 3.3}), b = summarize({6.1, 5.5, 7.0, 4.9});
  const double sp2 = ((a.n - 1) * a.sd * a.sd + (b.n - 1) * b.sd * b.sd) / (a.n + b.n - 2);
  const double tt = (a.mean - b.mean) / std::sqrt(sp2 * (1.0 / a.n + 1.0 / b.n));
  EXPECT_NEAR(t.pairs[0].p_adjusted, t_two_sided(tt, a.n + b.n - 2), 1e-9);
}

TEST(Tukey, TooSmallIsSaidSo) {
  EXPECT_FALSE(tukey_hsd({1, 2}, {0, 1}, 2).ok);
  EXPECT_FALSE(tukey_hsd({1, 2, 3}, {0, 0, 0}, 2).ok);
  EXPECT_NE(tukey_hsd({1, 2, 3}, {0, 0, 0}, 2).why.find("empty"), std::string::npos);
}

// Cronbach's α against Hoyt's (1941) ANOVA formulation: α = 1 − MS_residual / MS_respondents
// of the respondents × items two-way layout.
TEST(Cronbach, EqualsHoytAnova) {
  Rng rng(5);
  std::normal_distribution<double> z(0, 1);
  const int n = 25, k = 6;
  Matrix x(n, k);
  for (int i = 0; i < n; ++i) {
    const double trait = z(rng);
    for (int j = 0; j < k; ++j) x(i, j) = 4 + trait + 0.7 * z(rng) + 0.2 * j;
  }
  const double grand = x.mean();
  double ss_r = 0, ss_i = 0, ss_t = 0;
  for (int i = 0; i < n; ++i) ss_r += k * std::pow(x.row(i).mean() - grand, 2);
  for (int j = 0; j < k; ++j) ss_i += n * std::pow(x.col(j).mean() - grand, 2);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) ss_t += std::pow(x(i, j) - grand, 2);
  const double ms_r = ss_r / (n - 1), ms_e = (ss_t - ss_r - ss_i) / ((n - 1) * (k - 1));
  const Alpha a = cronbach_alpha(x);
  ASSERT_TRUE(a.ok);
  EXPECT_NEAR(a.alpha, 1 - ms_e / ms_r, 1e-12);
  EXPECT_GT(a.alpha, 0.8);  // six items of one trait with modest noise
}

TEST(Cronbach, TwoItemsIsSpearmanBrown) {
  // Two standardised items with correlation r: α = 2r / (1 + r).
  const std::vector<double> u{1, 2, 3, 4, 5, 6}, v{2, 1, 4, 3, 6, 5};
  Matrix x(6, 2);
  for (int i = 0; i < 6; ++i) x(i, 0) = u[i], x(i, 1) = v[i];
  const double r = 1 - 6.0 * 6 / (6 * 35);  // Pearson r of the two (equal variances): 29/35
  EXPECT_NEAR(cronbach_alpha(x).alpha, 2 * r / (1 + r), 1e-12);
  EXPECT_FALSE(cronbach_alpha(Matrix::Constant(4, 3, 2.0)).ok);
}

// Anscombe (1973), data set I. Published: intercept 3.0001, slope 0.5001, R² = 0.6665,
// F(1, 9) = 17.99, p = 0.00217.
TEST(Regression, AnscombeOne) {
  const std::vector<double> x{10, 8, 13, 9, 11, 14, 6, 4, 12, 7, 5},
      y{8.04, 6.95, 7.58, 8.81, 8.33, 9.96, 7.24, 4.26, 10.84, 4.82, 5.68};
  const Regression r = linear_regression(x, y);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.intercept, 3.0001, 1e-4);
  EXPECT_NEAR(r.slope, 0.5001, 1e-4);
  EXPECT_NEAR(r.r2, 0.6665, 1e-4);
  EXPECT_NEAR(r.F, 17.99, 0.005);
  EXPECT_EQ(r.df2, 9);
  EXPECT_NEAR(r.p, 0.00217, 1e-5);
  EXPECT_FALSE(linear_regression({1, 1, 1}, {1, 2, 3}).ok);
  EXPECT_FALSE(linear_regression({1, 2}, {1, 2}).ok);
}

}  // namespace
}  // namespace ird::analysis
