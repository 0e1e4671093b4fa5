// The three ways of turning designed proxies into a reward for new environments (the paper's
// "Independent Reward Design" and "The Joint Reward Design Baseline"):
//   independent      one proxy per environment, posterior ∝ Π_i P(θ̃ᵢ | θ, Mᵢ) P(θ);
//   augmented joint  one proxy for all, observed in every environment: Π_i P(θ̃ | θ, Mᵢ) P(θ);
//   nominal joint    the proxy itself (no inference).
#pragma once

#include <vector>

#include "ird/inference/metropolis.hpp"
#include "ird/studies/designer.hpp"

namespace ird {

/// Observations of designed proxies: independent needs one proxy per environment, joint one.
/// Plans each proxy in its environment(s). Throws InputError on a count mismatch, a proxy
/// outside the proxy space, or a proxy whose plan is infeasible (the normaliser leaves such
/// plans out, so they cannot be observations; docs/algorithms.md, "Infeasible plans").
std::vector<Observation> observe_proxies(const Domain& domain, const EnvironmentSet& envs,
                                         const std::vector<Vector>& proxies, DesignMode mode);

/// Samples the posterior of the true weights given designed proxies. `normaliser` applies to
/// joint design only (independent design normalises each environment's proxy on its own).
[[nodiscard]] SamplerResult infer_posterior(const Domain& domain, const EnvironmentSet& envs,
                                            const std::vector<ProxyTable>& tables, const std::vector<Vector>& proxies,
                                            DesignMode mode, double beta, const Prior& prior,
                                            const SamplerOptions& options,
                                            JointNormaliser normaliser = JointNormaliser::kProduct,
                                            const Execution& execution = {});

}  // namespace ird
