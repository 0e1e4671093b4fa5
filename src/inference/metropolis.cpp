#include "ird/inference/metropolis.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "ird/core/parallel.hpp"
#include "ird/core/progress.hpp"
#include "ird/inference/diagnostics.hpp"

namespace ird {

namespace {
// Kept draws are stored, k doubles each: at most this many over all chains (chains × samples),
// 2 GB at k = 5 weights. IsValid does not know k, so the limit is on draws, not bytes.
constexpr double kMaxKeptDraws = 5e7;
}  // namespace

bool SamplerOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  std::string field_error;
  if (!check_fields(*this, &field_error)) return fail(field_error);
  if (static_cast<double>(samples) * chains > kMaxKeptDraws) {
    std::ostringstream m;
    m << "samples: chains x samples = " << static_cast<long long>(samples) * chains << " kept draws, expected at most "
      << static_cast<long long>(kMaxKeptDraws) << " (every draw is stored, 8 bytes per weight: 2 GB at 5 weights)";
    return fail(m.str());
  }
  if (static_cast<double>(samples) * thin * chains > 2e9)
    return fail("samples: chains x samples x thin: expected at most 2e9 steps after warm-up");
  return true;
}

const char* SamplerSummary::status_name(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kLowAcceptance:
      return "low_acceptance";
    case Status::kNotConverged:
      return "not_converged";
  }
  return "?";
}

double SamplerSummary::mean_acceptance() const {
  double s = 0;
  for (double a : acceptance) s += a;
  return acceptance.empty() ? 0 : s / static_cast<double>(acceptance.size());
}

std::string SamplerSummary::BriefReport() const {
  std::ostringstream os;
  os.precision(3);
  os << "Metropolis: " << status_name(status) << ", " << acceptance.size() << " chains, acceptance "
     << mean_acceptance() << ", max R-hat " << (rhat.size() ? rhat.maxCoeff() : 0) << ", min ESS "
     << (ess.size() ? ess.minCoeff() : 0) << ", " << wall_seconds << " s, seed " << seed;
  if (!message.empty()) os << " (" << message << ")";
  return os.str();
}

Vector PosteriorSamples::sd() const {
  Vector m = mean();
  Vector v = ((draws.rowwise() - m.transpose()).array().square().colwise().sum() /
              std::max<double>(1.0, static_cast<double>(draws.rows() - 1)))
                 .transpose();
  return v.array().sqrt();
}

namespace {

struct ChainOutput {
  FeatureMatrix draws;
  double acceptance = 0;
  double scale = 0;
  long evaluations = 0;  // of the likelihood, after the start
};

// One chain's state between steps.
struct Chain {
  explicit Chain(std::uint64_t seed) : rng(seed) {}
  Rng rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  std::uniform_real_distribution<double> unit{0.0, 1.0};
  Vector theta, proposal, shape, step, warm_sum, warm_sq;
  double lp = 0, lp_new = 0, log_scale = 0;
  long warm_n = 0, accepted = 0;
  ChainOutput out;

