#include "ird/arm/planner.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "ird/arm/arm_domain.hpp"
#include "ird/arm/scene_io.hpp"
#include "ird/config.hpp"
#include "ird/evaluation/evaluation.hpp"
#include "ird/io/world_file.hpp"
#include "ird/tables/proxy_table.hpp"
#include "support/sanitized.hpp"

namespace ird::arm {
namespace {

World bundled() { return read_world(std::string(IRD_DATA_DIR) + "/examples/arm/train3.json"); }

// The end effector's mean distance to the head over the waypoints (the fixed start and goal
// included), m.
double mean_head_distance(const JacoKinematics& kin, const Scene& s, const std::vector<Config>& w) {
  KinematicsData d;
  double mean = 0;
  for (const Config& q : w) {
    kin.forward(q, d);
    mean += (d.frame[kEndEffector].translation() - s.head.center).norm() / double(w.size());
  }
  return mean;
}

TEST(ArmPlanner, ConvergesWithoutViolationOnRandomScenes) {
  JacoKinematics kin;
  PlannerOptions o;
  Rng rng(21);
  int converged = 0, n = 12;
  for (int i = 0; i < n; ++i) {
    Scene s = random_scene(rng, "r", kin);
    Vector theta = Vector::Zero(4);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int d = 0; d < 4; ++d) theta[d] = u(rng);
    ArmPlan p = plan_trajectory(kin, s, theta, o);
    ASSERT_EQ(p.waypoints.size(), 25u);
    EXPECT_TRUE(p.waypoints.front() == s.start && p.waypoints.back() == s.goal);  // fixed endpoints
    for (const Config& q : p.waypoints)
      EXPECT_TRUE((q.array() >= kin.limits().lower.array() - 1e-9).all() &&
                  (q.array() <= kin.limits().upper.array() + 1e-9).all());
    // Independent check of the summary: clearance and features recomputed from the waypoints.
    double clearance = min_clearance(kin, s, p.waypoints);
    // The summary covers the swept constraints (collision_test.cpp recomputes them), which
    // include every waypoint's clearance from the objects.
    EXPECT_GE(p.summary.max_violation + 1e-12, std::max(0.0, o.margin - clearance));
    EXPECT_LT((p.features - trajectory_features(kin, s, o.features, p.waypoints)).cwiseAbs().maxCoeff(), 1e-9);
    if (p.summary.status == PlannerSummary::Status::kConverged) {
      ++converged;
      EXPECT_LE(p.summary.max_violation, o.constraint_tolerance);
    }
  }
  EXPECT_GE(converged, n * 3 / 4) << converged << " of " << n << " converged";
}

TEST(ArmPlanner, ImprovesOnTheStraightLine) {
  JacoKinematics kin;
  World w = bundled();
  PlannerOptions o;
  Vector theta(4);
  theta << -0.5, -0.5, -0.5, -0.2;
  for (const auto& env : w.environments) {
    const Scene& s = dynamic_cast<const ArmEnvironment&>(*env).scene();
    ArmPlan p = plan_trajectory(kin, s, theta, o);
    std::vector<Config> line;
    for (int t = 0; t < o.waypoints; ++t)
      line.push_back(s.start + (s.goal - s.start) * (double(t) / (o.waypoints - 1)));
    double smooth = 0;
    for (int t = 0; t + 1 < o.waypoints; ++t) smooth += (line[t + 1] - line[t]).squaredNorm();
    double line_objective =
        o.smoothness_weight * smooth - theta.dot(Vector(trajectory_features(kin, s, o.features, line)));
    double line_violation = std::max(0.0, o.margin - min_clearance(kin, s, line));
    if (line_violation <= o.constraint_tolerance) {
      EXPECT_LE(p.summary.objective, line_objective + 1e-9);
    }
  }
}

TEST(ArmPlanner, StronglyNegativeHeadWeightKeepsTheHandAwayFromTheHead) {
  JacoKinematics kin;
  World w = bundled();
  PlannerOptions o;
  Vector neutral(4), avoid(4);
  neutral << 0, 0, 0, 0;
  avoid << -1, 0, 0, 0;
  int farther = 0;
  for (const auto& env : w.environments) {
    const Scene& s = dynamic_cast<const ArmEnvironment&>(*env).scene();
    // The mean, not the smallest distance: the smallest may lie at the fixed start or goal,
    // which no weight moves.
    double d0 = mean_head_distance(kin, s, plan_trajectory(kin, s, neutral, o).waypoints);
    double d1 = mean_head_distance(kin, s, plan_trajectory(kin, s, avoid, o).waypoints);
    EXPECT_GE(d1, d0 - 1e-6);
    farther += d1 > d0 + 0.01;
  }
  EXPECT_GE(farther, 1);  // visibly farther in at least one scene
}

TEST(ArmPlanner, SequentialConvexMethodAlsoReachesFeasiblePlans) {
  JacoKinematics kin;
  World w = bundled();
  PlannerOptions sco;
  sco.method = PlannerOptions::Method::kSco;
  Vector theta(4);
  theta << -0.3, 0.2, -0.6, -0.1;
  for (const auto& env : w.environments) {
    const Scene& s = dynamic_cast<const ArmEnvironment&>(*env).scene();
    ArmPlan p = plan_trajectory(kin, s, theta, sco);
    EXPECT_NE(p.summary.status, PlannerSummary::Status::kInfeasible);
    EXPECT_GE(min_clearance(kin, s, p.waypoints), sco.margin - sco.constraint_tolerance);
  }
}

#if IRD_HAVE_IPOPT  // compared with Ipopt: only in builds with it (ird/config.hpp)
TEST(ArmPlanner, SequentialConvexMatchesTheWholeProblemMethodOnRandomScenes) {
  // The default (SCO, own QP, swept constraints) against Ipopt on the whole problem, which
  // constrains the waypoints only (a relaxation), same scenes and weights. SCO must be feasible
  // wherever it converges. Where Ipopt's plan also satisfies the swept constraints, both solve
  // the same problem: SCO started from Ipopt's plan must reach Ipopt's objective (the two
  // optimisers agree on a local optimum). From the straight line SCO lands in a worse basin in
  // these scenes (by 0.02–1.4; docs/arm.md, "Planner"), which is what multi-start is for; that
  // gap is measured and reported, not asserted away.
  JacoKinematics kin;
  PlannerOptions sco, nlp;
  nlp.method = PlannerOptions::Method::kNlp;
  Rng rng(31);
  std::uniform_real_distribution<double> u(-1, 1);
  // 16 scenes: with the feature scales of issue 12 (docs/arm.md, "Features") none of the first 8
  // Ipopt plans kept the margin between waypoints (3 of the 16 did).
  const int n = 16;
  int sco_converged = 0, comparable = 0;
  for (int i = 0; i < n; ++i) {
    Scene s = random_scene(rng, "r", kin);
    Vector theta(4);
    for (int d = 0; d < 4; ++d) theta[d] = u(rng);
    ArmPlan a = plan_trajectory(kin, s, theta, sco), b = plan_trajectory(kin, s, theta, nlp);
    if (a.summary.status == PlannerSummary::Status::kConverged) {
      ++sco_converged;
      EXPECT_LE(a.summary.max_violation, sco.constraint_tolerance);
      EXPECT_GE(min_clearance(kin, s, a.waypoints), sco.margin - sco.constraint_tolerance);
    }
    if (b.summary.status != PlannerSummary::Status::kInfeasible) {
      ++comparable;
      ArmPlan c = plan_trajectory(kin, s, theta, sco, {b.waypoints});
      EXPECT_NE(c.summary.status, PlannerSummary::Status::kInfeasible) << i;
      EXPECT_LE(c.summary.objective, b.summary.objective + 0.05) << i;
      EXPECT_LE(c.summary.objective, a.summary.objective + 1e-12) << i;  // the best of both starts
      std::cout << "[ compare  ] scene " << i << ": sco " << a.summary.objective << ", nlp " << b.summary.objective
                << ", sco from nlp's plan " << c.summary.objective << "\n";
    } else {
      std::cout << "[ nlp      ] scene " << i << ": " << b.summary.message << "\n";
    }
  }
  EXPECT_GE(sco_converged, n * 3 / 4);
  EXPECT_GE(comparable, 2) << "too few Ipopt plans satisfy the swept constraints to compare";
}
#endif

TEST(ArmPlanner, ExplorationStartsNeverMakeThePlanWorse) {
  // Extra starts keep the best feasible attempt, so the objective can only go down (unless the
  // line alone was infeasible and its plan came from a rescue start, which b need not run).
  JacoKinematics kin;
  World w = bundled();
  PlannerOptions one;
  one.screen_iterations = 0;  // every start in full: screening may pick another basin for another set of starts
  PlannerOptions two = one;
  two.exploration_starts = 1;
  Vector theta(4);
  theta << 0.8, -0.2, 0.5, 0.9;
  int compared = 0;
  for (const auto& env : w.environments) {
    const Scene& s = dynamic_cast<const ArmEnvironment&>(*env).scene();
    ArmPlan a = plan_trajectory(kin, s, theta, one), b = plan_trajectory(kin, s, theta, two);
    if (a.summary.max_violation <= one.constraint_tolerance && a.summary.restarts_run == 0) {
      EXPECT_LE(b.summary.objective, a.summary.objective + 1e-12);
      ++compared;
    }
  }
  EXPECT_GE(compared, 1);
}

#if IRD_HAVE_IPOPT  // compared with Ipopt: only in builds with it (ird/config.hpp)
TEST(ArmPlanner, IpoptAndOwnQpSolverGiveTheSamePlanObjective) {
  // The same SCO with every subproblem solved by Ipopt instead (identical QPs).
  JacoKinematics kin;
  World w = bundled();
  const Scene& s = dynamic_cast<const ArmEnvironment&>(*w.environments[0]).scene();
  PlannerOptions own;
  own.qp_tolerance = 1e-9;  // Ipopt solves every QP to 1e-9
  PlannerOptions ipopt = own;
  ipopt.qp_solver = PlannerOptions::QpSolver::kIpopt;
  Vector theta(4);
  theta << -0.5, -0.3, -0.6, -0.2;
  ArmPlan a = plan_trajectory(kin, s, theta, own), b = plan_trajectory(kin, s, theta, ipopt);
  EXPECT_EQ(a.summary.status, PlannerSummary::Status::kConverged);
  EXPECT_EQ(b.summary.status, PlannerSummary::Status::kConverged);
  EXPECT_NEAR(a.summary.objective, b.summary.objective, 1e-3);
}
#endif

TEST(ArmPlanner, SamePlansFromTwoThreads) {
  // Six plans (two per bundled scene) in turn, then split between two threads planning at once.
  // Under the sanitizers the first two, still split between both threads (support/sanitized.hpp).
  JacoKinematics kin;
  World w = bundled();
  PlannerOptions o;
  Rng rng(41);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = test::full_or_sanitized(6, 2);
  std::vector<Vector> thetas;
  for (int i = 0; i < n; ++i) {
    Vector t(4);
    for (int d = 0; d < 4; ++d) t[d] = u(rng);
    thetas.push_back(t);
  }
  auto plan_some = [&](int from, int step, std::vector<std::vector<Config>>& out) {
    for (int i = from; i < n; i += step) {
      const Scene& s = dynamic_cast<const ArmEnvironment&>(*w.environments[i % 3]).scene();
      out[i] = plan_trajectory(kin, s, thetas[i], o).waypoints;
    }
  };
  std::vector<std::vector<Config>> seq(n), par(n);
  plan_some(0, 1, seq);
  std::thread t1([&] { plan_some(0, 2, par); }), t2([&] { plan_some(1, 2, par); });
  t1.join();
  t2.join();
  for (int i = 0; i < n; ++i) EXPECT_TRUE(seq[i] == par[i]) << i;
}

TEST(ArmPlanner, DeterministicForTheSameInput) {
  JacoKinematics kin;
  World w = bundled();
  const Scene& s = dynamic_cast<const ArmEnvironment&>(*w.environments[0]).scene();
  PlannerOptions o;
  o.restarts = 1;
  o.infeasible_restarts = 0;  // exactly one restart runs
  Vector theta(4);
  theta << 0.3, -0.7, 0.2, -0.4;
  ArmPlan a = plan_trajectory(kin, s, theta, o), b = plan_trajectory(kin, s, theta, o);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t t = 0; t < a.waypoints.size(); ++t) EXPECT_TRUE(a.waypoints[t] == b.waypoints[t]);
  EXPECT_EQ(a.summary.restarts_run, 1);
  EXPECT_EQ(a.summary.exploration_starts_run, 0);
}

