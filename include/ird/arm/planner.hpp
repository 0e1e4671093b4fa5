// TrajOpt-style trajectory optimisation (Schulman et al. 2014) for the Jaco arm:
//   minimise  c_s Σ_t |q_{t+1} − q_t|² − θ·φ(ξ)
//   subject to joint limits, fixed endpoints, and clearance(link, object) ≥ margin.
// Sequential convex optimisation (the default): each step convexifies (smoothness exact,
// −θ·φ to second order with the constraints' curvature, projected to be convex; the clearance
// of every near check at every collision sub-step linearised), adds ℓ1 penalties
// μ·max(0, margin − clearance), and solves the convex QP inside a trust region with our
// block-tridiagonal interior point (block_qp.hpp); a second-order correction counters the ℓ1
// merit's Maratos effect; the trust region grows or shrinks with the ratio of true to predicted
// improvement; μ grows while constraints are violated. By default five starts (the straight
// line, two via starts, two noisy lines) are screened on a coarse trajectory, the best two
// race briefly on a finer one, and the winner is optimised in full. Thread-safe with the
// default QP solver.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ird/arm/features.hpp"
#include "ird/core/settings.hpp"

namespace ird::arm {

struct PlannerOptions {
  static constexpr const char* kSettingsName = "PlannerOptions";
  /// kSco: TrajOpt's sequential convex optimisation with a second-order model (above).
  /// kNlp: the whole non-convex problem handed to Ipopt at once (exact gradients,
  /// limited-memory Hessian); same objective and constraints. docs/arm.md compares them.
  /// kNlp needs a build with Ipopt (IRD_HAVE_IPOPT in ird/config.hpp); IsValid says so otherwise.
  enum class Method { kSco, kNlp };
  Method method = Method::kSco;    ///< measured 15–40× faster than kNlp at similar objectives (docs/arm.md)
  int waypoints = 25;              ///< T, including both fixed endpoints
  double smoothness_weight = 1.0;  ///< c_s
  double margin = 0.03;  ///< m: required clearance of every link from every object, the base and the other links
  /// K: the swept constraints hold at K equal sub-steps of every segment between waypoints
  /// (joint-space interpolation); a final dense check at kDenseSubsteps catches what lies between.
  int collision_substeps = 3;
  double constraint_tolerance = 1e-3;  ///< m: a violation below this counts as satisfied
  double initial_penalty = 10.0;       ///< μ at the start
  double penalty_growth = 10.0;        ///< μ ← μ·growth while constraints are violated
  /// Solver of SCO's convex subproblems: our block-tridiagonal interior point (thread-safe), or
  /// Ipopt on the identical QP (for comparisons; serialised by a process-wide mutex; only in
  /// builds with Ipopt, as kNlp).
  enum class QpSolver { kInteriorPoint, kIpopt };
  QpSolver qp_solver = QpSolver::kInteriorPoint;
  /// The interior point's relative tolerance on SCO's subproblems (BlockQpOptions::tolerance).
  double qp_tolerance = 1e-4;
  /// m: SCO linearises a (waypoint, capsule, object) pair only while its clearance is below
  /// margin + check_distance (TrajOpt's d_check); the merit still counts every pair.
  double check_distance = 0.1;
  int max_penalty_iterations = 5;
  int max_convexify_iterations = 100;
  double initial_trust = 0.2;   ///< rad: trust-region half-width per joint
  double min_trust = 1e-4;      ///< rad: stop shrinking below this
  double improve_ratio = 0.25;  ///< accept a step when true/predicted improvement exceeds this
  /// Ipopt's convergence tolerance for the whole-problem method: on 6 random scenes 1e-3 gave
  /// objectives within 1e-4 of those at 1e-6 in about half the time (docs/arm.md).
  double solver_tolerance = 1e-3;
  double tolerance =
      1e-4;          ///< stop when the model promises less merit improvement than this (TrajOpt's min_approx_improve)
  int restarts = 0;  ///< extra starts from perturbed straight lines; keep the best
  /// SCO only: extra starts from the straight line plus k (k = 1, 2, ...) times the
  /// smoothness-preconditioned reward gradient there; they find better local optima where the
  /// reward pulls far from the line, at about 2–3× the time each (docs/arm.md).
  int exploration_starts = 0;
  /// While the best plan is infeasible (a constraint violated or a collision between
  /// sub-steps), up to this many more starts from noisy straight lines (seeded).
  int infeasible_restarts = 4;
  /// SCO only: extra starts through "via" configurations, the k best end-effector points of a
  /// 10 cm workspace grid by the per-waypoint reward θ·φ(p) less a travel term, each solved by
  /// position IK: the start goes there, dwells and goes on to the goal (docs/arm.md, "Starts").
  int via_starts = 2;
  /// SCO only: with more own starts (the line, restarts, screen restarts, exploration and via
  /// starts) than screen_keep, each first gets screen_iterations convex subproblems on a coarse
  /// trajectory of screen_waypoints waypoints, and only the screen_keep best by merit are
  /// optimised in full (docs/arm.md, "Starts"). 0: every start is optimised in full.
  int screen_iterations = 8;
  int screen_waypoints = 5;
  int screen_keep = 2;
  /// SCO with screening only: extra starts from perturbed straight lines (restart_noise, their
  /// own seeded stream) that enter the screening with the others.
  int screen_restarts = 2;
  /// SCO with screening and screen_keep > 1: the kept starts first race for race_iterations
  /// convex subproblems at the first penalty on a trajectory of race_waypoints waypoints (at
  /// most waypoints), and only the one with the lowest merit goes on to a full optimisation
  /// (docs/arm.md, "Starts"). 0: every kept start is optimised in full.
  int race_iterations = 6;
  int race_waypoints = 13;
  /// Threads planning the starts (1: the calling thread). The plan is the same for any count:
  /// each start has its own workspace and the best is chosen by (feasible, objective, order).
  int start_threads = 1;
  double restart_noise = 0.3;  ///< rad: sd of the perturbation of interior waypoints
  std::uint64_t seed = 1;      ///< of the restarts' perturbations
  FeatureParams features;

