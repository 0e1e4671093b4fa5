// TrajOpt-style trajectory optimisation (Schulman et al. 2014) for the Jaco arm:
//   minimise  c_s Σ_t |q_{t+1} − q_t|² − θ·φ(ξ)
//   subject to joint limits, fixed endpoints, and clearance(link, object) ≥ margin.
// Sequential convex optimisation (the default): each step convexifies (smoothness exact,
// −θ·φ to second order with the constraints' curvature, projected to be convex; the clearances
// of near (waypoint, capsule, object) pairs linearised), adds ℓ1 penalties
// μ·max(0, margin − clearance), and solves the convex QP inside a trust region with our
// block-tridiagonal interior point (block_qp.hpp); a second-order correction counters the ℓ1
// merit's Maratos effect; the trust region grows or shrinks with the ratio of true to predicted
// improvement; μ grows while constraints are violated. Thread-safe with the default QP solver.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ird/arm/features.hpp"

namespace ird::arm {

struct PlannerOptions {
  /// kSco: TrajOpt's sequential convex optimisation with a second-order model (above).
  /// kNlp: the whole non-convex problem handed to Ipopt at once (exact gradients,
  /// limited-memory Hessian); same objective and constraints. docs/arm.md compares them.
  /// kNlp needs a build with Ipopt (IRD_HAVE_IPOPT in ird/config.hpp); IsValid says so otherwise.
  enum class Method { kSco, kNlp };
  Method method = Method::kSco;  ///< measured 15–40× faster than kNlp at similar objectives (docs/arm.md)
  int waypoints = 25;                 ///< T, including both fixed endpoints
  double smoothness_weight = 1.0;     ///< c_s
  double margin = 0.03;               ///< m: required clearance of every link from every object, the base and the other links
  /// K: the swept constraints hold at K equal sub-steps of every segment between waypoints
  /// (joint-space interpolation); a final dense check at kDenseSubsteps catches what lies between.
  int collision_substeps = 3;
  double constraint_tolerance = 1e-3; ///< m: a violation below this counts as satisfied
  double initial_penalty = 10.0;      ///< μ at the start
  double penalty_growth = 10.0;       ///< μ ← μ·growth while constraints are violated
  /// Solver of SCO's convex subproblems: our block-tridiagonal interior point (thread-safe), or
  /// Ipopt on the identical QP (for comparisons; serialised by a process-wide mutex; only in
  /// builds with Ipopt, as kNlp).
  enum class QpSolver { kInteriorPoint, kIpopt };
  QpSolver qp_solver = QpSolver::kInteriorPoint;
  /// m: SCO linearises a (waypoint, capsule, object) pair only while its clearance is below
  /// margin + check_distance (TrajOpt's d_check); the merit still counts every pair.
  double check_distance = 0.1;
  int max_penalty_iterations = 5;
  int max_convexify_iterations = 40;
  double initial_trust = 0.2;         ///< rad: trust-region half-width per joint
  double min_trust = 1e-4;            ///< rad: stop shrinking below this
  double improve_ratio = 0.25;        ///< accept a step when true/predicted improvement exceeds this
  /// Ipopt's convergence tolerance for the whole-problem method: on 6 random scenes 1e-3 gave
  /// objectives within 1e-4 of those at 1e-6 in about half the time (docs/arm.md).
  double solver_tolerance = 1e-3;
  double tolerance = 1e-4;            ///< stop when the model promises less merit improvement than this (TrajOpt's min_approx_improve)
  int restarts = 0;                   ///< extra starts from perturbed straight lines; keep the best
  /// SCO only: extra starts from the straight line plus k (k = 1, 2, ...) times the
  /// smoothness-preconditioned reward gradient there; they find better local optima where the
  /// reward pulls far from the line, at about 2–3× the time each (docs/arm.md).
  int exploration_starts = 0;
  /// While the best plan is infeasible (a constraint violated or a collision between
  /// sub-steps), up to this many more starts from noisy straight lines (seeded).
  int infeasible_restarts = 4;
  double restart_noise = 0.3;         ///< rad: sd of the perturbation of interior waypoints
  std::uint64_t seed = 1;             ///< of the restarts' perturbations
  FeatureParams features;

  bool IsValid(std::string* error) const;
};

/// Sub-steps per segment of the final dense collision check of every plan.
inline constexpr int kDenseSubsteps = 40;

struct PlannerSummary {
  enum class Status { kConverged, kIterationLimit, kInfeasible };
  Status status = Status::kIterationLimit;
  int iterations = 0;          ///< convex subproblems solved
  double objective = 0;        ///< c_s·smoothness − θ·φ at the result
  double max_violation = 0;    ///< m: max(0, margin − clearance) over the swept constraints (segments × sub-steps × checks)
  double min_swept_clearance = 0;  ///< m: smallest clearance of the dense check (negative: a collision)
  double seconds = 0;
  int restarts_run = 0;        ///< restarts plus the rescue starts that were needed
  std::string message;
  static const char* status_name(Status s);
};

struct ArmPlan {
  std::vector<Config> waypoints;  ///< T configurations, start to goal
  FeatureVec features;            ///< φ(ξ), summed over waypoints
  PlannerSummary summary;
};

/// Plans from scene.start to scene.goal under weights θ (4 entries, feature order). Throws
/// InputError on invalid options or θ of the wrong size; a poor result is a status.
[[nodiscard]] ArmPlan plan_trajectory(const JacoKinematics& kin, const Scene& scene, const Vector& theta,
                                      const PlannerOptions& options);
/// The same with warm starts: initial trajectories (T waypoints each; their endpoints are
/// replaced by the scene's) tried after the options' own starts, keeping the best of all.
[[nodiscard]] ArmPlan plan_trajectory(const JacoKinematics& kin, const Scene& scene, const Vector& theta,
                                      const PlannerOptions& options, const std::vector<std::vector<Config>>& warm_starts);

/// φ(ξ) and the smallest clearance of a given trajectory (for checks and tests).
FeatureVec trajectory_features(const JacoKinematics& kin, const Scene& scene, const FeatureParams& params,
                               const std::vector<Config>& waypoints);
double min_clearance(const JacoKinematics& kin, const Scene& scene, const std::vector<Config>& waypoints,
                     Object* which = nullptr);

}  // namespace ird::arm
