// The fixed reward f(ξ) (Environment::fixed_reward: the arm's smoothness cost) in the model:
// the proxy tables store it per trajectory, Ẑ weighs each row by exp(β f), and the simulated
// designer scores candidates by θ*·φ + f. Checked against the formulas evaluated straight over
// all M proxies, on a grid world whose environments are given a made-up fixed reward.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "fixtures.hpp"
#include "ird/inference/likelihood.hpp"

namespace ird {
namespace {

// A grid environment with a fixed reward in [−1, 0] that depends on the trajectory itself
// (a hash of its key), not only on its features.
class WithFixedReward final : public Environment {
 public:
  explicit WithFixedReward(std::unique_ptr<Environment> inner) : inner_(std::move(inner)) {}
  const std::string& name() const override { return inner_->name(); }
  Plan plan(const Vector& theta, PlannerWorkspace* w) const override { return inner_->plan(theta, w); }
  Vector features(const Trajectory& t) const override { return inner_->features(t); }
  double distance(const Trajectory& a, const Trajectory& b) const override { return inner_->distance(a, b); }
  std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string& where) const override {
    return inner_->parse_trajectory(j, where);
  }
  json to_json() const override { return inner_->to_json(); }
  double fixed_reward(const Trajectory& t) const override {
    return -static_cast<double>(std::hash<std::string>{}(t.key()) % 1000) / 1000.0;
  }