TEST(ArmPlanner, SummaryCountsTheStartsThatRanNotThoseAsked) {
  JacoKinematics kin;
  World w = bundled();
  const Scene& s = dynamic_cast<const ArmEnvironment&>(*w.environments[1]).scene();
  Vector theta(4);
  theta << -0.5, 0.4, -0.3, 0.2;
  PlannerOptions o;
  o.restarts = 2;
  o.exploration_starts = 1;
  o.infeasible_restarts = 0;  // rescue starts (while the best plan is infeasible) would count as restarts too
  ArmPlan sco = plan_trajectory(kin, s, theta, o);
  EXPECT_EQ(sco.summary.restarts_run, 2);
  EXPECT_EQ(sco.summary.exploration_starts_run, 1);
#if IRD_HAVE_IPOPT
  // Whole-problem Ipopt has no exploration starts: asked for, none ran.
  o.method = PlannerOptions::Method::kNlp;
  o.restarts = 0;
  o.infeasible_restarts = 0;
  o.waypoints = 6;
  ArmPlan nlp = plan_trajectory(kin, s, theta, o);
  EXPECT_EQ(nlp.summary.restarts_run, 0);
  EXPECT_EQ(nlp.summary.exploration_starts_run, 0);
#endif
  // Two waypoints: nothing is optimised, nothing restarts.
  o = {};
  o.waypoints = 2;
  o.restarts = 3;
  EXPECT_EQ(plan_trajectory(kin, s, theta, o).summary.restarts_run, 0);
}

