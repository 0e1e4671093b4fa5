// Augmented joint design's two normalisers (JointNormaliser): each likelihood against the
// formula evaluated straight over all M proxies, and each sampled posterior against the exact
// posterior on a fine θ grid. The two posteriors must differ, or the tests could not tell a
// mix-up.
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "ird/inference/likelihood.hpp"

namespace ird {
namespace {

using test::exact_marginals;
using test::histograms;
using test::total_variation;

struct JointProblem {
  World world = test::two_feature_world();
  ProxySamples proxies = sample_proxies(world.domain->proxy_space(), 400, 5);
  std::vector<ProxyTable> tables = build_tables(world.environments, proxies, {1, false});
  Vector proxy = (Vector(2) << -0.3, -0.7).finished();
  std::vector<Observation> obs = observe_proxies(*world.domain, world.environments, {proxy}, DesignMode::kJoint);
  Prior prior = Prior::uniform(world.domain->proxy_space());
};

// log P of one proxy seen in every environment, over all M proxies, in long double, no merging:
// product: Σᵢ [β θ·φᵢ − log (1/M) Σ_m exp(β θ·φᵢ(m))]; joint: β θ·Σᵢ φᵢ − log (1/M) Σ_m exp(β θ·Σᵢ φᵢ(m)).
long double naive(const JointProblem& p, double beta, const Vector& theta, JointNormaliser n) {
  const int m_count = p.proxies.size();
  long double linear = 0;
  for (const auto& o : p.obs) linear += beta * theta.dot(o.proxy_features);
  long double log_z = 0;
  if (n == JointNormaliser::kProduct) {
    for (const auto& t : p.tables) {
      long double z = 0;
      for (int m = 0; m < m_count; ++m)
        z += std::exp(static_cast<long double>(beta * theta.dot(t.features.row(t.assignment[m]).transpose())));
      log_z += std::log(z / m_count);
    }
  } else {
    long double z = 0;
    for (int m = 0; m < m_count; ++m) {
      double s = 0;
      for (const auto& t : p.tables) s += beta * theta.dot(t.features.row(t.assignment[m]).transpose());
      z += std::exp(static_cast<long double>(s));
    }
    log_z = std::log(z / m_count);
  }
  return linear - log_z;
}

TEST(JointNormaliser, BothMatchTheNaiveFormula) {
  JointProblem p;
  Rng rng(3);
  int checked = 0;
  for (JointNormaliser n : {JointNormaliser::kProduct, JointNormaliser::kJoint})
    for (double beta : {0.5, 8.0, 200.0}) {
      LogLikelihood lik(p.tables, p.obs, beta, n);
      auto ws = lik.workspace();
      for (int i = 0; i < 20; ++i) {
        Vector theta = p.world.domain->proxy_space().sample(rng);
        const long double want = naive(p, beta, theta, n);
        EXPECT_NEAR(lik(theta, ws), static_cast<double>(want), 1e-8 * std::max(1.0L, std::fabs(want)));
        ++checked;
      }
    }
  EXPECT_EQ(checked, 120);
}

TEST(JointNormaliser, EachPosteriorMatchesItsExactPosterior) {
  JointProblem p;
  SamplerOptions o;
  o.chains = 4;
  o.warmup = 2000;
  o.samples = 20000;
  o.thin = 2;
  o.seed = 77;
  const double beta = 20.0;  // where the issue measured the two apart (TV up to 0.13)
  std::vector<std::vector<double>> exact[2], sampled[2];
  int k = 0;
  for (JointNormaliser n : {JointNormaliser::kProduct, JointNormaliser::kJoint}) {
    LogLikelihood lik(p.tables, p.obs, beta, n);
    auto ws = lik.workspace();
    exact[k] = exact_marginals(p.prior.support, [&](const Vector& th) { return lik(th, ws); });
    // Through the public entry point, as the studio and the study runner call it.
    SamplerResult r = infer_posterior(*p.world.domain, p.world.environments, p.tables, {p.proxy}, DesignMode::kJoint,
                                      beta, p.prior, o, n, Execution{0, false});
    ASSERT_TRUE(r.is_success()) << r.summary.BriefReport();
    sampled[k] = histograms(r.posterior.draws, p.prior.support);
    for (int d = 0; d < 2; ++d)
      EXPECT_LT(total_variation(sampled[k][d], exact[k][d]), 0.03) << joint_normaliser_name(n) << ", dimension " << d;
    ++k;
  }
  // The two exact posteriors differ, and each sample is closer to its own exact posterior than
  // to the other's: a mix-up of the normalisers would fail here.
  auto tv2 = [](const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
    return total_variation(a[0], b[0]) + total_variation(a[1], b[1]);
  };
  EXPECT_GT(tv2(exact[0], exact[1]), 0.04);  // measured 0.055 on this tiny two-environment world
  EXPECT_LT(tv2(sampled[0], exact[0]), tv2(sampled[0], exact[1]));
  EXPECT_LT(tv2(sampled[1], exact[1]), tv2(sampled[1], exact[0]));
}

TEST(JointNormaliser, IndependentDesignIgnoresItAndBadUseIsAnInputError) {
  JointProblem p;
  // Independent observations (one proxy per table, different proxies) with kJoint through
  // infer_posterior: the per-environment model is used, so both settings give the same draws.
  Vector a(2), b(2);
  a << -0.15, -0.8;
  b << -0.5, -0.35;
  SamplerOptions o;
  o.samples = 200;
  o.warmup = 100;
  auto one = infer_posterior(*p.world.domain, p.world.environments, p.tables, {a, b}, DesignMode::kIndependent, 8.0,
                             p.prior, o, JointNormaliser::kJoint, Execution{0, false});
  auto two = infer_posterior(*p.world.domain, p.world.environments, p.tables, {a, b}, DesignMode::kIndependent, 8.0,
                             p.prior, o, JointNormaliser::kProduct, Execution{0, false});
  EXPECT_EQ(one.posterior.draws, two.posterior.draws);
  // kJoint needs one observation per table.
  EXPECT_THROW(LogLikelihood(p.tables, {p.obs[0]}, 8.0, JointNormaliser::kJoint), InputError);
  EXPECT_EQ(parse_joint_normaliser("joint", "x"), JointNormaliser::kJoint);
  EXPECT_EQ(parse_joint_normaliser("product", "x"), JointNormaliser::kProduct);
  try {
    parse_joint_normaliser("sum", "study.json: joint_normaliser");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("study.json: joint_normaliser"), std::string::npos);
  }
}

}  // namespace
}  // namespace ird
