#include "ird/inference/likelihood.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "ird/inference/posterior.hpp"

namespace ird {
namespace {

// log P straight from the paper's formula over all M proxies, in long double, no dedup.
long double naive_loglik(const std::vector<ProxyTable>& tables, const std::vector<Observation>& obs, double beta,
                         const Vector& theta) {
  long double total = 0;
  for (const auto& o : obs) {
    const ProxyTable& t = tables[o.table];
    long double z = 0;
    for (int m = 0; m < t.num_proxies(); ++m)
      z += std::exp(static_cast<long double>(beta * theta.dot(t.features.row(t.assignment[m]).transpose())));
    z /= t.num_proxies();
    total += beta * theta.dot(o.proxy_features) - std::log(z);
  }
  return total;
}

struct Problem {
  World world = test::two_feature_world();
  ProxySamples proxies = sample_proxies(world.domain->proxy_space(), 500, 9);
  std::vector<ProxyTable> tables = build_tables(world.environments, proxies, {1, false});
};

TEST(LogLikelihood, MatchesTheNaiveFormula) {
  Problem p;
  Vector proxy_a(2), proxy_b(2);
  proxy_a << -0.2, -0.9;
  proxy_b << -0.6, -0.3;
  auto obs = observe_proxies(*p.world.domain, p.world.environments, {proxy_a, proxy_b}, DesignMode::kIndependent);
  Rng rng(1);
  for (double beta : {0.5, 5.0, 50.0, 500.0}) {  // 500: exp overflows a double without log-sum-exp
    LogLikelihood lik(p.tables, obs, beta);
    auto ws = lik.workspace();
    for (int i = 0; i < 20; ++i) {
      Vector theta = p.world.domain->proxy_space().sample(rng);
      double got = lik(theta, ws);
      long double want = naive_loglik(p.tables, obs, beta, theta);
      ASSERT_TRUE(std::isfinite(got));
      EXPECT_NEAR(got, static_cast<double>(want), 1e-8 * std::max(1.0L, std::fabs(want)));
    }
  }
}

TEST(LogLikelihood, DeduplicationShrinksTheWork) {
  Problem p;
  LogLikelihood lik(p.tables, {{0, p.tables[0].features.row(0).transpose()}}, 1.0);
  EXPECT_LE(lik.num_atoms(), p.tables[0].num_distinct() + p.tables[1].num_distinct());
  EXPECT_LT(lik.num_atoms(), 2 * p.proxies.size() / 10);  // a few dozen paths, not 1000 rows
}

TEST(LogLikelihood, AugmentedJointObservesTheOneProxyInEveryEnvironment) {
  Problem p;
  Vector proxy(2);
  proxy << -0.4, -0.5;
  auto joint = observe_proxies(*p.world.domain, p.world.environments, {proxy}, DesignMode::kJoint);
  auto independent = observe_proxies(*p.world.domain, p.world.environments, {proxy, proxy}, DesignMode::kIndependent);
  ASSERT_EQ(joint.size(), 2u);
  LogLikelihood a(p.tables, joint, 3.0), b(p.tables, independent, 3.0);
  auto wa = a.workspace(), wb = b.workspace();
  Vector theta(2);
  theta << -0.7, -0.2;
  EXPECT_DOUBLE_EQ(a(theta, wa), b(theta, wb));
  EXPECT_THROW(observe_proxies(*p.world.domain, p.world.environments, {proxy}, DesignMode::kIndependent), InputError);
  EXPECT_THROW(observe_proxies(*p.world.domain, p.world.environments, {proxy, proxy}, DesignMode::kJoint), InputError);
}

TEST(LogLikelihood, RejectsBadArguments) {
  Problem p;
  EXPECT_THROW(LogLikelihood(p.tables, {}, 0.0), InputError);
  EXPECT_THROW(LogLikelihood(p.tables, {{5, Vector::Zero(2)}}, 1.0), InputError);
  EXPECT_THROW(LogLikelihood(p.tables, {{0, Vector::Zero(3)}}, 1.0), InputError);
}

}  // namespace
}  // namespace ird