TEST(ArmDomain, PlanStatusIsThePlannerSummarysStatus) {
  // Starved of iterations the optimiser stops early; each plan's status says how it stopped.
  World w = bundled();
  ArmSpec spec;
  spec.planner.max_convexify_iterations = 1;
  spec.planner.max_penalty_iterations = 1;
  ArmDomain starved(spec);
  Rng rng(4);
  int poor = 0, total = 0;
  for (const auto& env : w.environments) {
    auto e = starved.parse_environment(env->to_json(), "copy");
    for (int i = 0; i < 4; ++i) {
      Plan p = e->plan(starved.proxy_space().sample(rng));
      const auto& summary = dynamic_cast<const ArmTrajectory&>(*p.trajectory).summary();
      switch (summary.status) {
        case PlannerSummary::Status::kConverged:
          EXPECT_EQ(p.status, PlanStatus::kLocallyOptimal);
          break;
        case PlannerSummary::Status::kIterationLimit:
          EXPECT_EQ(p.status, PlanStatus::kNotConverged);
          break;
        case PlannerSummary::Status::kInfeasible:
          EXPECT_EQ(p.status, PlanStatus::kInfeasible);
          EXPECT_GT(summary.max_violation, spec.planner.constraint_tolerance);
          break;
      }
      EXPECT_EQ(p.message.empty(), p.status == PlanStatus::kLocallyOptimal) << p.message;
      poor += p.status != PlanStatus::kLocallyOptimal;
      ++total;
    }
  }
  EXPECT_GT(poor, 0);  // else the starved planner showed nothing
  // With the default settings the bundled scenes' plans under the truth converge.
  Vector truth(4);
  truth << -0.8, -0.4, -0.6, -0.2;
  for (const auto& env : w.environments) EXPECT_EQ(env->plan(truth).status, PlanStatus::kLocallyOptimal) << env->name();
}

