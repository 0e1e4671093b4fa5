#include "ird/analysis/statistics.hpp"

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <map>

#include "ird/analysis/distributions.hpp"

namespace ird::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Variation below this share of the data's scale is rounding noise, not variance.
bool negligible(double ss, double scale) { return ss <= 1e-12 * std::max(scale, 1e-300); }

double sum_squares(const std::vector<double>& y) {
  double s = 0;
  for (double v : y) s += v * v;
  return s;
}

// Residual sum of squares of the least-squares fit of y on the columns of X.
double residual_ss(const Matrix& X, const Vector& y) {
  if (X.cols() == 0) return y.squaredNorm();
  Eigen::ColPivHouseholderQR<Matrix> qr(X);
  const Vector beta = qr.solve(y);
  return (y - X * beta).squaredNorm();
}

std::string join_names(const std::vector<Factor>& factors, const std::vector<int>& term) {
  std::string s;
  for (int f : term) s += (s.empty() ? "" : ":") + factors[f].name;
  return s;
}

}  // namespace

Summary summarize(const std::vector<double>& x) {
  Summary s;
  s.n = static_cast<int>(x.size());
  if (s.n == 0) return {0, kNaN, kNaN, kNaN};
  double sum = 0;
  for (double v : x) sum += v;
  s.mean = sum / s.n;
  if (s.n < 2) {
    s.sd = s.sem = kNaN;
    return s;
  }
  double ss = 0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (s.n - 1));
  s.sem = s.sd / std::sqrt(static_cast<double>(s.n));
  return s;
}

PairedT paired_t(const std::vector<double>& a, const std::vector<double>& b) {
  IRD_CHECK(a.size() == b.size(), "paired_t: unequal lengths");
  PairedT r;
  r.n = static_cast<int>(a.size());
  r.mean_diff = r.t = r.df = r.p = kNaN;
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  const Summary s = summarize(d);
  if (r.n < 2) {
    r.why = "fewer than 2 participants (n = " + std::to_string(r.n) + ")";
    if (r.n == 1) r.mean_diff = s.mean;
    return r;
  }
  r.mean_diff = s.mean;
  if (negligible(s.sd * s.sd, sum_squares(a) + sum_squares(b))) {
    r.why = "every participant's difference is the same (no variance)";
    return r;
  }
  r.ok = true;
  r.t = s.mean / s.sem;
  r.df = r.n - 1;
  r.p = t_two_sided(r.t, r.df);
  return r;
}