  /// The field list (ird/core/settings.hpp): an arm domain's "planner" object. The feature
  /// scales (features.sigma_*) are listed here, flat, as the planner's.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(field("method", method)
                 .choices({{"sco", Method::kSco}, {"nlp", Method::kNlp}})
                 .doc("sco: sequential convex optimisation; nlp: the whole problem to Ipopt")
                 .why("sco measured 40× faster than nlp at 47 vs 48/50 converged, and thread-safe (arm.md, Planner)"));
    a->Visit(field("waypoints", waypoints)
                 .range(2, 1000)
                 .doc("T, waypoints including both fixed endpoints")
                 .why("23 free waypoints (161 variables), about 5 ms a plan (arm.md)"));
    a->Visit(field("smoothness_weight", smoothness_weight)
                 .above(0)
                 .doc("c_s, weight of Σ|q_{t+1} − q_t|²")
                 .why("the unit the feature weights in [−1, 1] trade against (not tuned)"));
    a->Visit(field("margin", margin)
                 .at_least(0)
                 .doc("m: required clearance of every link from every object, the base and the other links")
                 .why("3 cm of clearance from every object (not tuned)"));
    a->Visit(field("collision_substeps", collision_substeps)
                 .range(1, 100)
                 .doc("K: the swept constraints hold at K sub-steps of every segment between waypoints")
                 .why("with the final dense check at 40 sub-steps, 0 of 200 random scenes × weights collide (arm.md, "
                      "Continuous collision)"));
    a->Visit(field("constraint_tolerance", constraint_tolerance)
                 .above(0)
                 .doc("m: a violation below this counts as satisfied")
                 .why("1 mm, far below the margin (not tuned)"));
    a->Visit(field("initial_penalty", initial_penalty)
                 .above(0)
                 .doc("μ at the start (ℓ1 penalty of violations)")
                 .why("TrajOpt's initial_merit_error_coeff"));
    a->Visit(field("penalty_growth", penalty_growth)
                 .above(1)
                 .doc("μ ← μ·growth while constraints are violated")
                 .why("TrajOpt's merit_coeff_increase_ratio"));
    a->Visit(
        field("qp_solver", qp_solver)
            .choices({{"interior_point", QpSolver::kInteriorPoint}, {"ipopt", QpSolver::kIpopt}})
            .doc("solver of SCO's convex subproblems")
            .why("our block-tridiagonal interior point: 140× faster than Ipopt on identical QPs, equal objectives"));
    a->Visit(field("qp_tolerance", qp_tolerance)
                 .above(0)
                 .below(1)
                 .doc("relative tolerance of the interior point on SCO's subproblems")
                 .why("1e-4: on the 50-problem starts survey the same plans as at 1e-9 within 0.02 in every problem "
                      "but faster (arm.md, Starts)"));
    a->Visit(field("check_distance", check_distance)
                 .at_least(0)
                 .doc("m: SCO linearises a (waypoint, capsule, object) pair while its clearance is below margin + this")
                 .why("TrajOpt's d_check; farther pairs rarely become violated within one step"));
    a->Visit(field("max_penalty_iterations", max_penalty_iterations)
                 .range(1, 100)
                 .doc("penalty increases before giving up")
                 .why("TrajOpt's max_merit_coeff_increases: μ reaches 10⁵ × its start"));
    a->Visit(field("max_convexify_iterations", max_convexify_iterations)
                 .range(1, 100000)
                 .doc("convex subproblems per penalty value")
                 .why("with 40, 2 of the 50 survey plans stopped at the limit; with 100 none, the median time the same "
                      "(arm.md, Starts)"));
    a->Visit(field("initial_trust", initial_trust)
                 .above(0)
                 .doc("rad: trust-region half-width per joint at the start")
                 .why("about 11° per joint; the trust region then adapts (not tuned)"));
    a->Visit(field("min_trust", min_trust)
                 .above(0)
                 .doc("rad: stop shrinking the trust region below this")
                 .why("TrajOpt's min_trust_box_size"));
    a->Visit(field("improve_ratio", improve_ratio)
                 .above(0)
                 .below(1)
                 .doc("accept a step when true/predicted improvement exceeds this")
                 .why("TrajOpt's improve_ratio_threshold"));
    a->Visit(field("solver_tolerance", solver_tolerance)
                 .above(0)
                 .doc("Ipopt's tolerance for the nlp method")
                 .why("on 6 random scenes 1e-3 gave objectives within 1e-4 of those at 1e-6 in about half the time "
                      "(arm.md)"));
    a->Visit(field("tolerance", tolerance)
                 .above(0)
                 .doc("stop when the model promises less merit improvement than this")
                 .why("TrajOpt's min_approx_improve"));
    a->Visit(field("restarts", restarts)
                 .range(0, 1000)
                 .doc("extra starts from perturbed straight lines; the best is kept")
                 .why("one start by default: each restart costs a whole plan"));
    a->Visit(field("exploration_starts", exploration_starts)
                 .range(0, 10)
                 .doc("SCO: extra starts along the reward gradient from the straight line")
                 .why("off: better optima where the reward pulls far from the line, but a 1,000-plan table took 93 s "
                      "instead of 13 s"));
    a->Visit(field("infeasible_restarts", infeasible_restarts)
                 .range(0, 100)
                 .doc("while the best plan is infeasible, up to this many more starts from noisy straight lines")
                 .why("without them 5 of 50 survey plans stayed stuck inside the vase, with them 0; they cost nothing "
                      "when the first start is feasible"));
    a->Visit(
        field("via_starts", via_starts)
            .range(0, 10)
            .doc("SCO: extra starts through the best end-effector points by the per-waypoint reward, solved by IK")
            .why("2, with the screening and race: 46 of 50 survey problems within 0.02 of the best of 20 starts on "
                 "seeds 5 and 6 (36 and 32 with the line alone); 3: 181 of 200 on four seeds against 180, at 1.1x the "
                 "time (arm.md, Starts)"));
    a->Visit(
        field("screen_iterations", screen_iterations)
            .range(0, 1000)
            .doc("SCO: convex subproblems per start on a coarse trajectory before only the best go on (0: off)")
            .why("8: with the race and 3 via starts, 181 of 200 problems on four survey seeds within 0.02 against 180 "
                 "with 10, and cheaper (arm.md, Starts)"));
    a->Visit(
        field("screen_waypoints", screen_waypoints)
            .range(3, 1000)
            .doc("waypoints of the screening's coarse trajectory (at most waypoints)")
            .why("5: six full segments per coarse one; with the race and 3 via starts, 181 of 200 problems on four "
                 "survey seeds within 0.02 against 182 with 7, at 0.9x the time (arm.md, Starts)"));
    a->Visit(
        field("screen_keep", screen_keep)
            .range(1, 100)
            .doc("starts the screening passes on to a full optimisation")
            .why(
                "2, raced before one goes on in full: 180 of 200 problems on four survey seeds within 0.02 against 169 "
                "with the former default (keep 1 of 7 waypoints after 10 iterations), at the same time (arm.md, "
                "Starts)"));
    a->Visit(field("screen_restarts", screen_restarts)
                 .range(0, 1000)
                 .doc("SCO with screening: extra starts from perturbed straight lines, screened with the others")
                 .why("2: with the via starts and one kept start they found the best basin in 44 of 50 survey "
                      "problems, with 4 in 45 at 1.2x the time (measured before the race; arm.md, Starts)"));
    a->Visit(field("race_iterations", race_iterations)
                 .range(0, 1000)
                 .doc("SCO: with screen_keep > 1, convex subproblems of each kept start on race_waypoints waypoints "
                      "before only the best goes on in full (0: every kept start in full)")
                 .why("6: as good as 8 on four survey seeds (180 of 200 each, 3 via starts) and cheaper; both kept "
                      "starts in full (0): 181 of 200 "
                      "at 1.6x the time (arm.md, Starts)"));
    a->Visit(
        field("race_waypoints", race_waypoints)
            .range(3, 1000)
            .doc("waypoints of the race's trajectory (at most waypoints)")
            .why("13: two full segments per race one; on four survey seeds 181 of 200 within 0.02 against 178 with 9 "
                 "(3 via starts; arm.md, Starts)"));
    a->Visit(field("start_threads", start_threads)
                 .range(1, 64)
                 .doc("threads planning one plan's starts; the plan is the same for any count")
                 .why("1: tables and studies already plan in parallel, one plan per thread"));
    a->Visit(field("restart_noise", restart_noise)
                 .at_least(0)
                 .doc("rad: sd of the restarts' perturbation of interior waypoints")
                 .why("used only with restarts (not tuned)"));
    a->Visit(field("seed", seed).doc("seed of the restarts' perturbations").why("reproducible"));
    a->Visit(field("sigma_head", features.sigma_head)
                 .above(0)
                 .doc("m: length scale of the head feature")
                 .why("felt from an arm's reach away; with 0.3 its range over a scene's plans was a tenth of the "
                      "others' (arm.md, Features)"));
    a->Visit(field("sigma_torso", features.sigma_torso)
                 .above(0)
                 .doc("m: length scale of the torso feature")
                 .why("felt within about a forearm's length; the head, more sensitive, from farther (not tuned)"));
    a->Visit(field("sigma_vase", features.sigma_vase)
                 .above(0)
                 .doc("m: length scale of the vase feature")
                 .why("the vase matters only when the hand passes close"));
    a->Visit(field("sigma_table", features.sigma_table)
                 .above(0)
                 .doc("m: length scale of the table feature, 1 − exp(−d²/2σ²) of the distance d to the table")
                 .why("bounded like the RBFs, its range over plans comparable to theirs (arm.md, Features)"));
  }

  /// False (with a message naming the field) on invalid settings.
  bool IsValid(std::string* error) const;
};