TEST(ArmPlanner, BadInputIsAnError) {
  JacoKinematics kin;
  World w = bundled();
  const Scene& s = dynamic_cast<const ArmEnvironment&>(*w.environments[0]).scene();
  PlannerOptions o;
  EXPECT_THROW((void)plan_trajectory(kin, s, Vector::Zero(3), o), InputError);
  Vector nan = Vector::Zero(4);
  nan[1] = NAN;
  EXPECT_THROW((void)plan_trajectory(kin, s, nan, o), InputError);
  o.waypoints = 1;
  EXPECT_THROW((void)plan_trajectory(kin, s, Vector::Zero(4), o), InputError);
  o = {};
  o.waypoints = 2;  // nothing to optimise: the segment itself
  ArmPlan p = plan_trajectory(kin, s, Vector::Zero(4), o);
  EXPECT_EQ(p.waypoints.size(), 2u);
}

TEST(ArmDomain, TablesAreIdenticalAcrossWorkerCounts) {
  // The default planner is thread-safe: 1 and 2 threads give the same tables. Six proxies,
  // under the sanitizers two (one per thread; support/sanitized.hpp).
  World w = bundled();
  EXPECT_TRUE(w.environments[0]->concurrent_planning());
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), test::full_or_sanitized(6, 2), 3);
  EnvironmentSet one;
  one.push_back(w.domain->parse_environment(w.environments[0]->to_json(), "copy"));
  auto a = build_tables(one, proxies, {1, false});
  auto b = build_tables(one, proxies, {2, false});
  EXPECT_EQ(tables_json(proxies, a), tables_json(proxies, b));
  // The table's fixed reward per trajectory is the environment's (the smoothness cost, < 0).
  for (int i = 0; i < a[0].num_distinct(); ++i) {
    EXPECT_EQ(a[0].fixed_reward[i], one[0]->fixed_reward(*a[0].trajectories[i]));
    EXPECT_LT(a[0].fixed_reward[i], 0.0);
  }
  // Loaded back, the trajectories' features are recomputed and match.
  auto [p2, t2] = parse_tables(tables_json(proxies, b), "tables.json", *w.domain, one);
  EXPECT_EQ(tables_json(p2, t2), tables_json(proxies, a));
}

