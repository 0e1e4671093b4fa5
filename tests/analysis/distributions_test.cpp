// The distributions of the study statistics: the studentized range against published
// tables (Harter 1960, as reprinted in Montgomery's and Winer's appendices) and against its
// closed forms (k = 2 is √2·|t|; df = ∞ is the range of normals); F and t against published
// p-values.
#include <gtest/gtest.h>

#include <cmath>

#include "ird/analysis/distributions.hpp"

namespace ird::analysis {
namespace {

struct TableValue {
  int k;
  double df;
  double q;           // upper α point as printed
  double tol = 6e-4;  // half a unit of the last printed digit, and a little rounding
};

// Harter (1960), "Tables of range and studentized range", Ann. Math. Statist. 31(4), α = .05.
const TableValue kUpper05[] = {
    {2, 10, 3.151},       {3, 10, 3.877},        {4, 10, 4.327},      {5, 10, 4.654},       {10, 10, 5.60, 6e-3},
    {3, 5, 4.602},        {3, 20, 3.578},        {4, 20, 3.958},      {5, 20, 4.232},       {10, 20, 5.008},
    {4, 16, 4.046},       {5, 30, 4.102},        {2, 1, 17.97, 6e-3}, {2, INFINITY, 2.772}, {3, INFINITY, 3.314},
    {5, INFINITY, 3.858}, {10, INFINITY, 4.474},
};
// The same tables, α = .01.
const TableValue kUpper01[] = {{2, 10, 4.482}, {3, 10, 5.270}, {3, INFINITY, 4.120}, {2, INFINITY, 3.643}};

TEST(StudentizedRange, QuantilesMatchHarterTables) {
  for (const auto& v : kUpper05) {
    SCOPED_TRACE("k = " + std::to_string(v.k) + ", df = " + std::to_string(v.df));
    EXPECT_NEAR(qtukey(0.95, v.k, v.df), v.q, v.tol);
    if (v.tol < 1e-3) {
      EXPECT_NEAR(ptukey_upper(v.q, v.k, v.df), 0.05, 2e-4);
    }
  }
  for (const auto& v : kUpper01) {
    SCOPED_TRACE("k = " + std::to_string(v.k) + ", df = " + std::to_string(v.df));
    EXPECT_NEAR(qtukey(0.99, v.k, v.df), v.q, v.tol);
  }
}

TEST(StudentizedRange, TwoMeansIsStudentsT) {
  // The range of two normals over s is |X1 − X2|/s = √2·|T_df|, so P(Q > q) = P(|T| > q/√2).
  int checked = 0;
  for (double df : {1.0, 3.0, 7.5, 30.0, 200.0})
    for (double q : {0.3, 1.0, 2.5, 4.0, 9.0}) {
      EXPECT_NEAR(ptukey_upper(q, 2, df), t_two_sided(q / std::sqrt(2.0), df), 1e-9) << "df " << df << " q " << q;
      ++checked;
    }
  EXPECT_EQ(checked, 25);
}

TEST(StudentizedRange, RangeOfNormalsClosedFormForTwo) {
  // Range of two standard normals: |X1 − X2| ~ √2·|Z|, so P(range ≤ w) = 2Φ(w/√2) − 1.
  for (double w : {0.1, 0.5, 1.0, 2.0, 3.5, 6.0}) EXPECT_NEAR(range_cdf(w, 2), std::erf(w / 2), 1e-12) << w;
}

TEST(StudentizedRange, MonotoneAndTendsToTheRange) {
  double prev = 0;
  for (double q = 0.25; q < 8; q += 0.25) {
    const double p = ptukey(q, 6, 12);
    EXPECT_GE(p, prev - 1e-12);
    prev = p;
  }
  EXPECT_NEAR(ptukey(3.5, 4, 1e5), range_cdf(3.5, 4), 1e-4);
  EXPECT_EQ(ptukey(0, 3, 10), 0);
  EXPECT_NEAR(ptukey(40, 3, 10), 1, 1e-9);
}

TEST(Distributions, FAndTMatchPublishedPValues) {
  // The paper: F(1,30) = 4.61, p = .04; Student's sleep data: t(9) = −4.0621, p = .002833.
  EXPECT_NEAR(f_upper_tail(4.61, 1, 30), 0.04, 0.001);
  EXPECT_NEAR(t_two_sided(-4.0621, 9), 0.002833, 2e-6);
  // F(1, df) is t² of t(df).
  EXPECT_NEAR(f_upper_tail(4.0621 * 4.0621, 1, 9), t_two_sided(4.0621, 9), 1e-12);
}

}  // namespace
}  // namespace ird::analysis