  // The proposal's sd per dimension, scale · shape_d with scale = exp(log_scale), recomputed
  // whenever log_scale or shape changes (the step used to compute exp(log_scale) every step:
  // the same value, and (scale · shape_d) · z the same product, so the same bits).
  void set_step() {
    const double scale = std::exp(log_scale);
    for (Eigen::Index d = 0; d < step.size(); ++d) step[d] = scale * shape[d];
  }
};

// The fewest proposals evaluated in one grouped pass.
constexpr int kMinGrouped = 3;

// Runs chains [first, first + count) of the sampler, advanced together step by step: each chain
// draws its proposal from its own generator, then the likelihood is evaluated at all their
// proposals in one pass (LogLikelihood::evaluate_group; bit for bit what one evaluation per
// chain gives), then each chain draws its accept test. A chain uses its generator in the same
// order whatever the group, so every chain's draws are identical for any grouping.
void run_chains(const LogLikelihood& loglik, const Prior& prior, const SamplerOptions& o, int first, int count,
                std::vector<ChainOutput>& outputs, Progress& progress) {
  const int k = prior.support.dim();
  auto ws = loglik.workspace();
  auto log_post = [&](const Vector& th) {
    double lp = prior.log_density(th);
    return std::isfinite(lp) ? lp + loglik(th, ws) : lp;
  };
  std::vector<Chain> chains;
  chains.reserve(static_cast<std::size_t>(count));
  for (int c = 0; c < count; ++c) {
    Chain& ch = chains.emplace_back(derive_seed(o.seed, "chain", static_cast<std::uint64_t>(first + c)));
    // Start from a prior draw with a finite density.
    ch.theta = prior.sample(ch.rng);
    ch.proposal.resize(k);
    ch.lp = log_post(ch.theta);
    for (int tries = 0; !std::isfinite(ch.lp) && tries < 1000; ++tries)
      ch.lp = log_post(ch.theta = prior.sample(ch.rng));
    if (!std::isfinite(ch.lp)) throw InputError("sampler: the posterior density is zero at every starting point tried");
    ch.shape = prior.support.upper - prior.support.lower;
    ch.step.resize(k);
    ch.log_scale = std::log(o.initial_scale);
    ch.set_step();
    ch.warm_sum = Vector::Zero(k);
    ch.warm_sq = Vector::Zero(k);
    ch.out.draws.resize(o.samples, k);
  }

  const long kept_steps = static_cast<long>(o.samples) * o.thin;
  const long total = o.warmup + kept_steps;
  const Vector* points[LogLikelihood::kGroup];
  Chain* evaluated[LogLikelihood::kGroup];
  double values[LogLikelihood::kGroup];
  for (long t = 0; t < total; ++t) {
    // Propose; a proposal outside the support is a rejection, not a re-draw.
    int n = 0;
    for (Chain& ch : chains) {
      for (int d = 0; d < k; ++d) ch.proposal[d] = ch.theta[d] + ch.step[d] * ch.normal(ch.rng);
      ch.lp_new = prior.log_density(ch.proposal);
      if (std::isfinite(ch.lp_new)) points[n] = &ch.proposal, evaluated[n++] = &ch, ++ch.out.evaluations;
    }
    // Fewer than 3 points: one evaluation each (the grouped pass costs as much for 1 or 2 points
    // as for 4: docs/benchmarks.md, "Chains advanced together").
    if (n < kMinGrouped) {
      for (int i = 0; i < n; ++i) evaluated[i]->lp_new = evaluated[i]->lp_new + loglik(*points[i], ws);
    } else {
      loglik.evaluate_group(points, n, values, ws);
      for (int i = 0; i < n; ++i) evaluated[i]->lp_new = evaluated[i]->lp_new + values[i];
    }
    for (Chain& ch : chains) {
      // min(1, exp(Δ)) is exactly 1 when Δ ≥ 0 (glibc's exp(Δ) ≥ 1 there): no exp needed.
      const double delta = ch.lp_new - ch.lp;
      const double alpha = std::isfinite(ch.lp_new) ? (delta >= 0 ? 1.0 : std::min(1.0, std::exp(delta))) : 0.0;
      const bool accept = ch.unit(ch.rng) < alpha;
      if (accept) {
        ch.theta.swap(ch.proposal);
        ch.lp = ch.lp_new;
      }
      if (t < o.warmup) {
        // Warm-up only: Robbins–Monro on the log scale towards the target acceptance.
        ch.log_scale += (alpha - o.target_acceptance) / std::pow(1.0 + static_cast<double>(t), 0.6);
        // Second quarter of warm-up: estimate the posterior's spread per dimension ...
        if (t >= o.warmup / 4 && t < o.warmup / 2) {
          ch.warm_sum += ch.theta;
          ch.warm_sq += ch.theta.cwiseProduct(ch.theta);
          ++ch.warm_n;
        }
        // ... and at mid warm-up use it as the proposal's shape.
        if (t == o.warmup / 2 && ch.warm_n > 10) {
          const double w = static_cast<double>(ch.warm_n);
          Vector var = ch.warm_sq / w - (ch.warm_sum / w).cwiseProduct(ch.warm_sum / w);
          if ((var.array() > 0).all()) {
            ch.shape = var.cwiseSqrt();
            ch.log_scale = std::log(2.38 / std::sqrt(static_cast<double>(k)));
          }
        }
        ch.set_step();
      } else {
        ch.accepted += accept;
        const long kept = t - o.warmup;
        if ((kept + 1) % o.thin == 0) ch.out.draws.row(kept / o.thin) = ch.theta.transpose();
      }
    }
    if ((t + 1) % 1000 == 0) progress.advance(1000L * count);
  }
  for (int c = 0; c < count; ++c) {
    Chain& ch = chains[static_cast<std::size_t>(c)];
    ch.out.acceptance = kept_steps ? static_cast<double>(ch.accepted) / static_cast<double>(kept_steps) : 0;
    ch.out.scale = std::exp(ch.log_scale);
    outputs[static_cast<std::size_t>(first + c)] = std::move(ch.out);
  }
}

}  // namespace