TEST(ArmDomain, PlansFromAnotherTrajectoryThroughTheSeam) {
  // Environment::plan_from hands the planner an opaque trajectory of the same environment. From
  // a better plan (the best of 10 starts each optimised in full, planned by a domain with 9
  // restarts and no screening) a planner of the straight line alone (no via starts, no
  // screening: the default's screened starts already find most of those basins, docs/arm.md,
  // "Starts") must end at least as well as that plan, and from its own plan no worse than it:
  // a local optimiser started at a local optimum of the same objective stays in its basin.
  const auto one = make_domain({{"kind", "arm"}, {"planner", {{"via_starts", 0}, {"screen_iterations", 0}}}}, "one"),
             ten = make_domain({{"kind", "arm"}, {"planner", {{"restarts", 9}, {"screen_iterations", 0}}}}, "ten");
  Rng rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = test::full_or_sanitized(6, 1);
  int better = 0, compared = 0;
  for (int i = 0; i < n; ++i) {
    const auto env = one->random_environment(rng, "w" + std::to_string(i));
    const auto env_ten = ten->parse_environment(env->to_json(), "copy");  // the same scene, 10 starts
    Vector theta(4);
    for (int d = 0; d < 4; ++d) theta[d] = u(rng);
    const Plan plain = env->plan(theta), best10 = env_ten->plan(theta);
    const Plan warm = env->plan_from(theta, *best10.trajectory), again = env->plan_from(theta, *plain.trajectory);
    auto objective = [&](const Plan& p) { return -(reward(theta, p.features) + env->fixed_reward(*p.trajectory)); };
    if (plain.status == PlanStatus::kInfeasible || best10.status == PlanStatus::kInfeasible) continue;
    ++compared;
    EXPECT_NE(warm.status, PlanStatus::kInfeasible) << i;
    EXPECT_NE(again.status, PlanStatus::kInfeasible) << i;
    EXPECT_LE(objective(warm), objective(best10) + 1e-9) << i;
    EXPECT_LE(objective(again), objective(plain) + 1e-9) << i;
    better += objective(warm) < objective(plain) - 0.02;
  }
  EXPECT_GE(compared, test::full_or_sanitized(4, 1));
  EXPECT_GE(better, test::full_or_sanitized(1, 0));  // the line's basin is often worse (docs/benchmarks.md)
  // A trajectory of another shape is bad input naming the warm start.
  const auto env = one->random_environment(rng, "bad");
  const auto seven = make_domain({{"kind", "arm"}, {"planner", {{"waypoints", 7}}}}, "seven");
  const Plan short_plan = seven->parse_environment(env->to_json(), "copy")->plan(Vector::Zero(4));
  try {
    (void)env->plan_from(Vector::Zero(4), *short_plan.trajectory);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("start trajectory: expected 25 waypoints, got 7"), std::string::npos)
        << e.what();
  }
}

