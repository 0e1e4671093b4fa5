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
};

ChainOutput run_chain(const LogLikelihood& loglik, const Prior& prior, const SamplerOptions& o, int chain,
                      Progress& progress) {
  const int k = prior.support.dim();
  Rng rng(derive_seed(o.seed, "chain", static_cast<std::uint64_t>(chain)));
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto ws = loglik.workspace();
  auto log_post = [&](const Vector& th) {
    double lp = prior.log_density(th);
    return std::isfinite(lp) ? lp + loglik(th, ws) : lp;
  };

  // Start from a prior draw with a finite density.
  Vector theta = prior.sample(rng), proposal(k);
  double lp = log_post(theta);
  for (int tries = 0; !std::isfinite(lp) && tries < 1000; ++tries) lp = log_post(theta = prior.sample(rng));
  if (!std::isfinite(lp)) throw InputError("sampler: the posterior density is zero at every starting point tried");

  Vector shape = prior.support.upper - prior.support.lower;
  double log_scale = std::log(o.initial_scale);
  Vector warm_sum = Vector::Zero(k), warm_sq = Vector::Zero(k);
  long warm_n = 0;

  ChainOutput out;
  out.draws.resize(o.samples, k);
  long accepted = 0;
  const long kept_steps = static_cast<long>(o.samples) * o.thin;
  const long total = o.warmup + kept_steps;
  for (long t = 0; t < total; ++t) {
    // Propose; a proposal outside the support is a rejection, not a re-draw.
    double scale = std::exp(log_scale);
    for (int d = 0; d < k; ++d) proposal[d] = theta[d] + scale * shape[d] * normal(rng);
    double lp_new = log_post(proposal);
    double alpha = std::isfinite(lp_new) ? std::min(1.0, std::exp(lp_new - lp)) : 0.0;
    bool accept = unit(rng) < alpha;
    if (accept) {
      theta.swap(proposal);
      lp = lp_new;
    }
    if (t < o.warmup) {
      // Warm-up only: Robbins–Monro on the log scale towards the target acceptance.
      log_scale += (alpha - o.target_acceptance) / std::pow(1.0 + static_cast<double>(t), 0.6);
      // Second quarter of warm-up: estimate the posterior's spread per dimension ...
      if (t >= o.warmup / 4 && t < o.warmup / 2) {
        warm_sum += theta;
        warm_sq += theta.cwiseProduct(theta);
        ++warm_n;
      }
      // ... and at mid warm-up use it as the proposal's shape.
      if (t == o.warmup / 2 && warm_n > 10) {
        Vector var = warm_sq / warm_n - (warm_sum / warm_n).cwiseProduct(warm_sum / warm_n);
        if ((var.array() > 0).all()) {
          shape = var.cwiseSqrt();
          log_scale = std::log(2.38 / std::sqrt(static_cast<double>(k)));
        }
      }
    } else {
      accepted += accept;
      long kept = t - o.warmup;
      if ((kept + 1) % o.thin == 0) out.draws.row(kept / o.thin) = theta.transpose();
    }
    if ((t + 1) % 1000 == 0) progress.advance(1000);
  }
  out.acceptance = kept_steps ? static_cast<double>(accepted) / static_cast<double>(kept_steps) : 0;
  out.scale = std::exp(log_scale);
  return out;
}

}  // namespace

SamplerResult sample_posterior(const LogLikelihood& loglik, const Prior& prior, const SamplerOptions& o,
                               const Execution& execution) {
  std::string error;
  if (!o.IsValid(&error)) throw InputError("sampler options: " + error);
  if (loglik.dim() != prior.support.dim()) throw InputError("sampler: prior and likelihood dimensions differ");
  auto start = std::chrono::steady_clock::now();
  const int k = prior.support.dim();
  const long steps_per_chain = o.warmup + static_cast<long>(o.samples) * o.thin;

  // Chains in parallel, each with its own derived seed: identical for any thread count.
  std::vector<ChainOutput> chains(o.chains);
  Progress progress("sampling", steps_per_chain * o.chains, execution.progress);
  parallel_for(o.chains, execution, [&](int c) { chains[c] = run_chain(loglik, prior, o, c, progress); });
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