std::vector<Effect> factorial_anova(const std::vector<double>& y, const std::vector<Factor>& factors,
                                    const std::vector<std::vector<int>>& levels, bool test_intercept) {
  const int n = static_cast<int>(y.size());
  const int nf = static_cast<int>(factors.size());
  IRD_CHECK(static_cast<int>(levels.size()) == n, "factorial_anova: one level row per observation");

  // 1. Terms: every non-empty subset of the factors, by order, then in factor order.
  std::vector<std::vector<int>> terms;
  for (int order = 1; order <= nf; ++order)
    for (int mask = 1; mask < (1 << nf); ++mask)
      if (__builtin_popcount(static_cast<unsigned>(mask)) == order) {
        std::vector<int> t;
        for (int f = 0; f < nf; ++f)
          if (mask & (1 << f)) t.push_back(f);
        terms.push_back(t);
      }
  std::vector<Effect> effects;
  auto named = [](std::string name) {
    Effect e;
    e.name = std::move(name);
    return e;
  };
  if (test_intercept) effects.push_back(named("(intercept)"));
  for (const auto& t : terms) effects.push_back(named(join_names(factors, t)));
  auto fail = [&](const std::string& why) {
    for (auto& e : effects) {
      e.ok = false;
      e.why = why;
      e.df1 = e.df2 = e.F = e.p = e.eta2_partial = kNaN;
    }
    return effects;
  };

  // 2. Every cell of the full factorial must be observed, with error degrees of freedom left.
  int cells = 1;
  for (const auto& f : factors) {
    if (f.levels.size() < 2) return fail("factor " + f.name + " has fewer than 2 levels");
    cells *= static_cast<int>(f.levels.size());
  }
  std::map<std::vector<int>, int> count;
  for (const auto& l : levels) {
    IRD_CHECK(static_cast<int>(l.size()) == nf, "factorial_anova: one level per factor");
    ++count[l];
  }
  if (n == 0) return fail("no participants");
  if (static_cast<int>(count.size()) < cells) {
    // Name the first empty cell, in level order.
    std::vector<int> cell(nf, 0);
    for (int c = 0; c < cells; ++c) {
      int rest = c;
      for (int f = nf - 1; f >= 0; --f) {
        const int L = static_cast<int>(factors[f].levels.size());
        cell[f] = rest % L;
        rest /= L;
      }
      if (!count.count(cell)) {
        std::string name;
        for (int f = 0; f < nf; ++f) name += (f ? ", " : "") + factors[f].name + " = " + factors[f].levels[cell[f]];
        return fail("empty cell (" + name + "): every combination of levels needs a participant");
      }
    }
  }
  const int df_error = n - cells;
  if (df_error < 1)
    return fail("no error degrees of freedom: " + std::to_string(n) + " participants in " + std::to_string(cells) +
                " cells (need more participants than cells)");

  // 3. Sum-to-zero coded design: level l of an L-level factor, column c < L − 1, codes
  //    1 if l = c, −1 if l = L − 1, else 0; a term's columns are products over its factors.
  auto code = [](int l, int c, int L) { return l == c ? 1.0 : (l == L - 1 ? -1.0 : 0.0); };
  std::vector<std::vector<Vector>> term_columns;
  for (const auto& t : terms) {
    std::vector<Vector> cols;
    std::vector<int> c(t.size(), 0);
    while (true) {
      Vector col(n);
      for (int i = 0; i < n; ++i) {
        double v = 1;
        for (std::size_t j = 0; j < t.size(); ++j)
          v *= code(levels[i][t[j]], c[j], static_cast<int>(factors[t[j]].levels.size()));
        col[i] = v;
      }
      cols.push_back(col);
      std::size_t j = 0;
      while (j < t.size() && ++c[j] == static_cast<int>(factors[t[j]].levels.size()) - 1) c[j++] = 0;
      if (j == t.size()) break;
    }
    term_columns.push_back(cols);
  }
  // The design without term `skip` (−1: the intercept; −2: nothing left out).
  auto design = [&](int skip) {
    int width = skip == -1 ? 0 : 1;
    for (std::size_t t = 0; t < terms.size(); ++t)
      if (static_cast<int>(t) != skip) width += static_cast<int>(term_columns[t].size());
    Matrix X(n, width);
    int col = 0;
    if (skip != -1) X.col(col++).setOnes();
    for (std::size_t t = 0; t < terms.size(); ++t)
      if (static_cast<int>(t) != skip)
        for (const Vector& v : term_columns[t]) X.col(col++) = v;
    return X;
  };
  const Vector yv = Eigen::Map<const Vector>(y.data(), n);

  // 4. Type III: each term's SS is the rise in residual SS when its columns alone are dropped.
  const double sse = residual_ss(design(-2), yv);
  if (negligible(sse, yv.squaredNorm()))
    return fail("no variation within cells (every participant of a cell has the same value)");
  const double mse = sse / df_error;
  std::size_t e = 0;
  auto test = [&](Effect& eff, double ss, double df1) {
    eff.ok = true;
    eff.df1 = df1;
    eff.df2 = df_error;
    eff.F = std::max(0.0, ss) / df1 / mse;
    eff.p = f_upper_tail(eff.F, df1, df_error);
    eff.eta2_partial = std::max(0.0, ss) / (std::max(0.0, ss) + sse);
  };
  if (test_intercept) test(effects[e++], residual_ss(design(-1), yv) - sse, 1);
  for (std::size_t t = 0; t < terms.size(); ++t)
    test(effects[e++], residual_ss(design(static_cast<int>(t)), yv) - sse, static_cast<double>(term_columns[t].size()));
  return effects;
}

std::vector<Effect> mixed_anova(const std::vector<double>& first, const std::vector<double>& second,
                                const std::vector<Factor>& factors, const std::vector<std::vector<int>>& levels) {
  IRD_CHECK(first.size() == second.size(), "mixed_anova: one pair per participant");
  // A participant's mean carries the between effects; the difference carries condition
  // (its intercept) and the condition × between interactions (its between effects).
  std::vector<double> mean(first.size()), diff(first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    mean[i] = 0.5 * (first[i] + second[i]);
    diff[i] = first[i] - second[i];
  }
  std::vector<Effect> within = factorial_anova(diff, factors, levels, true);
  std::vector<Effect> between = factorial_anova(mean, factors, levels, false);
  std::vector<Effect> out;
  within[0].name = "condition";
  out.push_back(within[0]);
  for (const Effect& b : between) out.push_back(b);
  for (std::size_t i = 1; i < within.size(); ++i) {
    within[i].name = "condition:" + within[i].name;
    out.push_back(within[i]);
  }
  return out;
}

