#include "ird/inference/metropolis.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"

namespace ird {
namespace {

using test::exact_marginals;
using test::histograms;
using test::kBins;
using test::total_variation;

struct TinyPosterior {
  World world = test::two_feature_world();
  ProxySamples proxies = sample_proxies(world.domain->proxy_space(), 400, 5);
  std::vector<ProxyTable> tables = build_tables(world.environments, proxies, {1, false});
  LogLikelihood loglik;
  Prior prior = Prior::uniform(world.domain->proxy_space());
  TinyPosterior() : loglik(make()) {}
  LogLikelihood make() {
    Vector a(2), b(2);
    a << -0.15, -0.8;
    b << -0.5, -0.35;
    return LogLikelihood(tables, observe_proxies(*world.domain, world.environments, {a, b}, DesignMode::kIndependent),
                         8.0);
  }
};

SamplerOptions test_options() {
  SamplerOptions o;
  o.chains = 4;
  o.warmup = 2000;
  o.samples = 20000;
  o.thin = 2;
  o.seed = 123;
  return o;
}

TEST(Metropolis, MatchesTheExactPosteriorOnAFineGrid) {
  TinyPosterior t;
  auto ws = t.loglik.workspace();
  auto exact = exact_marginals(t.prior.support, [&](const Vector& th) { return t.loglik(th, ws); });
  SamplerResult r = sample_posterior(t.loglik, t.prior, test_options());
  ASSERT_TRUE(r.is_success()) << r.summary.BriefReport();
  auto got = histograms(r.posterior.draws, t.prior.support);
  for (int d = 0; d < 2; ++d) {
    double tv = total_variation(got[d], exact[d]);
    EXPECT_LT(tv, 0.03) << "dimension " << d;  // Monte Carlo error at this ESS is about 0.01
  }
  // The exact posterior is not flat: the test would notice a sampler that ignored the data.
  std::vector<double> flat(kBins, 1.0 / kBins);
  EXPECT_GT(total_variation(exact[0], flat) + total_variation(exact[1], flat), 0.1);
}

TEST(Metropolis, BoxEdgesAreRejectionsNotRedraws) {
  // No data, uniform prior: the target is uniform on the box. Re-drawing proposals that leave
  // the box (instead of rejecting them) would under-sample the edges.
  World w = test::two_feature_world();
  auto tables = build_tables(w.environments, sample_proxies(w.domain->proxy_space(), 50, 1), {1, false});
  LogLikelihood flat(tables, {}, 1.0);
  Prior prior = Prior::uniform(w.domain->proxy_space());
  SamplerOptions o = test_options();
  o.warmup = 0;  // keep the large fixed scale: many proposals leave the box
  o.initial_scale = 0.5;
  SamplerResult r = sample_posterior(flat, prior, o);
  EXPECT_LT(r.summary.mean_acceptance(), 0.8);  // edge proposals were rejected
  auto h = histograms(r.posterior.draws, prior.support);
  for (int d = 0; d < 2; ++d) {
    EXPECT_NEAR(h[d].front(), 1.0 / kBins, 0.012);
    EXPECT_NEAR(h[d].back(), 1.0 / kBins, 0.012);
    EXPECT_LT(total_variation(h[d], std::vector<double>(kBins, 1.0 / kBins)), 0.03);
  }
}

TEST(Metropolis, TruncatedGaussianPriorAlone) {
  World w = test::two_feature_world();
  auto tables = build_tables(w.environments, sample_proxies(w.domain->proxy_space(), 50, 1), {1, false});
  LogLikelihood none(tables, {}, 1.0);
  Vector mean(2), sd(2);
  mean << -0.9, -0.4;
  sd << 0.2, 0.1;
  Prior prior = Prior::gaussian(w.domain->proxy_space(), mean, sd);
  auto exact = exact_marginals(prior.support, [&](const Vector& th) { return prior.log_density(th); });
  SamplerResult r = sample_posterior(none, prior, test_options());
  auto got = histograms(r.posterior.draws, prior.support);
  for (int d = 0; d < 2; ++d) EXPECT_LT(total_variation(got[d], exact[d]), 0.03);
}

TEST(Metropolis, IdenticalForAnyThreadCount) {
  TinyPosterior t;
  SamplerOptions o = test_options();
  o.samples = 2000;
  SamplerResult one = sample_posterior(t.loglik, t.prior, o, {1, false});
  SamplerResult two = sample_posterior(t.loglik, t.prior, o, {2, false});
  EXPECT_TRUE(one.posterior.draws == two.posterior.draws);
  EXPECT_EQ(one.summary.acceptance, two.summary.acceptance);
  // Borrowing a shared pool's workers (as the studio does) changes nothing either.
  ThreadPool pool(2);
  SamplerResult pooled = sample_posterior(t.loglik, t.prior, o, {0, false, &pool});
  EXPECT_TRUE(pooled.posterior.draws == one.posterior.draws);
  EXPECT_TRUE(pooled.summary.rhat == one.summary.rhat);
  o.seed = 124;
  EXPECT_FALSE(sample_posterior(t.loglik, t.prior, o).posterior.draws == one.posterior.draws);
}

// The sampler one chain at a time, written out as it was before chains were advanced together
// (before issue 14): the draws of chain c, the reference the grouped sampler is compared with.
FeatureMatrix reference_chain(const LogLikelihood& loglik, const Prior& prior, const SamplerOptions& o, int chain) {
  const int k = prior.support.dim();
  Rng rng(derive_seed(o.seed, "chain", static_cast<std::uint64_t>(chain)));
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto ws = loglik.workspace();
  auto log_post = [&](const Vector& th) {
    double lp = prior.log_density(th);
    return std::isfinite(lp) ? lp + loglik(th, ws) : lp;
  };
  Vector theta = prior.sample(rng), proposal(k);
  double lp = log_post(theta);
  for (int tries = 0; !std::isfinite(lp) && tries < 1000; ++tries) lp = log_post(theta = prior.sample(rng));
  Vector shape = prior.support.upper - prior.support.lower;
  double log_scale = std::log(o.initial_scale);
  Vector warm_sum = Vector::Zero(k), warm_sq = Vector::Zero(k);
  long warm_n = 0;
  FeatureMatrix draws(o.samples, k);
  const long total = o.warmup + static_cast<long>(o.samples) * o.thin;
  for (long t = 0; t < total; ++t) {
    double scale = std::exp(log_scale);
    for (int d = 0; d < k; ++d) proposal[d] = theta[d] + scale * shape[d] * normal(rng);
    double lp_new = log_post(proposal);
    double alpha = std::isfinite(lp_new) ? std::min(1.0, std::exp(lp_new - lp)) : 0.0;
    if (unit(rng) < alpha) {
      theta.swap(proposal);
      lp = lp_new;
    }
    if (t < o.warmup) {
      log_scale += (alpha - o.target_acceptance) / std::pow(1.0 + static_cast<double>(t), 0.6);
      if (t >= o.warmup / 4 && t < o.warmup / 2) {
        warm_sum += theta;
        warm_sq += theta.cwiseProduct(theta);
        ++warm_n;
      }
      if (t == o.warmup / 2 && warm_n > 10) {
        Vector var = warm_sq / warm_n - (warm_sum / warm_n).cwiseProduct(warm_sum / warm_n);
        if ((var.array() > 0).all()) {
          shape = var.cwiseSqrt();
          log_scale = std::log(2.38 / std::sqrt(static_cast<double>(k)));
        }
      }
    } else if ((t - o.warmup + 1) % o.thin == 0) {
      draws.row((t - o.warmup) / o.thin) = theta.transpose();
    }
  }
  return draws;
}

// Chains advanced together (docs/algorithms.md, "Chains advanced together"): for every group
// size and thread count, each chain's draws are bit for bit the one-chain-at-a-time reference's.
// Five chains, so groups of 2, 3 and 4 leave a shorter last group; warm-up adapts the scale and
// the shape; the wide proposals of a second run leave the box often, so a step evaluates the
// likelihood at 0 to 4 of a group's proposals.
TEST(Metropolis, ChainsAdvancedTogetherDrawWhatOneChainAtATimeDraws) {
  TinyPosterior t;
  SamplerOptions o = test_options();
  o.chains = 5;
  o.warmup = 400;
  o.samples = 600;
  int compared = 0;
  for (double initial_scale : {0.1, 3.0}) {
    o.initial_scale = initial_scale;
    o.warmup = initial_scale > 1 ? 0 : 400;  // without warm-up the wide scale stays
    std::vector<FeatureMatrix> reference;
    for (int c = 0; c < o.chains; ++c) reference.push_back(reference_chain(t.loglik, t.prior, o, c));
    for (int group = 0; group <= LogLikelihood::kGroup; ++group)
      for (int threads : {1, 2, 3}) {
        const SamplerResult r = detail::sample_posterior_grouped(t.loglik, t.prior, o, {threads, false}, group);
        for (int c = 0; c < o.chains; ++c)
          ASSERT_TRUE(r.posterior.draws.middleRows(static_cast<Eigen::Index>(c) * o.samples, o.samples) ==
                      reference[static_cast<std::size_t>(c)])
              << "scale " << initial_scale << " group " << group << " threads " << threads << " chain " << c;
        ++compared;
      }
    // The wide run rejected many proposals at the box's edge: the test saw steps whose groups
    // had fewer proposals to evaluate than chains.
    if (initial_scale > 1) {
      const SamplerResult r = sample_posterior(t.loglik, t.prior, o);
      EXPECT_LT(r.summary.mean_acceptance(), 0.5);
    }
  }
  EXPECT_EQ(compared, 2 * 5 * 3);
  EXPECT_EQ(detail::automatic_chain_group(5, {1, false}), 4);
  EXPECT_EQ(detail::automatic_chain_group(4, {1, false}), 4);
  EXPECT_EQ(detail::automatic_chain_group(4, {2, false}), 1);  // 2 per thread: no grouped pass
  EXPECT_EQ(detail::automatic_chain_group(8, {2, false}), 4);
  EXPECT_EQ(detail::automatic_chain_group(5, {2, false}), 3);
  EXPECT_EQ(detail::automatic_chain_group(1, {2, false}), 1);
  EXPECT_THROW((void)detail::sample_posterior_grouped(t.loglik, t.prior, o, {1, false}, 5), InputError);
}

TEST(Metropolis, SummaryReportsPoorRunsAsStatus) {
  TinyPosterior t;
  SamplerOptions o = test_options();
  o.warmup = 0;
  o.samples = 500;
  o.initial_scale = 50.0;  // nearly every proposal leaves the box
  SamplerResult r = sample_posterior(t.loglik, t.prior, o);
  EXPECT_EQ(r.summary.status, SamplerSummary::Status::kLowAcceptance);
  EXPECT_FALSE(r.is_success());
  EXPECT_NE(r.summary.BriefReport().find("low_acceptance"), std::string::npos);
  EXPECT_EQ(r.summary.seed, o.seed);
  EXPECT_EQ(r.posterior.draws.rows(), 4 * 500);
}

TEST(Metropolis, OptionsValidation) {
  SamplerOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.samples = 2;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("samples"), std::string::npos);
  o = {};
  o.target_acceptance = 1.5;
  EXPECT_FALSE(o.IsValid(&error));
  TinyPosterior t;
  EXPECT_THROW((void)sample_posterior(t.loglik, t.prior, o), InputError);
}

}  // namespace
}  // namespace ird
