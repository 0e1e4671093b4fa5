#include "ird/evaluation/posterior_planning.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace ird {

Plan plan_with_mean(const Environment& env, const Vector& posterior_mean) { return env.plan(posterior_mean); }

double lower_quantile(std::vector<double> values, double q) {
  IRD_CHECK(!values.empty(), "quantile of nothing");
  std::sort(values.begin(), values.end());
  double pos = q * static_cast<double>(values.size() - 1);
  auto lo = static_cast<std::size_t>(std::floor(pos));
  std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

Plan plan_risk_averse(const Environment& env, const FeatureMatrix& draws, const Vector& posterior_mean,
                      const RiskAverseOptions& options) {
  if (options.samples < 1) throw InputError("risk-averse planning: samples: expected >= 1");
  if (!(options.quantile >= 0 && options.quantile <= 1))
    throw InputError("risk-averse planning: quantile: expected in [0, 1]");
  if (draws.rows() < 1) throw InputError("risk-averse planning: no posterior draws");
  // Scenarios: S draws evenly spaced through the (chain-major) draws.
  const int s = std::min<int>(options.samples, static_cast<int>(draws.rows()));
  FeatureMatrix scenarios(s, draws.cols());
  for (int i = 0; i < s; ++i) scenarios.row(i) = draws.row(static_cast<Eigen::Index>(i) * draws.rows() / s);
  // Candidates: the mean's plan first, then each scenario's optimum (deduplicated).
  // Plans without a trajectory (a walled-off goal) are no candidates.
  std::unique_ptr<PlannerWorkspace> workspace = env.make_workspace();
  std::vector<Plan> candidates{env.plan(posterior_mean, workspace.get())};
  std::set<std::string> seen;
  if (candidates[0].trajectory) seen.insert(candidates[0].trajectory->key());
  for (int i = 0; i < s; ++i) {
    Plan p = env.plan(scenarios.row(i).transpose(), workspace.get());
    if (p.trajectory && seen.insert(p.trajectory->key()).second) candidates.push_back(std::move(p));
  }
  // Score = lower quantile of reward θ_s·φ + f over the scenarios, f the environment's fixed
  // reward (the arm's smoothness, the same in every scenario, so it shifts the quantile); a
  // feasible candidate beats every infeasible one (those compete only when none is feasible).
  std::size_t best = 0;
  std::pair<bool, double> best_key{false, -INFINITY};
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (!candidates[c].trajectory) continue;
    Vector rewards = scenarios * candidates[c].features;
    std::pair<bool, double> key{
        candidates[c].feasible(),
        lower_quantile(std::vector<double>(rewards.data(), rewards.data() + rewards.size()), options.quantile) +
            env.fixed_reward(*candidates[c].trajectory)};
    if (key > best_key) best_key = key, best = c;
  }
  return std::move(candidates[best]);
}

}  // namespace ird
