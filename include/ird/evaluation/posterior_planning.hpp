// Using the posterior in a new environment: plan with its mean (maximises expected reward,
// since reward is linear in θ), or risk-averse.
#pragma once

#include "ird/core/domain.hpp"
#include "ird/core/settings.hpp"

namespace ird {

struct RiskAverseOptions {
  static constexpr const char* kSettingsName = "RiskAverseOptions";
  int samples = 32;       ///< posterior draws S used as candidates and as scenarios
  double quantile = 0.1;  ///< maximise this lower quantile of reward over the S draws

  /// The field list (ird/core/settings.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("samples", samples)
                 .range(1, 100000)
                 .doc("posterior draws S used as candidates and as scenarios")
                 .why("few planner calls, yet enough for a 10% quantile"));
    a->Visit(field("quantile", quantile)
                 .range(0, 1)
                 .doc("the plan maximises this lower quantile of reward over the S draws")
                 .why("guards against the worst tenth of plausible rewards (between the 4th and 5th lowest of 32)"));
  }
};

/// Plans with the posterior mean.
Plan plan_with_mean(const Environment& env, const Vector& posterior_mean);

/// Risk-averse plan: candidates are the optimal trajectories under S draws (evenly spaced in
/// `draws`) and under `posterior_mean`; each candidate is scored by the `quantile` of its
/// reward θ_s·φ + Environment::fixed_reward over the S draws (what the planner maximises, and
/// what regret judges); the best score wins (ties: the mean's plan, then draw order),
/// feasible candidates before infeasible ones. Works for any domain: only features are compared.
Plan plan_risk_averse(const Environment& env, const FeatureMatrix& draws, const Vector& posterior_mean,
                      const RiskAverseOptions& options = {});

/// Lower quantile (linear interpolation) of values; sorts a copy.
double lower_quantile(std::vector<double> values, double q);

}  // namespace ird
