// Random-walk Metropolis over the posterior of the true weights (the paper's sampler).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ird/core/parallel.hpp"
#include "ird/core/settings.hpp"
#include "ird/inference/likelihood.hpp"
#include "ird/inference/prior.hpp"

namespace ird {

struct SamplerOptions {
  static constexpr const char* kSettingsName = "SamplerOptions";
  int chains = 4;                  ///< independent chains, run in parallel
  int warmup = 2000;               ///< steps per chain that adapt the proposal and are discarded
  int samples = 5000;              ///< kept draws per chain (after thinning); chains × samples ≤ 5e7 (memory)
  int thin = 2;                    ///< keep every thin-th step after warm-up
  double initial_scale = 0.1;      ///< proposal sd as a fraction of each box side
  double target_acceptance = 0.3;  ///< warm-up adapts the scale towards this rate
  double min_acceptance = 0.05;    ///< below: status kLowAcceptance
  double max_rhat = 1.05;          ///< above, in any dimension: status kNotConverged
  std::uint64_t seed =
      1;  ///< not in the field list: the caller sets or derives it; chain c runs on derive_seed(seed, "chain", c)

  /// The field list (ird/core/settings.hpp): files, flags and docs/defaults.md read it.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("chains", chains)
                 .range(1, 1024)
                 .doc("independent chains, run in parallel")
                 .why("several chains make split-R̂ meaningful across chains"));
    a->Visit(field("warmup", warmup)
                 .range(0, 100000000)
                 .doc("steps per chain that adapt the proposal and are discarded")
                 .why("room for Robbins–Monro and the mid-warm-up shape estimate to settle"));
    a->Visit(field("samples", samples)
                 .range(4, 100000000)
                 .doc("kept draws per chain (after thinning); chains × samples ≤ 5e7")
                 .why("20000 draws in all, ESS in the hundreds on the bundled study"));
    a->Visit(field("thin", thin)
                 .range(1, 100000)
                 .doc("keep every thin-th step after warm-up")
                 .why("halves autocorrelation and the size of posterior files"));
    a->Visit(field("initial_scale", initial_scale)
                 .above(0)
                 .doc("first proposal sd, as a fraction of each box side")
                 .why("a tenth of each side: warm-up adapts it"));
    a->Visit(field("target_acceptance", target_acceptance)
                 .above(0)
                 .below(1)
                 .doc("warm-up adapts the proposal scale towards this acceptance rate")
                 .why("between the random-walk optima 0.234 (many dimensions) and 0.44 (one)"));
    a->Visit(field("min_acceptance", min_acceptance)
                 .at_least(0)
                 .below(1)
                 .doc("below this mean acceptance the summary's status is low_acceptance")
                 .why("below 5% the chains barely move"));
    a->Visit(field("max_rhat", max_rhat)
                 .at_least(1)
                 .doc("above this split-R̂ in any dimension the status is not_converged")
                 .why("the usual convergence threshold for split-R̂"));
  }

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
  long steps = 0;  ///< total Metropolis steps over all chains
  /// Likelihood evaluations over all chains: the steps whose proposal lay inside the prior's
  /// support (the others are rejected without one). Not written to posterior files.
  long evaluations = 0;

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
/// rejected step (the chain stays), never re-drawn. Chains run in parallel as `execution`
/// allows; the draws are identical for any thread count. Throws InputError on invalid options.
[[nodiscard]] SamplerResult sample_posterior(const LogLikelihood& loglik, const Prior& prior,
                                             const SamplerOptions& options, const Execution& execution = {});

namespace detail {
/// sample_posterior with the chains of each task advanced together in groups of `group` (1 to
/// LogLikelihood::kGroup; 0: automatic_chain_group). The draws are identical for every group
/// (docs/algorithms.md, "Chains advanced together"); for tests and benchmarks.
[[nodiscard]] SamplerResult sample_posterior_grouped(const LogLikelihood& loglik, const Prior& prior,
                                                     const SamplerOptions& options, const Execution& execution,
                                                     int group);
/// The group sample_posterior uses: the chains per thread, at most LogLikelihood::kGroup; 1 when
/// that is below 3 (a grouped pass is made only for 3 or more proposals).
int automatic_chain_group(int chains, const Execution& execution);
}  // namespace detail

}  // namespace ird