/// Sub-steps per segment of the final dense collision check of every plan.
inline constexpr int kDenseSubsteps = 40;

struct PlannerSummary {
  enum class Status { kConverged, kIterationLimit, kInfeasible };
  Status status = Status::kIterationLimit;
  int iterations = 0;    ///< convex subproblems solved
  double objective = 0;  ///< c_s·smoothness − θ·φ at the result
  double max_violation =
      0;  ///< m: max(0, margin − clearance) over the swept constraints (segments × sub-steps × checks)
  double min_swept_clearance = 0;  ///< m: smallest clearance of the dense check (negative: a collision)
  double seconds = 0;
  int restarts_run = 0;            ///< perturbed restarts and rescue starts that ran
  int exploration_starts_run = 0;  ///< exploration starts that ran (SCO only: 0 for kNlp whatever was asked)
  int via_starts_run = 0;          ///< via starts that ran (SCO only; fewer than asked where IK found fewer points)
  int best_start = 0;              ///< which start gave the plan: 0 the straight line, then in order of the others
  int screen_iterations = 0;       ///< convex subproblems of the screening (also counted in iterations)
  int screen_restarts_run = 0;     ///< screen restarts that ran (0 without screening)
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
                                      const PlannerOptions& options,
                                      const std::vector<std::vector<Config>>& warm_starts);
/// The local optimum reached from one initial trajectory alone (T waypoints; its endpoints are
/// replaced by the scene's): none of the options' own starts and no rescue starts, but the same
/// optimisation, repair and checks as every start of plan_trajectory. It may be worse than
/// plan_trajectory's plan; shared plans keep the better (docs/algorithms.md, "Shared plans").
[[nodiscard]] ArmPlan refine_trajectory(const JacoKinematics& kin, const Scene& scene, const Vector& theta,
                                        const PlannerOptions& options, const std::vector<Config>& start);

/// φ(ξ) and the smallest clearance of a given trajectory (for checks and tests).
FeatureVec trajectory_features(const JacoKinematics& kin, const Scene& scene, const FeatureParams& params,
                               const std::vector<Config>& waypoints);
double min_clearance(const JacoKinematics& kin, const Scene& scene, const std::vector<Config>& waypoints,
                     Object* which = nullptr);

}  // namespace ird::arm