TEST(ArmDomain, FixedRewardIsTheSmoothnessThePlannerTradesAgainstTheWeights) {
  World w = bundled();
  Vector truth(4), scaled(4);
  truth << -0.8, -0.4, -0.6, -0.2;
  scaled = 1.25 * truth;  // stronger weights buy more θ*·φ with a less smooth path
  for (const auto& env : w.environments) {
    // The scaled plan starts from the truth's (plan_from), so that the two are compared in one
    // basin: the inequalities below hold for optima, not across a local optimiser's basins
    // (from the straight line alone the scaled plan had less θ*·φ in kitchen-beside-right).
    const Plan p = env->plan(truth), q = env->plan_from(scaled, *p.trajectory);
    const auto& summary = dynamic_cast<const ArmTrajectory&>(*p.trajectory).summary();
    // θ·φ + fixed reward is minus the planner's objective.
    EXPECT_NEAR(reward(truth, p.features) + env->fixed_reward(*p.trajectory), -summary.objective, 1e-9);
    EXPECT_LT(env->fixed_reward(*p.trajectory), 0.0);
    // Judged by θ*·φ alone the scaled plan wins; with the smoothness the truth's own plan does.
    EXPECT_GT(reward(truth, q.features), reward(truth, p.features)) << env->name();
    // ... to SCO's tolerance: the truth's plan stops where a step promises less than 1e-4, and
    // lost to the scaled plan by 3e-4 in two scenes.
    EXPECT_GT(reward(truth, p.features) + env->fixed_reward(*p.trajectory),
              reward(truth, q.features) + env->fixed_reward(*q.trajectory) - 1e-3)
        << env->name();
  }
  // So regret, which includes it, ranks the truth's plan first in these scenes.
  RegretReport r = evaluate_regret(w.environments, truth,
                                   {{"truth", [truth](const Environment& e) { return e.plan(truth); }},
                                    {"scaled", [scaled](const Environment& e) { return e.plan(scaled); }}},
                                   {2, false});
  EXPECT_EQ(r.reference_improved(), 0);
  EXPECT_EQ(r.regret.col(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(r.regret.col(1).minCoeff(), 0.0);
}

#if IRD_HAVE_IPOPT  // compared with Ipopt: only in builds with it (ird/config.hpp)
TEST(ArmDomain, IpoptMethodPlansOnOneThreadWithIdenticalTables) {
  World w = bundled();
  ArmSpec spec;
  spec.planner.method = PlannerOptions::Method::kNlp;
  ArmDomain nlp(spec);
  EnvironmentSet one;
  one.push_back(nlp.parse_environment(w.environments[0]->to_json(), "copy"));
  EXPECT_FALSE(one[0]->concurrent_planning());
  ProxySamples proxies = sample_proxies(nlp.proxy_space(), 4, 3);
  EXPECT_EQ(tables_json(proxies, build_tables(one, proxies, {1, false})),
            tables_json(proxies, build_tables(one, proxies, {2, false})));
}
#endif

TEST(ArmDomain, TheNlpMethodIsReadExactlyWhenIpoptIsBuiltIn) {
  // With Ipopt, `method: nlp` is read; without it, a clear error names the field and the fix.
  const json spec = {{"kind", "arm"}, {"planner", {{"method", "nlp"}}}};
  PlannerOptions nlp;
  nlp.method = PlannerOptions::Method::kNlp;
  std::string error;
  if (IRD_HAVE_IPOPT) {
    EXPECT_EQ(ArmDomain::parse_spec(spec, "spec.json").planner.method, PlannerOptions::Method::kNlp);
    EXPECT_TRUE(nlp.IsValid(&error)) << error;
  } else {
    try {
      (void)ArmDomain::parse_spec(spec, "spec.json");
      ADD_FAILURE() << "method nlp was accepted without Ipopt";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("spec.json: planner.method"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("needs Ipopt"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(nlp.IsValid(&error));
    EXPECT_NE(error.find("method"), std::string::npos) << error;
    JacoKinematics kin;
    const Scene& s = dynamic_cast<const ArmEnvironment&>(*bundled().environments[0]).scene();
    EXPECT_THROW((void)plan_trajectory(kin, s, Vector::Constant(4, -0.5), nlp), InputError);
  }
}

}  // namespace
}  // namespace ird::arm