Tukey tukey_hsd(const std::vector<double>& y, const std::vector<int>& group, int groups) {
  IRD_CHECK(y.size() == group.size() && groups >= 0, "tukey_hsd: one group per observation");
  Tukey r;
  r.groups = groups;
  r.df = r.mse = kNaN;
  std::vector<double> sum(groups, 0.0);
  std::vector<int> n(groups, 0);
  for (std::size_t i = 0; i < y.size(); ++i) {
    sum[group[i]] += y[i];
    ++n[group[i]];
  }
  if (groups < 2) {
    r.why = "fewer than 2 groups";
    return r;
  }
  for (int g = 0; g < groups; ++g)
    if (n[g] == 0) {
      r.why = "group " + std::to_string(g + 1) + " is empty";
      return r;
    }
  const int df = static_cast<int>(y.size()) - groups;
  if (df < 1) {
    r.why = "no error degrees of freedom (one observation per group)";
    return r;
  }
  // Pooled within-group variance.
  double sse = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double m = sum[group[i]] / n[group[i]];
    sse += (y[i] - m) * (y[i] - m);
  }
  if (negligible(sse, sum_squares(y))) {
    r.why = "no variation within groups";
    return r;
  }
  r.ok = true;
  r.df = df;
  r.mse = sse / df;
  for (int a = 0; a < groups; ++a)
    for (int b = a + 1; b < groups; ++b) {
      Comparison c;
      c.a = a;
      c.b = b;
      c.diff = sum[a] / n[a] - sum[b] / n[b];
      c.q = std::abs(c.diff) / std::sqrt(r.mse / 2 * (1.0 / n[a] + 1.0 / n[b]));
      c.p_adjusted = ptukey_upper(c.q, groups, df);
      r.pairs.push_back(c);
    }
  return r;
}

Alpha cronbach_alpha(const Matrix& items) {
  Alpha r;
  r.n = static_cast<int>(items.rows());
  r.alpha = kNaN;
  const int k = static_cast<int>(items.cols());
  if (k < 2) {
    r.why = "fewer than 2 items";
    return r;
  }
  if (r.n < 2) {
    r.why = "fewer than 2 respondents (n = " + std::to_string(r.n) + ")";
    return r;
  }
  auto variance = [&](const Vector& v) { return (v.array() - v.mean()).square().sum() / (r.n - 1); };
  double item_var = 0;
  for (int j = 0; j < k; ++j) item_var += variance(items.col(j));
  const double total_var = variance(items.rowwise().sum());
  if (negligible(total_var, items.squaredNorm())) {
    r.why = "every respondent has the same total score (no variance)";
    return r;
  }
  r.ok = true;
  r.alpha = k / (k - 1.0) * (1 - item_var / total_var);
  return r;
}

Regression linear_regression(const std::vector<double>& x, const std::vector<double>& y) {
  IRD_CHECK(x.size() == y.size(), "linear_regression: one y per x");
  Regression r;
  r.n = static_cast<int>(x.size());
  r.slope = r.intercept = r.r2 = r.F = r.p = kNaN;
  r.df2 = r.n - 2;
  if (r.n < 3) {
    r.why = "fewer than 3 points (n = " + std::to_string(r.n) + ")";
    r.df2 = kNaN;
    return r;
  }
  const Summary sx = summarize(x), sy = summarize(y);
  double sxx = 0, sxy = 0, syy = 0;
  for (int i = 0; i < r.n; ++i) {
    sxx += (x[i] - sx.mean) * (x[i] - sx.mean);
    sxy += (x[i] - sx.mean) * (y[i] - sy.mean);
    syy += (y[i] - sy.mean) * (y[i] - sy.mean);
  }
  if (negligible(sxx, sum_squares(x))) {
    r.why = "every x is the same (no variance in the predictor)";
    return r;
  }
  r.slope = sxy / sxx;
  r.intercept = sy.mean - r.slope * sx.mean;
  if (negligible(syy, sum_squares(y))) {
    r.why = "every y is the same (no variance to explain)";
    return r;
  }
  const double ss_reg = sxy * sxy / sxx, sse = std::max(0.0, syy - ss_reg);
  r.r2 = ss_reg / syy;
  if (negligible(sse, syy)) {
    r.why = "the points lie on a line (no residual variance)";
    return r;
  }
  r.ok = true;
  r.F = ss_reg / (sse / r.df2);
  r.p = f_upper_tail(r.F, 1, r.df2);
  return r;
}

}  // namespace ird::analysis