SamplerResult sample_posterior(const LogLikelihood& loglik, const Prior& prior, const SamplerOptions& o,
                               const Execution& execution) {
  return detail::sample_posterior_grouped(loglik, prior, o, execution, 0);
}

int detail::automatic_chain_group(int chains, const Execution& execution) {
  int threads = resolve_threads(execution.threads);
  if (execution.pool) threads = std::min(threads, execution.pool->size() + 1);
  // Groups of fewer than kMinGrouped chains would never make a grouped pass: one chain per task.
  const int per_thread = (chains + threads - 1) / std::max(1, threads);
  return per_thread < kMinGrouped ? 1 : std::min(LogLikelihood::kGroup, per_thread);
}

SamplerResult detail::sample_posterior_grouped(const LogLikelihood& loglik, const Prior& prior, const SamplerOptions& o,
                                               const Execution& execution, int group) {
  if (group < 0 || group > LogLikelihood::kGroup)
    throw InputError("sampler: chain group: expected 0 (automatic) to " + std::to_string(LogLikelihood::kGroup));
  std::string error;
  if (!o.IsValid(&error)) throw InputError("sampler options: " + error);
  if (loglik.dim() != prior.support.dim()) throw InputError("sampler: prior and likelihood dimensions differ");
  auto start = std::chrono::steady_clock::now();
  const int k = prior.support.dim();
  const long steps_per_chain = o.warmup + static_cast<long>(o.samples) * o.thin;

  // Chains in parallel, each with its own derived seed: identical for any thread count. The
  // chains of a task are advanced together (run_chains), identical for any grouping.
  if (group == 0) group = automatic_chain_group(o.chains, execution);
  const int tasks = (o.chains + group - 1) / group;
  std::vector<ChainOutput> chains(o.chains);
  Progress progress("sampling", steps_per_chain * o.chains, execution.progress);
  parallel_for(tasks, execution, [&](int g) {
    run_chains(loglik, prior, o, g * group, std::min(group, o.chains - g * group), chains, progress);
  });
  progress.finish();

  SamplerResult r;
  r.posterior.chains = o.chains;
  r.posterior.draws.resize(static_cast<Eigen::Index>(o.chains) * o.samples, k);
  for (int c = 0; c < o.chains; ++c)
    r.posterior.draws.middleRows(static_cast<Eigen::Index>(c) * o.samples, o.samples) = chains[c].draws;

  SamplerSummary& s = r.summary;
  s.seed = o.seed;
  s.steps = steps_per_chain * o.chains;
  for (const auto& c : chains) {
    s.evaluations += c.evaluations;
    s.acceptance.push_back(c.acceptance);
    s.final_scale.push_back(c.scale);
  }
  s.rhat.resize(k);
  s.ess.resize(k);
  // Diagnostics per dimension in parallel (each writes its own slot): ESS is O(draws × lags).
  parallel_for(k, execution, [&](int d) {
    std::vector<std::vector<double>> per_chain(o.chains);
    for (int c = 0; c < o.chains; ++c)
      for (int i = 0; i < o.samples; ++i) per_chain[c].push_back(chains[c].draws(i, d));
    s.rhat[d] = split_rhat(per_chain);
    s.ess[d] = effective_sample_size(per_chain);
  });
  if (s.mean_acceptance() < o.min_acceptance) {
    s.status = SamplerSummary::Status::kLowAcceptance;
    std::ostringstream m;
    m << "acceptance below " << o.min_acceptance << "; lower initial_scale or lengthen warm-up";
    s.message = m.str();
  } else if (!(s.rhat.array() <= o.max_rhat).all()) {
    s.status = SamplerSummary::Status::kNotConverged;
    std::ostringstream m;
    m << "split R-hat above " << o.max_rhat << "; run longer chains";
    s.message = m.str();
  }
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace ird
