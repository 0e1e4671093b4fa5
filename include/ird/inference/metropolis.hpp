// Random-walk Metropolis over the posterior of the true weights (the paper's sampler).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ird/inference/likelihood.hpp"
#include "ird/inference/prior.hpp"

namespace ird {

struct SamplerOptions {
  int chains = 4;             ///< independent chains, run in parallel
  int warmup = 2000;          ///< steps per chain that adapt the proposal and are discarded
  int samples = 5000;         ///< kept draws per chain (after thinning); chains × samples ≤ 5e7 (memory)
  int thin = 2;               ///< keep every thin-th step after warm-up
  double initial_scale = 0.1; ///< proposal sd as a fraction of each box side
  double target_acceptance = 0.3;  ///< warm-up adapts the scale towards this rate
  double min_acceptance = 0.05;    ///< below: status kLowAcceptance
  double max_rhat = 1.05;          ///< above, in any dimension: status kNotConverged
  std::uint64_t seed = 1;
  int threads = 0;            ///< 0: all cores; results do not depend on it
  bool progress = true;

  /// False (with a message naming the field) on invalid settings.
  bool IsValid(std::string* error) const;
};

struct SamplerSummary {
  enum class Status { kOk, kLowAcceptance, kNotConverged };
  Status status = Status::kOk;
  std::string message;
  std::uint64_t seed = 0;
  std::vector<double> acceptance;   ///< per chain, over the kept (post-warm-up) steps
  std::vector<double> final_scale;  ///< per chain, proposal scale after warm-up
  Vector rhat;                      ///< split-R̂ per dimension
  Vector ess;                       ///< effective sample size per dimension
  double wall_seconds = 0;
  long steps = 0;                   ///< total Metropolis steps over all chains

  double mean_acceptance() const;
  std::string BriefReport() const;
  static const char* status_name(Status s);
};

struct PosteriorSamples {
  FeatureMatrix draws;  ///< (chains × samples) × k, chain-major
  int chains = 0;
  Vector mean() const { return draws.colwise().mean().transpose(); }
  Vector sd() const;
};

struct SamplerResult {
  PosteriorSamples posterior;
  SamplerSummary summary;
  [[nodiscard]] bool is_success() const { return summary.status == SamplerSummary::Status::kOk; }
};

/// Samples p(θ) ∝ exp(loglik(θ)) · prior(θ). A proposal outside the prior's support is a
/// rejected step (the chain stays), never re-drawn. Throws InputError on invalid options.
[[nodiscard]] SamplerResult sample_posterior(const LogLikelihood& loglik, const Prior& prior,
                                             const SamplerOptions& options);

}  // namespace ird
