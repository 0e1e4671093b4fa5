// The seam between domains and inference. A domain plans an optimal trajectory for weights θ
// in one of its environments and reports the trajectory's features φ(ξ). Everything past this
// header (proxy tables, inference, regret, feasible sets) sees only feature vectors, opaque
// trajectories, and trajectory distances, never grid cells or joint angles.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ird/core/common.hpp"

namespace ird {

/// A planned trajectory ξ, opaque to inference.
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// Canonical bytes identifying the trajectory: equal keys mean identical trajectories.
  /// Proxy tables deduplicate on it.
  virtual const std::string& key() const = 0;
  /// Domain-specific JSON (a grid path, waypoints) for files and visualisation.
  virtual json to_json() const = 0;
};

/// How a planner call went. Only invalid θ throws; everything else is one of these.
enum class PlanStatus {
  kOptimal,         ///< a global optimum (an exact planner: the grid's Dijkstra)
  kLocallyOptimal,  ///< a local optimum satisfying every constraint (the arm's optimiser converged)
  kNotConverged,    ///< constraints satisfied, stopped by an iteration limit before converging
  kInfeasible,      ///< no trajectory satisfies the task's constraints (see Plan::trajectory)
};
/// "optimal", "locally_optimal", "not_converged", "infeasible" (the names in files).
const char* plan_status_name(PlanStatus s);
/// Inverse of plan_status_name; throws InputError naming `where` on an unknown name.
PlanStatus parse_plan_status(const std::string& name, const std::string& where);

/// Result of one planner call: ξ*_θ, φ(ξ*_θ), and how the call went (Drake's MathematicalProgramResult).
struct [[nodiscard]] Plan {
  /// The trajectory; for kInfeasible the least-violating one found, or null when the task has
  /// no trajectory at all (a grid goal walled off from the start).
  std::shared_ptr<const Trajectory> trajectory;
  Vector features;  ///< size k, in the domain's feature order (zeros without a trajectory)
  PlanStatus status = PlanStatus::kOptimal;
  std::string message;  ///< why, when the status is not kOptimal or kLocallyOptimal; else empty

  /// True unless kInfeasible: the trajectory does what the task asks (maybe not optimally).
  bool feasible() const { return status != PlanStatus::kInfeasible; }
};

/// Tally of plan statuses (per environment in tables, per policy in regret, per Run).
struct PlanCounts {
  int optimal = 0, locally_optimal = 0, not_converged = 0, infeasible = 0;
  void add(PlanStatus s, int n = 1);
  int total() const { return optimal + locally_optimal + not_converged + infeasible; }
  /// True when no plan was not converged or infeasible.
  bool all_converged() const { return not_converged == 0 && infeasible == 0; }
  PlanCounts& operator+=(const PlanCounts& o);
  bool operator==(const PlanCounts&) const = default;
  /// {"optimal", "locally_optimal", "not_converged", "infeasible"}: counts (docs/formats.md).
  json to_json() const;
  /// "2 of 30 plans not converged, 1 infeasible" (empty when all_converged()).
  std::string brief() const;
};

/// Reusable scratch memory of a planner (Pinocchio's Data to the Environment's Model): made by
/// Environment::make_workspace(), used by one thread at a time, so a warm planner call
/// allocates nothing in its search.
class PlannerWorkspace {
 public:
  virtual ~PlannerWorkspace() = default;
};