 private:
  std::unique_ptr<Environment> inner_;
};

struct FixedProblem {
  World world = test::two_feature_world();
  EnvironmentSet envs = [this] {
    EnvironmentSet e;
    for (auto& env : world.environments) e.push_back(std::make_unique<WithFixedReward>(std::move(env)));
    return e;
  }();
  ProxySamples proxies = sample_proxies(world.domain->proxy_space(), 300, 4);
  std::vector<ProxyTable> tables = build_tables(envs, proxies, {1, false});
};

// R(ξ*_θm; θ) of proxy m's trajectory in table t, from the environment, not the table's column.
double exact_reward(const FixedProblem& p, int t, int m, const Vector& theta) {
  const auto& table = p.tables[static_cast<std::size_t>(t)];
  const auto& traj = *table.trajectories[static_cast<std::size_t>(table.assignment[m])];
  return theta.dot(p.envs[static_cast<std::size_t>(t)]->features(traj)) +
         p.envs[static_cast<std::size_t>(t)]->fixed_reward(traj);
}

TEST(FixedReward, TablesStoreTheEnvironmentsFixedRewardAndItVaries) {
  FixedProblem p;
  int distinct_values = 0;
  for (std::size_t t = 0; t < p.tables.size(); ++t) {
    ASSERT_EQ(static_cast<int>(p.tables[t].fixed_reward.size()), p.tables[t].num_distinct());
    for (int i = 0; i < p.tables[t].num_distinct(); ++i) {
      EXPECT_EQ(p.tables[t].fixed_reward[i], p.envs[t]->fixed_reward(*p.tables[t].trajectories[i]));
      if (i > 0 && p.tables[t].fixed_reward[i] != p.tables[t].fixed_reward[0]) ++distinct_values;
    }
  }
  EXPECT_GE(distinct_values, 2);  // else the tests below could not tell f from a constant
}

TEST(FixedReward, LikelihoodMatchesTheFormulaOverAllProxies) {
  FixedProblem p;
  Vector a(2), b(2);
  a << -0.2, -0.9;
  b << -0.6, -0.3;
  const auto independent = observe_proxies(*p.world.domain, p.envs, {a, b}, DesignMode::kIndependent);
  const auto joint = observe_proxies(*p.world.domain, p.envs, {a}, DesignMode::kJoint);
  for (std::size_t o = 0; o < independent.size(); ++o)
    EXPECT_EQ(independent[o].proxy_fixed_reward, p.envs[o]->fixed_reward(*p.envs[o]->plan(o == 0 ? a : b).trajectory));
  const int m_count = p.proxies.size();
  Rng rng(7);
  int checked = 0;
  for (double beta : {0.5, 5.0, 100.0})
    for (int i = 0; i < 10; ++i) {
      const Vector theta = p.world.domain->proxy_space().sample(rng);
      // Independent (each table normalised on its own): Σᵢ β R(ξ_obs,i) − log (1/M) Σ_m exp(β R(ξ_m,i)).
      long double want = 0;
      for (const auto& o : independent) {
        long double z = 0;
        for (int m = 0; m < m_count; ++m)
          z += std::exp(static_cast<long double>(beta * exact_reward(p, o.table, m, theta)));
        want += beta * (theta.dot(o.proxy_features) + o.proxy_fixed_reward) - std::log(z / m_count);
      }
      LogLikelihood lik(p.tables, independent, beta);
      auto ws = lik.workspace();
      EXPECT_NEAR(lik(theta, ws), static_cast<double>(want), 1e-8 * std::max(1.0L, std::fabs(want)));
      // Joint normaliser: one distribution over the proxy, R summed over the environments.
      long double joint_want = 0, z = 0;
      for (const auto& o : joint) joint_want += beta * (theta.dot(o.proxy_features) + o.proxy_fixed_reward);
      for (int m = 0; m < m_count; ++m) {
        double s = 0;
        for (int t = 0; t < static_cast<int>(p.tables.size()); ++t) s += beta * exact_reward(p, t, m, theta);
        z += std::exp(static_cast<long double>(s));
      }
      joint_want -= std::log(z / m_count);
      LogLikelihood joint_lik(p.tables, joint, beta, JointNormaliser::kJoint);
      auto wj = joint_lik.workspace();
      EXPECT_NEAR(joint_lik(theta, wj), static_cast<double>(joint_want), 1e-8 * std::max(1.0L, std::fabs(joint_want)));
      ++checked;
    }
  EXPECT_EQ(checked, 30);
}

TEST(FixedReward, RowsOfEqualFeaturesButDifferentFixedRewardsMerge) {
  // Two rows with one feature vector and fixed rewards −1 and 0 (counts 1 and 3 of 4): Ẑ is
  // (1/4)(e^{β(θ·φ − 1)} + 3 e^{βθ·φ}), and the likelihood merges them into one atom.
  FixedProblem p;
  ProxyTable t = p.tables[0];
  ASSERT_GE(t.num_distinct(), 1);
  ProxyTable two;
  two.environment = t.environment;
  two.trajectories = {t.trajectories[0], t.trajectories[0]};
  two.features.resize(2, 2);
  two.features.row(0) = t.features.row(0);
  two.features.row(1) = t.features.row(0);
  two.fixed_reward = {-1.0, 0.0};
  two.counts = {1, 3};
  two.assignment = {0, 1, 1, 1};
  two.status = {PlanStatus::kOptimal, PlanStatus::kOptimal};
  const Vector phi = t.features.row(0).transpose();
  LogLikelihood lik({two}, {{0, phi, -0.5}}, 2.0);
  EXPECT_EQ(lik.num_atoms(), 1);
  auto ws = lik.workspace();
  Vector theta(2);
  theta << -0.3, 0.4;
  const double s = theta.dot(phi);
  const double want = 2.0 * (s - 0.5) - std::log(0.25 * (std::exp(2.0 * (s - 1)) + 3 * std::exp(2.0 * s)));
  EXPECT_NEAR(lik(theta, ws), want, 1e-12);
}

TEST(FixedReward, DesignerScoresCandidatesByTheWeightsAndTheFixedReward) {
  FixedProblem p;
  DesignerOptions o;
  o.candidates = 60;
  Vector truth(2);
  truth << -0.5, -0.8;
  SimulatedDesigner designer(*p.world.domain, p.envs, truth, o, {1, false});
  ASSERT_EQ(designer.true_reward().cols(), 60);
  int with_fixed = 0;
  for (std::size_t e = 0; e < p.envs.size(); ++e)
    for (int m = 0; m < 60; ++m) {
      const Plan plan = p.envs[e]->plan(designer.pool().weights.row(m).transpose());
      const double f = p.envs[e]->fixed_reward(*plan.trajectory);
      EXPECT_NEAR(designer.true_reward()(static_cast<Eigen::Index>(e), m), truth.dot(plan.features) + f, 1e-12);
      if (f != 0) ++with_fixed;
    }
  EXPECT_GT(with_fixed, 60);
}

TEST(FixedReward, TablesFilesStoreItAndOldFilesWithoutItStillRead) {
  FixedProblem p;
  const json file = tables_json(p.proxies, p.tables);
  auto [proxies, tables] = parse_tables(file, "tables.json", *p.world.domain, p.envs);
  EXPECT_EQ(tables[1].fixed_reward, p.tables[1].fixed_reward);
  // A file written before the field existed: the reader takes the environment's value.
  json old = file;
  for (auto& t : old["tables"])
    for (auto& row : t["trajectories"]) row.erase("fixed_reward");
  auto [p2, t2] = parse_tables(old, "old.json", *p.world.domain, p.envs);
  EXPECT_EQ(t2[0].fixed_reward, p.tables[0].fixed_reward);
  EXPECT_EQ(tables_json(p2, t2), file);
  // A stored value that is not the trajectory's is an error naming the field.
  json bad = file;
  bad["tables"][0]["trajectories"][0]["fixed_reward"] = p.tables[0].fixed_reward[0] + 0.5;
  try {
    (void)parse_tables(bad, "bad.json", *p.world.domain, p.envs);
    ADD_FAILURE() << "a wrong fixed_reward was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: tables[0].trajectories[0].fixed_reward"), std::string::npos)
        << e.what();
  }
  bad["tables"][0]["trajectories"][0]["fixed_reward"] = "low";
  EXPECT_THROW((void)parse_tables(bad, "bad.json", *p.world.domain, p.envs), InputError);
}

}  // namespace
}  // namespace ird
