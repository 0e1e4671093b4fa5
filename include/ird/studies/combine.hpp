// Combine: a designer's proxies → the IRD posterior → how the robot acts in new environments
// (plan with the posterior mean, or risk-averse). One pipeline for the studio's Combine (its
// previews), the study's scoring of a submission (regret on test environments) and simulated
// studies, so all three judge a design by exactly the same code.
#pragma once

#include <vector>

#include "ird/core/domain.hpp"
#include "ird/evaluation/evaluation.hpp"
#include "ird/evaluation/posterior_planning.hpp"
#include "ird/inference/metropolis.hpp"
#include "ird/inference/posterior.hpp"
#include "ird/inference/prior.hpp"
#include "ird/studies/designer.hpp"
#include "ird/tables/proxy_table.hpp"

namespace ird {

/// What Combine needs; the pointers must outlive the call.
struct CombineSetup {
  const Domain* domain = nullptr;
  const EnvironmentSet* training = nullptr;         ///< where the proxies were designed
  const std::vector<ProxyTable>* tables = nullptr;  ///< of `training` (Z(θ) estimates)
  double beta = 20;                                 ///< the observation model's β
  Prior prior;                                      ///< support of dimension 0: uniform on the proxy space
  SamplerOptions sampler;
  RiskAverseOptions risk;
  /// The augmented joint design's normaliser (ird/inference/posterior.hpp); independent ignores it.
  JointNormaliser joint_normaliser = JointNormaliser::kProduct;
  Execution execution;  ///< how the sampler runs (the studio: its pool, no progress)
};

/// The posterior of one design and the policies it gives.
struct Combined {
  DesignMode mode = DesignMode::kIndependent;
  std::vector<Vector> proxies;  ///< as designed: one per training environment, or one (joint)
  SamplerResult posterior;      ///< independent: IRD over every proxy; joint: IRD-augmented
  Vector mean;                  ///< the posterior mean, size k
  RiskAverseOptions risk;

  /// Plans in `env` with the posterior mean.
  Plan plan_mean(const Environment& env) const;
  /// Plans in `env` risk-averse over the posterior draws.
  Plan plan_risk_averse(const Environment& env) const;
  /// The policies a design is judged by, in this order: independent {"nominal" (the mean's
  /// plan), "risk_averse"}; joint {"nominal" (the proxy itself), "augmented" (the mean's
  /// plan), "risk_averse"}. They refer to this object, which must outlive them. All but
  /// risk_averse carry the weights they plan with (Policy::weights).
  std::vector<Policy> policies() const;
};

/// Infers the posterior of `proxies` designed in `mode`. Throws InputError when the count does
/// not match the mode (one per training environment, or one) or a proxy is outside the proxy
/// space; an unconverged chain is a status in posterior.summary, not an error.
[[nodiscard]] Combined combine_proxies(const CombineSetup& setup, const std::vector<Vector>& proxies, DesignMode mode);

}  // namespace ird
