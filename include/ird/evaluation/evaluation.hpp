// Judging designed rewards: regret on test environments and feasible-set sizes.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ird/core/domain.hpp"
#include "ird/tables/proxy_table.hpp"

namespace ird {

/// A way of choosing a trajectory in a new environment (e.g. "plan with the posterior mean").
struct Policy {
  std::string name;
  std::function<Plan(const Environment&)> plan;
};

/// Rewards under θ* and regrets of policies on test environments. A trajectory's reward is
/// θ*·φ + Environment::fixed_reward (the arm's smoothness cost), what the planner maximises.
/// A local planner (the arm's) does not always find the optimum under θ*, and another policy's
/// plan may beat it, so regret is measured against the best feasible trajectory known for θ*
/// in each environment: the planner's optimum under θ*, or any policy's feasible plan in the
/// same evaluation if that is better. With an exact planner (the grid) the reference is the
/// planner's optimum and nothing changes.
/// An infeasible plan (one that violates the task's constraints) has no regret: its entry is
/// NaN, it is left out of mean() and sd(), and plan_counts counts it, so a policy that fails
/// is neither averaged in as if it had succeeded nor silently dropped (docs/algorithms.md,
/// "Infeasible plans").
struct RegretReport {
  std::vector<std::string> policies;
  Vector planned;    ///< per test environment: R(ξ*_θ*; θ*) of the planner's plan under θ* (NaN if infeasible)
  Vector reference;  ///< per test environment: max over the feasible plans (NaN if none is feasible)
  Matrix regret;  ///< test environments × policies: reference − R(ξ_plan; θ*), ≥ 0; NaN for an infeasible plan
  std::vector<std::vector<PlanStatus>> status;  ///< [test environment][policy]: how each plan went
  std::vector<PlanStatus> planned_status;       ///< per test environment: the planner's plan under θ*
  /// Mean regret per policy over the test environments where its plan is feasible (NaN if none).
  Vector mean() const;
  Vector sd() const;  ///< sample standard deviation per policy, over the same entries as mean()
  /// Per policy: how its plans went over the test environments.
  std::vector<PlanCounts> plan_counts() const;
  /// How the planner's own plans under θ* went.
  PlanCounts planned_counts() const;
  /// Test environments where some policy beat the planner's own plan under θ* (by > 1e-9).
  int reference_improved() const;
};

/// Mean of the finite entries of v (NaN when there are none).
double mean_of_finite(const Eigen::Ref<const Vector>& v);

/// Regret of each policy on each test environment against the true weights (in parallel,
/// identical for any thread count).
RegretReport evaluate_regret(const EnvironmentSet& tests, const Vector& truth, const std::vector<Policy>& policies,
                             const Execution& execution = {});

/// {"policies": [{"policy", "optimal", "locally_optimal", "not_converged", "infeasible"}...],
///  "planned": counts of the plans under θ*, "plans": [{"environment", "policy", "status"}] for
///  every plan that did not converge or is infeasible ("policy" null: the plan under θ*)}
///  (docs/formats.md). `rows` names each row of the report (a test environment).
json regret_status_json(const RegretReport& r, const std::vector<std::string>& rows);

/// Text lines naming policies with plans that did not converge or are infeasible (empty when
/// every plan converged).
std::string regret_status_note(const RegretReport& r);

struct FeasibleSets {
  std::vector<double> fraction;           ///< per environment: share of proxies whose optimum is ξ*_θ*
  double intersection = 0;                ///< share of proxies feasible in every environment
  std::vector<std::vector<bool>> member;  ///< [environment][proxy]
};

/// |F_ε(M, ξ*_θ*)| as a fraction of the proxy space, estimated from the tables' proxies (the
/// same proxies in every environment, so the intersection is exact on that sample); ε from
/// the domain.
FeasibleSets feasible_sets(const EnvironmentSet& envs, const std::vector<ProxyTable>& tables, const Vector& truth,
                           double epsilon);

}  // namespace ird
