// Judging designed rewards: regret on test environments and feasible-set sizes.
#pragma once

#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "ird/core/domain.hpp"
#include "ird/tables/proxy_table.hpp"

namespace ird {

/// A way of choosing a trajectory in a new environment (e.g. "plan with the posterior mean").
struct Policy {
  std::string name;
  std::function<Plan(const Environment&)> plan;
  /// Size k when the policy is plain planning with these fixed weights (its plans may then be
  /// shared through a PolicyPlanCache); empty otherwise (e.g. risk-averse planning).
  Vector weights = {};
};

/// What regret needs of a plan, kept per (test environment, weights) so that evaluations of a
/// study that plan with the same weights in the same environment plan once. Thread-safe. A
/// planner is deterministic for the same input, so a hit returns what planning would.
class PolicyPlanCache {
 public:
  struct Entry {
    PlanStatus status = PlanStatus::kOptimal;
    Vector features;          ///< φ of the plan
    double fixed_reward = 0;  ///< Environment::fixed_reward of its trajectory (0 without one)
    bool has_trajectory = false;
  };
  /// The entry of `env` planned with `weights`: from the cache, or planned now and kept.
  Entry plan(const Environment& env, const Vector& weights);
  long hits() const;
  long misses() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<const Environment*, std::string>, Entry> entries_;
  long hits_ = 0, misses_ = 0;
};

/// The regret reference of each test environment under θ*, planned once and shared by every
/// evaluation (a study's designers and cells). `best` is the better of the planner's own plan
/// under θ* and, when given, a plan by a planner that searches harder (more starts), judged in
/// the test environment itself.
struct RegretReference {
  Vector planned;                           ///< R(ξ; θ*) of the planner's own plan under θ* (NaN if infeasible)
  std::vector<PlanStatus> planned_status;   ///< of those plans
  Vector searched;                          ///< R of the harder search's plan (NaN: none, or infeasible)
  std::vector<PlanStatus> searched_status;  ///< of those plans (kInfeasible where none was given)
  Vector best;                              ///< max of planned and searched (NaN if neither is feasible)
  /// Mean over the test environments of best − planned where both are finite: the regret of
  /// planning with θ* itself, the floor the planner's local optima set under every policy.
  double planner_gap() const;
  /// Test environments where the harder search beat the planner's own plan by more than 1e-9.
  int improved() const;
};

/// Plans the reference: θ* in every test environment, and, if `searched` is not null, in its
/// environments too (the same environments, in the same order, e.g. read back in a domain whose
/// planner tries more starts); each searched plan's trajectory is judged by the test
/// environment's features and fixed reward. In parallel, identical for any thread count.
RegretReference regret_reference(const EnvironmentSet& tests, const Vector& truth, const EnvironmentSet* searched,
                                 const Execution& execution = {});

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
  /// Per test environment: the reference before this evaluation's policies were compared with
  /// it (the planner's plan under θ*, or a given RegretReference's best).
  Vector base;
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
  /// Test environments where some policy's plan beat `base` (by > 1e-9): with a shared
  /// RegretReference, how often it was not the best plan known.
  int base_beaten() const;
};

/// Mean of the finite entries of v (NaN when there are none).
double mean_of_finite(const Eigen::Ref<const Vector>& v);

/// Regret of each policy on each test environment against the true weights (in parallel,
/// identical for any thread count). `reference`: planned once by regret_reference for these
/// tests and θ* (nullptr: the planner's plan under θ* is planned here); the reference of each
/// environment is then the larger of it and every feasible plan compared, so regret ≥ 0.
/// `cache`: policies with weights plan through it (nullptr: every plan is planned).
RegretReport evaluate_regret(const EnvironmentSet& tests, const Vector& truth, const std::vector<Policy>& policies,
                             const Execution& execution = {}, const RegretReference* reference = nullptr,
                             PolicyPlanCache* cache = nullptr);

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
