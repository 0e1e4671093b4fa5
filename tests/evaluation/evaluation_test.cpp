#include "ird/evaluation/evaluation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>

#include "ird/evaluation/posterior_planning.hpp"
#include "ird/io/world_file.hpp"
#include "ird/studies/designer.hpp"
#include "ird/studies/training_set.hpp"

namespace ird {
namespace {

World bundled() { return read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json"); }

Vector truth() {
  Vector t(5);
  t << -0.1, -0.35, -0.5, -0.7, -0.95;
  return t;
}

TEST(Regret, ZeroForTheTruthAndNonNegativeForAnyWeights) {
  World w = bundled();
  Rng rng(5);
  EnvironmentSet tests;
  for (int i = 0; i < 20; ++i) tests.push_back(w.domain->random_environment(rng, "t"));
  Vector other = w.domain->proxy_space().sample(rng);
  RegretReport r = evaluate_regret(tests, truth(),
                                   {{"truth", [](const Environment& e) { return e.plan(truth()); }},
                                    {"other", [other](const Environment& e) { return e.plan(other); }}},
                                   {2, false});
  EXPECT_EQ(r.regret.col(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GE(r.regret.col(1).minCoeff(), -1e-12);  // exact planner: never better than optimal
  EXPECT_GT(r.regret.col(1).maxCoeff(), 0.0);
  EXPECT_EQ(r.mean().size(), 2);
  EXPECT_EQ(r.reference_improved(), 0);  // exact planner: the reference is its own plan
  EXPECT_EQ((r.reference - r.planned).cwiseAbs().maxCoeff(), 0.0);
}

// A local planner in disguise: plans a grid environment under weights pulled towards `bias`, so
// its plan under the truth is not always the best trajectory for the truth.
class PoorPlanner final : public Environment {
 public:
  PoorPlanner(std::unique_ptr<Environment> inner, Vector bias) : inner_(std::move(inner)), bias_(std::move(bias)) {}
  const std::string& name() const override { return inner_->name(); }
  Plan plan(const Vector& theta, PlannerWorkspace* ws = nullptr) const override {
    return inner_->plan(0.5 * (theta + bias_), ws);
  }
  Vector features(const Trajectory& t) const override { return inner_->features(t); }
  double distance(const Trajectory& a, const Trajectory& b) const override { return inner_->distance(a, b); }
  std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string& where) const override {
    return inner_->parse_trajectory(j, where);
  }
  json to_json() const override { return inner_->to_json(); }
  Plan exact(const Vector& theta) const { return inner_->plan(theta); }

 private:
  std::unique_ptr<Environment> inner_;
  Vector bias_;
};

TEST(Regret, MeasuredAgainstTheBestPlanKnownWhenThePlannerIsNotExact) {
  World w = bundled();
  Rng rng(9);
  EnvironmentSet tests;
  Vector bias(5);
  bias << -0.95, -0.05, -0.05, -0.05, -0.05;  // drawn to roads whatever they cost
  for (int i = 0; i < 30; ++i)
    tests.push_back(std::make_unique<PoorPlanner>(w.domain->random_environment(rng, "t"), bias));
  Vector other = w.domain->proxy_space().sample(rng);
  auto exact = [](const Environment& e) { return static_cast<const PoorPlanner&>(e).exact(truth()); };
  RegretReport r = evaluate_regret(
      tests, truth(),
      {{"exact", exact},
       {"other", [other](const Environment& e) { return static_cast<const PoorPlanner&>(e).exact(other); }}},
      {2, false});
  // The exact optimum is the best plan known, so its regret is 0 and nothing is negative.
  EXPECT_EQ(r.regret.col(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GE(r.regret.minCoeff(), 0.0);
  for (int t = 0; t < 30; ++t) {
    const double exact_reward = reward(truth(), static_cast<const PoorPlanner&>(*tests[t]).exact(truth()).features);
    EXPECT_DOUBLE_EQ(r.reference[t], exact_reward);
    EXPECT_DOUBLE_EQ(r.planned[t], reward(truth(), tests[t]->plan(truth()).features));
    EXPECT_LE(r.planned[t], r.reference[t]);
  }
  EXPECT_GT(r.reference_improved(), 0);  // the biased planner lost somewhere (else the test shows nothing)
}

TEST(Regret, SharedReferenceIsTheBestOfPlannerAndSearchAndAtLeastEveryPlanCompared) {
  World w = bundled();
  Rng rng(13);
  const int n = 30;
  EnvironmentSet tests, searched;
  Vector bias(5);
  bias << -0.95, -0.05, -0.05, -0.05, -0.05;
  for (int i = 0; i < n; ++i) {
    auto env = w.domain->random_environment(rng, "t" + std::to_string(i));
    searched.push_back(w.domain->parse_environment(env->to_json(), "copy"));  // the exact planner: the "search"
    tests.push_back(std::make_unique<PoorPlanner>(std::move(env), bias));
  }
  const Vector other = w.domain->proxy_space().sample(rng);
  auto exact_other = [other](const Environment& e) { return static_cast<const PoorPlanner&>(e).exact(other); };
  std::vector<Policy> policies{{"truth", [](const Environment& e) { return e.plan(truth()); }, truth()},
                               {"other", [other](const Environment& e) { return e.plan(other); }, other},
                               {"exact other", exact_other}};
  // 1. The reference: the better of the (poor) planner's plan and the search's, the same for
  //    any thread count.
  const RegretReference ref = regret_reference(tests, truth(), &searched, {2, false});
  const RegretReference ref1 = regret_reference(tests, truth(), &searched, {1, false});
  EXPECT_EQ(ref.best, ref1.best);
  for (int t = 0; t < n; ++t) {
    EXPECT_EQ(ref.planned[t], reward(truth(), tests[t]->plan(truth()).features));
    EXPECT_EQ(ref.searched[t], reward(truth(), searched[t]->plan(truth()).features));
    EXPECT_EQ(ref.best[t], std::max(ref.planned[t], ref.searched[t]));
  }
  EXPECT_GT(ref.improved(), 0);  // the search beat the poor planner somewhere (else nothing is shown)
  EXPECT_GT(ref.planner_gap(), 0.0);
  // 2. Against it no plan has negative regret, and an exact search is never beaten.
  PolicyPlanCache cache;
  const RegretReport r = evaluate_regret(tests, truth(), policies, {2, false}, &ref, &cache);
  EXPECT_GE(r.regret.minCoeff(), 0.0);
  EXPECT_EQ(r.base, ref.best);
  EXPECT_EQ(r.reference, ref.best);
  EXPECT_EQ(r.base_beaten(), 0);
  for (int t = 0; t < n; ++t)
    for (int p = 0; p < 3; ++p)
      EXPECT_EQ(r.regret(t, p), ref.best[t] - reward(truth(), policies[p].plan(*tests[t]).features)) << t << " " << p;
  // 3. Without a search the shared reference is the planner's own plan: the same report as
  //    planning it in every evaluation; a policy's better plan then becomes the reference.
  const RegretReference own = regret_reference(tests, truth(), nullptr, {2, false});
  const RegretReport plain = evaluate_regret(tests, truth(), policies, {2, false});
  PolicyPlanCache cache2;
  const RegretReport shared = evaluate_regret(tests, truth(), policies, {2, false}, &own, &cache2);
  EXPECT_EQ(shared.regret, plain.regret);
  EXPECT_EQ(shared.reference, plain.reference);
  EXPECT_EQ(shared.planned, plain.planned);
  EXPECT_GE(shared.regret.minCoeff(), 0.0);
  EXPECT_GT(shared.base_beaten(), 0);  // "exact other" beat the poor plan under the truth somewhere
  EXPECT_EQ(shared.base_beaten(), plain.reference_improved());
  // 4. The cache: every plan of the policies with weights planned once, then shared.
  EXPECT_EQ(cache2.misses(), 2L * n);
  EXPECT_EQ(cache2.hits(), 0L);
  const RegretReport again = evaluate_regret(tests, truth(), policies, {1, false}, &own, &cache2);
  EXPECT_EQ(again.regret, plain.regret);
  EXPECT_EQ(cache2.hits(), 2L * n);
}

// A grid environment whose plans count as infeasible when `infeasible(θ)` holds (a stand-in
// for a local planner that violates a constraint), keeping their trajectory and features.
class Unreliable final : public Environment {
 public:
  Unreliable(std::unique_ptr<Environment> inner, std::function<bool(const Vector&)> infeasible)
      : inner_(std::move(inner)), infeasible_(std::move(infeasible)) {}
  const std::string& name() const override { return inner_->name(); }
  Plan plan(const Vector& theta, PlannerWorkspace* ws = nullptr) const override {
    Plan p = inner_->plan(theta, ws);
    if (infeasible_(theta)) p.status = PlanStatus::kInfeasible, p.message = "stand-in violation";
    return p;
  }
  Vector features(const Trajectory& t) const override { return inner_->features(t); }
  double distance(const Trajectory& a, const Trajectory& b) const override { return inner_->distance(a, b); }
  std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string& where) const override {
    return inner_->parse_trajectory(j, where);
  }
  json to_json() const override { return inner_->to_json(); }

 private:
  std::unique_ptr<Environment> inner_;
  std::function<bool(const Vector&)> infeasible_;
};

TEST(Regret, InfeasiblePlansHaveNoRegretAndAreCounted) {
  World w = bundled();
  Rng rng(21);
  const int n = 12;
  Vector never = w.domain->proxy_space().sample(rng), sometimes = w.domain->proxy_space().sample(rng);
  never[0] = -0.99;  // the marker of an always infeasible policy
  EnvironmentSet plain, tests;
  for (int i = 0; i < n; ++i) {
    auto env = w.domain->random_environment(rng, "test-" + std::to_string(i + 1));
    plain.push_back(w.domain->parse_environment(env->to_json(), "copy"));
    // `sometimes` fails in the odd environments; the truth's own plan fails in environment 0.
    const bool odd = i % 2 == 1, first = i == 0;
    tests.push_back(std::make_unique<Unreliable>(std::move(env), [odd, first, never, sometimes](const Vector& t) {
      return t == never || (odd && t == sometimes) || (first && t == truth());
    }));
  }
  std::vector<Policy> policies{{"never", [never](const Environment& e) { return e.plan(never); }},
                               {"sometimes", [sometimes](const Environment& e) { return e.plan(sometimes); }}};
  RegretReport r = evaluate_regret(tests, truth(), policies, {2, false});
  RegretReport exact = evaluate_regret(plain, truth(), policies, {2, false});  // every plan feasible
  const auto counts = r.plan_counts();
  EXPECT_EQ(counts[0].infeasible, n);
  EXPECT_EQ(counts[1].infeasible, n / 2);
  EXPECT_EQ(counts[1].optimal, n / 2);
  EXPECT_EQ(r.planned_counts().infeasible, 1);
  EXPECT_TRUE(std::isnan(r.mean()[0]));
  int compared = 0;
  for (int t = 1; t < n; ++t) {
    EXPECT_TRUE(std::isnan(r.regret(t, 0)));
    if (t % 2 == 1) {
      EXPECT_TRUE(std::isnan(r.regret(t, 1))) << t;
    } else {  // feasible, with the truth's feasible plan as reference: as if nothing had failed
      EXPECT_DOUBLE_EQ(r.regret(t, 1), exact.regret(t, 1)) << t;
      ++compared;
    }
  }
  EXPECT_EQ(compared, n / 2 - 1);
  // The mean and sd are over the feasible entries only.
  std::vector<double> kept;
  for (int t = 0; t < n; ++t)
    if (t % 2 == 0) kept.push_back(r.regret(t, 1));
  double mean = 0, ss = 0;
  for (double x : kept) mean += x / static_cast<double>(kept.size());
  for (double x : kept) ss += (x - mean) * (x - mean);
  EXPECT_NEAR(r.mean()[1], mean, 1e-12);
  EXPECT_NEAR(r.sd()[1], std::sqrt(ss / static_cast<double>(kept.size() - 1)), 1e-12);
  // Environment 0: the truth's plan is infeasible, so the reference is the best feasible policy plan.
  EXPECT_TRUE(std::isnan(r.planned[0]));
  EXPECT_DOUBLE_EQ(r.reference[0], reward(truth(), plain[0]->plan(sometimes).features));
  EXPECT_EQ(r.regret(0, 1), 0.0);
  // Reported: the note names both policies and the planner; the JSON lists every failed plan.
  const std::string note = regret_status_note(r);
  EXPECT_NE(note.find("never: 12 of 12 plans: 12 infeasible"), std::string::npos) << note;
  EXPECT_NE(note.find("sometimes: 6 of 12 plans: 6 infeasible"), std::string::npos) << note;
  EXPECT_NE(note.find("planner under the true weights: 1 of 12"), std::string::npos) << note;
  std::vector<std::string> names;
  for (const auto& e : tests) names.push_back(e->name());
  json j = regret_status_json(r, names);
  EXPECT_EQ(j["plans"].size(), static_cast<std::size_t>(n + n / 2 + 1));
  EXPECT_EQ(j["plans"][0], (json{{"environment", "test-1"}, {"policy", nullptr}, {"status", "infeasible"}}));
  EXPECT_EQ(j["policies"][1]["infeasible"], n / 2);
  EXPECT_EQ(regret_status_note(exact), "");
}

TEST(FeasibleSets, MatchDirectReplanning) {
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 1000, 4);
  auto tables = build_tables(w.environments, proxies, {0, false});
  FeasibleSets f = feasible_sets(w.environments, tables, truth(), 0.0);
  int all = 0;
  for (int m = 0; m < proxies.size(); ++m) {
    bool everywhere = true;
    for (std::size_t e = 0; e < w.environments.size(); ++e) {
      bool same = w.environments[e]->plan(proxies.weights.row(m).transpose()).trajectory->key() ==
                  w.environments[e]->plan(truth()).trajectory->key();
      EXPECT_EQ(same, static_cast<bool>(f.member[e][m]));
      everywhere = everywhere && same;
    }
    all += everywhere;
  }
  EXPECT_DOUBLE_EQ(f.intersection, all / 1000.0);
  for (double x : f.fraction) EXPECT_GE(x, f.intersection);
}

TEST(RiskAverse, DegeneratePosteriorPlansLikeTheMean) {
  World w = bundled();
  FeatureMatrix draws = truth().transpose().replicate(50, 1);
  for (const auto& env : w.environments)
    EXPECT_EQ(plan_risk_averse(*env, draws, truth()).trajectory->key(), env->plan(truth()).trajectory->key());
}

TEST(RiskAverse, PicksTheBestLowerQuantileAmongCandidates) {
  World w = bundled();
  Rng rng(9);
  FeatureMatrix draws(64, 5);
  for (int i = 0; i < 64; ++i) draws.row(i) = w.domain->proxy_space().sample(rng).transpose();
  Vector mean = draws.colwise().mean().transpose();
  RiskAverseOptions o{16, 0.1};
  for (const auto& env : w.environments) {
    Plan chosen = plan_risk_averse(*env, draws, mean, o);
    FeatureMatrix scen(16, 5);
    for (int i = 0; i < 16; ++i) scen.row(i) = draws.row(i * 64 / 16);
    auto score = [&](const Plan& p) {
      Vector r = scen * p.features;
      return lower_quantile(std::vector<double>(r.data(), r.data() + r.size()), 0.1);
    };
    EXPECT_GE(score(chosen), score(env->plan(mean)) - 1e-12);
    for (int i = 0; i < 16; ++i) EXPECT_GE(score(chosen), score(env->plan(scen.row(i).transpose())) - 1e-12);
  }
}

// A grid environment whose trajectory `banned` carries a large fixed reward cost (a stand-in
// for the arm's smoothness term, which the candidates' θ·φ does not show).
class Banned final : public Environment {
 public:
  Banned(const Environment& inner, std::string banned) : inner_(inner), banned_(std::move(banned)) {}
  const std::string& name() const override { return inner_.name(); }
  Plan plan(const Vector& theta, PlannerWorkspace* ws = nullptr) const override { return inner_.plan(theta, ws); }
  Vector features(const Trajectory& t) const override { return inner_.features(t); }
  double fixed_reward(const Trajectory& t) const override { return t.key() == banned_ ? -100.0 : 0.0; }
  double distance(const Trajectory& a, const Trajectory& b) const override { return inner_.distance(a, b); }
  std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string& where) const override {
    return inner_.parse_trajectory(j, where);
  }
  json to_json() const override { return inner_.to_json(); }

 private:
  const Environment& inner_;
  std::string banned_;
};

TEST(RiskAverse, ScoresCandidatesWithTheFixedReward) {
  World w = bundled();
  Rng rng(9);
  FeatureMatrix draws(64, 5);
  for (int i = 0; i < 64; ++i) draws.row(i) = w.domain->proxy_space().sample(rng).transpose();
  const Vector mean = draws.colwise().mean().transpose();
  const RiskAverseOptions o{16, 0.1};
  int moved = 0;
  for (const auto& env : w.environments) {
    // The candidates: the mean's plan and each scenario's, as plan_risk_averse makes them.
    std::set<std::string> keys{env->plan(mean).trajectory->key()};
    for (int i = 0; i < 16; ++i) keys.insert(env->plan(draws.row(i * 64 / 16).transpose()).trajectory->key());
    const Plan plain = plan_risk_averse(*env, draws, mean, o);
    const Banned banned(*env, plain.trajectory->key());
    const Plan other = plan_risk_averse(banned, draws, mean, o);
    if (keys.size() > 1) {  // another candidate exists: the banned one's fixed reward loses it
      EXPECT_NE(other.trajectory->key(), plain.trajectory->key()) << env->name();
      ++moved;
    } else {
      EXPECT_EQ(other.trajectory->key(), plain.trajectory->key());
    }
  }
  EXPECT_GT(moved, 0);
}

TEST(RiskAverse, LowerQuantile) {
  EXPECT_DOUBLE_EQ(lower_quantile({3, 1, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(lower_quantile({3, 1, 2}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(lower_quantile({4, 0}, 0.25), 1.0);
}

TEST(Designer, VeryRationalDesignerPicksTheBestCandidate) {
  World w = bundled();
  DesignerOptions o;
  o.beta = 1e6;
  o.candidates = 300;
  auto ind = simulate_designer(*w.domain, w.environments, truth(), DesignMode::kIndependent, o, {0, false});
  auto joint = simulate_designer(*w.domain, w.environments, truth(), DesignMode::kJoint, o, {0, false});
  ASSERT_EQ(ind.size(), w.environments.size());
  ASSERT_EQ(joint.size(), 1u);
  ProxySamples pool = sample_proxies(w.domain->proxy_space(), 300, o.seed);
  double best_sum = -INFINITY, joint_sum = 0;
  for (int m = 0; m < 300; ++m) {
    double s = 0;
    for (const auto& env : w.environments) s += reward(truth(), env->plan(pool.weights.row(m).transpose()).features);
    best_sum = std::max(best_sum, s);
  }
  for (std::size_t e = 0; e < w.environments.size(); ++e) {
    double best = -INFINITY;
    for (int m = 0; m < 300; ++m)
      best = std::max(best, reward(truth(), w.environments[e]->plan(pool.weights.row(m).transpose()).features));
    EXPECT_NEAR(reward(truth(), w.environments[e]->plan(ind[e]).features), best, 1e-12);
    joint_sum += reward(truth(), w.environments[e]->plan(joint[0]).features);
  }
  EXPECT_NEAR(joint_sum, best_sum, 1e-12);
}

// Feasible fractions by direct replanning, without tables or feasible_sets: per environment the
// share of proxies whose optimal path is the truth's, and the share for which that holds in all.
std::pair<std::vector<double>, double> replanned_feasible(const EnvironmentSet& envs, const ProxySamples& proxies) {
  std::vector<int> count(envs.size(), 0);
  int everywhere = 0;
  for (int m = 0; m < proxies.size(); ++m) {
    bool all = true;
    for (std::size_t e = 0; e < envs.size(); ++e) {
      bool same = envs[e]->plan(proxies.weights.row(m).transpose()).trajectory->key() ==
                  envs[e]->plan(truth()).trajectory->key();
      count[e] += same;
      all = all && same;
    }
    everywhere += all;
  }
  std::vector<double> fraction;
  for (int c : count) fraction.push_back(static_cast<double>(c) / proxies.size());
  return {fraction, static_cast<double>(everywhere) / proxies.size()};
}

TEST(TrainingSet, RejectionMeetsTheBounds) {
  World w = bundled();
  TrainingSetOptions o;
  o.count = 4;
  o.proxies = 500;
  o.min_intersection = 0.002;
  o.seed = 3;
  auto [envs, s] = generate_training_set(*w.domain, truth(), o, nullptr, {0, false});
  ASSERT_TRUE(s.success);
  ASSERT_EQ(envs.size(), 4u);
  std::set<std::vector<bool>> shown;
  for (const auto& e : envs) EXPECT_TRUE(shown.insert(e->features_present()).second);  // no two alike

  // The returned environments themselves, on the set's own proxy sample (drawn from the proxy
  // space with seed derive_seed(seed, "proxies")), replanned here: the bounds hold exactly.
  ProxySamples own = sample_proxies(w.domain->proxy_space(), o.proxies, derive_seed(o.seed, "proxies"));
  auto [fraction, intersection] = replanned_feasible(envs, own);
  for (std::size_t e = 0; e < envs.size(); ++e) {
    EXPECT_GE(fraction[e], o.min_feasible) << e;
    EXPECT_LE(fraction[e], o.max_feasible) << e;
  }
  EXPECT_GE(intersection, o.min_intersection);
  EXPECT_LE(intersection, o.max_intersection);
  // The summary reports those same numbers.
  ASSERT_EQ(s.feasible.size(), envs.size());
  for (std::size_t e = 0; e < envs.size(); ++e) EXPECT_DOUBLE_EQ(s.feasible[e], fraction[e]) << e;
  EXPECT_DOUBLE_EQ(s.intersection, intersection);

  // An independent, larger sample: the set was selected on 500 proxies, so its true fractions
  // may lie outside the bounds by that sample's error; allow 4 of its standard deviations.
  ProxySamples fresh = sample_proxies(w.domain->proxy_space(), 4000, 977);
  auto [fresh_fraction, fresh_intersection] = replanned_feasible(envs, fresh);
  auto slack = [&](double f) { return 4 * std::sqrt(std::max(f * (1 - f), 1.0 / o.proxies) / o.proxies); };
  for (std::size_t e = 0; e < envs.size(); ++e) {
    EXPECT_GE(fresh_fraction[e], o.min_feasible - slack(fresh_fraction[e])) << e;
    EXPECT_LE(fresh_fraction[e], o.max_feasible + slack(fresh_fraction[e])) << e;
  }
  EXPECT_GT(fresh_intersection, 0.0);
  EXPECT_LE(fresh_intersection, o.max_intersection + slack(fresh_intersection));
}

// A number as the generator's messages print it.
std::string g4(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// The pooled search against a brute force over the same draws: the environments drawn, each
// replanned directly for its feasible set, and every set of them tried in the documented order
// (by newest member, then the next newest). The generator must succeed exactly when some set
// meets the bounds, with the first such set, after planning up to its newest member; on failure
// it must report the least intersection above max_intersection of all the sets. Half the seeds
// extend a given environment (then pairs are drawn, and draws alike the given one skipped).
TEST(TrainingSet, PoolSearchFindsTheFirstSetABruteForceFinds) {
  World w = bundled();
  const Domain& d = *w.domain;
  const Environment& given = *w.environments[0];
  EnvironmentSet base;
  base.push_back(d.parse_environment(given.to_json(), "given"));
  int successes = 0, failures_above = 0, cut = 0, with_base = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const bool extend = seed > 4;
    TrainingSetOptions o;
    o.count = 3;
    o.proxies = 300;
    o.search = SetSearch::kPool;
    o.min_intersection = 0.004;
    o.max_intersection = seed % 2 ? 0.01 : 0.0067;  // 3 or 2 of 300
    o.max_attempts = seed % 2 ? 14 : 7;
    o.seed = seed;
    auto [got, s] = generate_training_set(d, truth(), o, extend ? &base : nullptr, {1, false});

    // The draws: the generator's stream, skipping environments that show every feature or the
    // given one's features; each replanned for the proxies whose path is the truth's.
    ProxySamples proxies = sample_proxies(d.proxy_space(), o.proxies, derive_seed(seed, "proxies"));
    auto member_of = [&](const Environment& env) {
      const auto desired = env.plan(truth()).trajectory->key();
      std::vector<bool> m(proxies.size());
      for (int k = 0; k < proxies.size(); ++k)
        m[k] = env.plan(proxies.weights.row(k).transpose()).trajectory->key() == desired;
      return m;
    };
    const std::vector<bool> given_member = member_of(given);
    Rng rng(derive_seed(seed, "environments"));
    EnvironmentSet drawn;
    std::vector<std::vector<bool>> member;
    std::vector<double> fraction;
    while (static_cast<int>(drawn.size()) < o.max_attempts) {
      auto env = d.random_environment(rng, "x");
      const std::vector<bool> p = env->features_present();
      if (std::count(p.begin(), p.end(), true) == d.num_features()) continue;
      if (extend && p == given.features_present()) continue;
      member.push_back(member_of(*env));
      fraction.push_back(static_cast<double>(std::count(member.back().begin(), member.back().end(), true)) /
                         proxies.size());
      drawn.push_back(std::move(env));
    }
    auto within = [&](int e) { return fraction[e] >= o.min_feasible && fraction[e] <= o.max_feasible; };
    // Sets as (newest, next, ...) in the generator's order; with a given environment, pairs.
    std::vector<std::vector<int>> sets;
    for (int c = 0; c < o.max_attempts; ++c)
      for (int b = 0; b < c; ++b) {
        if (extend) sets.push_back({b, c});
        for (int a = 0; a < b && !extend; ++a) sets.push_back({a, b, c});
      }
    std::vector<int> first;
    double least_above = 2, first_x = 0;
    for (const auto& set : sets) {
      std::set<std::vector<bool>> shown;
      if (extend) shown.insert(given.features_present());
      bool ok = true;
      for (int e : set) ok = ok && within(e) && shown.insert(drawn[e]->features_present()).second;
      if (!ok) continue;
      int all = 0;
      for (int k = 0; k < proxies.size(); ++k) {
        bool in = !extend || given_member[k];
        for (int e : set) in = in && member[e][k];
        all += in;
      }
      const double x = static_cast<double>(all) / proxies.size();
      const bool meets = x >= o.min_intersection && x <= o.max_intersection;
      if (first.empty()) {
        if (x > o.max_intersection) least_above = std::min(least_above, x);
        if (x < o.min_intersection) ++cut;  // a set the generator had to pass over
        if (meets) first = set, first_x = x;
      }
    }
    ASSERT_EQ(s.success, !first.empty()) << "seed " << seed << ": " << s.message;
    const std::size_t offset = extend ? 1 : 0;
    if (s.success) {
      ++successes;
      with_base += extend;
      ASSERT_EQ(got.size(), 3u);
      EXPECT_EQ(s.attempts, first.back() + 1) << "seed " << seed;  // planned up to the newest member
      EXPECT_DOUBLE_EQ(s.intersection, first_x) << "seed " << seed;
      if (extend) {
        EXPECT_EQ(got[0]->to_json(), given.to_json());
      }
      for (std::size_t i = 0; i < first.size(); ++i) {
        json want = drawn[first[i]]->to_json(), have = got[offset + i]->to_json();
        EXPECT_EQ(have["name"], "train-" + std::to_string(offset + i + 1));  // in the order drawn
        want.erase("name"), have.erase("name");
        EXPECT_EQ(have, want) << "seed " << seed << ", environment " << i;
        EXPECT_DOUBLE_EQ(s.feasible[offset + i], fraction[first[i]]);
      }
    } else {
      EXPECT_NE(s.message.find("; " + std::to_string(o.max_attempts) + " environments planned"), std::string::npos)
          << s.message;
      if (least_above < 2) {
        ++failures_above;
        EXPECT_NE(s.message.find("above max_intersection " + g4(o.max_intersection) + " was " + g4(least_above)),
                  std::string::npos)
            << s.message;
      }
    }
  }
  // Both outcomes, a given environment and min_intersection's cuts all came up.
  EXPECT_GT(successes, 0);
  EXPECT_GT(with_base, 0);
  EXPECT_GT(failures_above, 0);  // failures whose nearest miss was checked
  EXPECT_GT(cut, 0);
}

// A failed set search's message counts the environments planned and the sets tried, and names
// the nearest miss above the bound, which cannot exceed the last set's (returned) intersection.
TEST(TrainingSet, AFailedSearchSaysHowCloseItCame) {
  World w = bundled();
  TrainingSetOptions o;
  o.count = 3;
  o.proxies = 300;
  o.min_intersection = o.max_intersection = 0.0001;  // below 1 of 300: no set can meet it
  o.max_attempts = 4;
  o.seed = 2;
  auto [envs, s] = generate_training_set(*w.domain, truth(), o, nullptr, {1, false});
  ASSERT_FALSE(s.success);
  EXPECT_NE(s.message.find("no set met the bounds in 4 attempts; "), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("4 complete sets tried"), std::string::npos) << s.message;
  // The last attempt's set is returned, with its intersection.
  ProxySamples own = sample_proxies(w.domain->proxy_space(), o.proxies, derive_seed(o.seed, "proxies"));
  const double last = replanned_feasible(envs, own).second;
  EXPECT_DOUBLE_EQ(s.intersection, last);
  const std::string key = "above max_intersection 0.0001 was ";
  const auto at = s.message.find(key);
  ASSERT_NE(at, std::string::npos) << s.message;
  const double least = std::stod(s.message.substr(at + key.size()));
  EXPECT_GT(least, o.max_intersection);
  ASSERT_GT(last, o.max_intersection);    // this seed's last set is one of the misses above the bound
  EXPECT_LE(least, std::stod(g4(last)));  // both as the message rounds them
}

TEST(TrainingSet, NoEnvironmentShowsEveryFeatureUnlessAllowed) {
  // The paper: "not all the features are present in a single environment". The default grid
  // draws 2 to 5 of its 5 terrains uniformly, so a quarter of raw draws show all of them.
  World w = bundled();
  const std::size_t k = w.domain->feature_names().size();
  auto shows_all = [&](const Environment& e) {
    const std::vector<bool> p = e.features_present();
    return p.size() == k && std::count(p.begin(), p.end(), true) == static_cast<long>(k);
  };
  int all_by_default = 0, all_when_allowed = 0, environments = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    TrainingSetOptions o;
    o.proxies = 300;
    o.seed = seed;
    auto [envs, s] = generate_training_set(*w.domain, truth(), o, nullptr, {0, false});
    ASSERT_TRUE(s.success) << s.message;
    for (const auto& e : envs) all_by_default += shows_all(*e), ++environments;
    o.allow_all_features = true;
    o.allow_alike = true;  // so the rule is the only change that can let such an environment in
    auto [allowed, s2] = generate_training_set(*w.domain, truth(), o, nullptr, {0, false});
    ASSERT_TRUE(s2.success) << s2.message;
    for (const auto& e : allowed) all_when_allowed += shows_all(*e);
  }
  EXPECT_EQ(environments, 4 * 5);
  EXPECT_EQ(all_by_default, 0);
  EXPECT_GT(all_when_allowed, 0);  // the rule, not the generator's luck, kept them out
  // The bundled training set follows the rule too.
  for (const auto& e : w.environments) EXPECT_FALSE(shows_all(*e)) << e->name();
}

}  // namespace
}  // namespace ird
