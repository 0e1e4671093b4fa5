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