/// One environment M of a domain. Implementations are immutable after construction, so plan()
/// may be called from several threads at once.
class Environment {
 public:
  virtual ~Environment() = default;
  /// Name shown in tables and files.
  virtual const std::string& name() const = 0;
  /// Optimal trajectory under reward θ·φ, with how the planner fared (Plan::status; an
  /// unreachable goal is kInfeasible). θ has k entries inside the domain's proxy space (throws
  /// InputError otherwise: the only error). `workspace`: from make_workspace() of an
  /// environment of the same domain, not used by another thread meanwhile; nullptr: the call
  /// makes its own (slower in loops).
  virtual Plan plan(const Vector& theta, PlannerWorkspace* workspace = nullptr) const = 0;
  /// The plan a local planner reaches from `start` alone (a trajectory of this environment,
  /// e.g. another proxy's plan, opaque to the caller), with the same statuses as plan(). It may
  /// be worse than plan(θ): callers keep the better (shared plans, docs/algorithms.md). Throws
  /// InputError for a start of another domain or shape. Default: plan(θ) (planners that find
  /// the optimum whatever the start, e.g. the grid's).
  virtual Plan plan_from(const Vector& theta, const Trajectory& start, PlannerWorkspace* workspace = nullptr) const {
    (void)start;
    return plan(theta, workspace);
  }
  /// Scratch memory for plan() on one thread; nullptr when the planner needs none.
  virtual std::unique_ptr<PlannerWorkspace> make_workspace() const { return nullptr; }
  /// φ of a trajectory of this environment (e.g. one read back from a file).
  virtual Vector features(const Trajectory& t) const = 0;
  /// Distance between two trajectories of this environment (0 for identical ones).
  virtual double distance(const Trajectory& a, const Trajectory& b) const = 0;
  /// Reads a trajectory written by Trajectory::to_json; `where` names it in errors.
  virtual std::shared_ptr<const Trajectory> parse_trajectory(const json& j, const std::string& where) const = 0;
  /// The part of a trajectory's reward that is not under design and that plan() optimises
  /// besides θ·φ (the arm's smoothness cost −c_s·Σ|q_{t+1} − q_t|²; 0 for the grid). Regret
  /// judges trajectories by θ*·φ + fixed_reward, the objective the planner maximises.
  virtual double fixed_reward(const Trajectory&) const { return 0.0; }
  /// False when plan() gains nothing from several threads (a solver serialised by a global
  /// lock, e.g. Ipopt's MUMPS); tables and regret then plan on the calling thread only.
  virtual bool concurrent_planning() const { return true; }
  /// Which features occur here (the paper varies how many are present); empty: all of them.
  virtual std::vector<bool> features_present() const { return {}; }
  /// The environment in the domain's JSON format (round-trips through Domain::parse_environment).
  virtual json to_json() const = 0;
};

/// A family of environments sharing features and a proxy space.
class Domain {
 public:
  virtual ~Domain() = default;
  /// Short identifier written in files ("grid", "arm").
  virtual std::string kind() const = 0;
  /// Names of the k features, in order.
  virtual const std::vector<std::string>& feature_names() const = 0;
  int num_features() const { return static_cast<int>(feature_names().size()); }
  /// The box of weights where planning is well-defined; proxies are drawn from it.
  virtual const Box& proxy_space() const = 0;
  /// ε of the feasible set: trajectories within this distance count as the same behaviour
  /// (0 for discrete domains).
  virtual double feasible_epsilon() const = 0;
  /// A random environment for test sets, drawn with `rng`; `name` is its name.
  virtual std::unique_ptr<Environment> random_environment(Rng& rng, const std::string& name) const = 0;
  /// Reads one environment; `where` (file and JSON path) is named in errors.
  virtual std::unique_ptr<Environment> parse_environment(const json& j, const std::string& where) const = 0;
  /// The domain's own settings as JSON (round-trips through make_domain).
  virtual json to_json() const = 0;
  /// to_json without the settings that only say how plans are searched for (starts, iteration
  /// limits, trust regions): what defines the problem (features, constraints, objective, proxy
  /// space, ε). A study's regret reference may plan with another domain only if this is equal.
  /// Default: every setting (an exact planner has nothing to search harder with).
  virtual json problem_json() const { return to_json(); }
};

using EnvironmentSet = std::vector<std::unique_ptr<Environment>>;

/// Reward θ·φ(ξ) of planned features.
inline double reward(const Vector& theta, const Vector& features) { return theta.dot(features); }

}  // namespace ird
