// The arm's default planner (`method: sco`): TrajOpt's sequential convex optimisation with
// continuous collision constraints, the restarts around it and the dense check after it. One
// file of ~570 lines, over the tree's ~500, because the convex model (ScoModel), its trust-region
// loop (optimise_sco) and plan_trajectory's restarts share the model's row layout; the waypoint
// problem and the Ipopt method live in waypoint_problem.hpp and nlp_planner.cpp.
#include "ird/arm/planner.hpp"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "ird/arm/block_qp.hpp"
#include "ird/arm/collision.hpp"
#include "ird/arm/scene_io.hpp"
#include "ird/config.hpp"
#include "ird/core/parallel.hpp"

#include "waypoint_problem.hpp"

namespace ird::arm {

#if !IRD_HAVE_IPOPT
// Built without Ipopt: PlannerOptions::IsValid rejects kNlp, so no plan gets here.
detail::Attempt detail::optimise_nlp(Problem&, const JacoKinematics&, const VectorXd&) {
  throw std::logic_error("arm planner: method nlp needs Ipopt (IRD_WITH_IPOPT)");
}
#endif

bool PlannerOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* m) {
    if (error) *error = m;
    return false;
  };
  std::string field_error;
  if (!check_fields(*this, &field_error)) return fail(field_error.c_str());
  if (!(initial_trust > min_trust)) return fail("initial_trust: expected > min_trust");
  if (!IRD_HAVE_IPOPT && method == Method::kNlp)
    return fail("method: \"nlp\" needs Ipopt, and this ird was built without it (IRD_WITH_IPOPT); use \"sco\"");
  if (!IRD_HAVE_IPOPT && qp_solver == QpSolver::kIpopt)
    return fail("qp_solver: \"ipopt\" needs Ipopt, and this ird was built without it (IRD_WITH_IPOPT)");
  return true;
}

const char* PlannerSummary::status_name(Status s) {
  switch (s) {
    case Status::kConverged:
      return "converged";
    case Status::kIterationLimit:
      return "iteration_limit";
    case Status::kInfeasible:
      return "infeasible";
  }
  return "?";
}

namespace {

using detail::Attempt;
using detail::Evaluation;
using detail::optimise_nlp;
using detail::Problem;
using Eigen::VectorXd;

// Sequential convex optimisation (TrajOpt) with a second-order convex model and continuous
// collision constraints. The arm moves between waypoints by linear interpolation in joint
// space; a (segment, check) pair is a constraint row (collision.hpp's checks: objects, base,
// self), violated when the smallest clearance of that check over the segment's sub-steps
// s = j/K falls below its target. Merit and model penalise every sub-step j = 0..K−1 of a
// segment on its own (the segment's end waypoint is the next segment's sub-step 0): the
// clearance at q(s) = (1 − s) q_t + s q_{t+1} is linearised there, its gradient shared
// (1 − s) : s between the two waypoints. Linearising only the minimising sub-step (a kink
// wherever two sub-steps are nearly as close) made the model's promise fail at every trust-region
// size: on the 50-problem starts survey the trust region collapsed to ~1e-4 rad and the plans
// stalled in poor basins (docs/arm.md, "Starts"). Only pairs closer than margin + check_distance
// enter a subproblem (TrajOpt's d_check).
struct PairEvaluation {
  double smooth = 0;               // Σ |q_{t+1} − q_t|²
  FeatureVec phi;                  // Σ_t φ(q_t)
  double reward = 0;               // θ·φ
  VectorXd reward_grad;            // d(θ·φ)/dx
  std::vector<Block> reward_curv;  // per interior waypoint: PSD part of the Lagrangian's curvature
  std::vector<double> clearance;   // per row (segment · checks + check): smallest over the sub-steps
  std::vector<double>
      sample;  // per (sub-step u = t·K + j, check c) at u·C + c: clearance (beyond the check distance, a lower bound)
  std::vector<Config> sample_grad;  // per (u, c) within the check distance (with `model`): ∇_q clearance there
  double violation_sum = 0;         // Σ over rows and their sub-steps j < K of max(0, target − clearance)
  double max_violation = 0;
  int worst_row = -1;  // the row of max_violation
};

class ScoModel {
 public:
  ScoModel(const Problem& p, const JacoKinematics& kin, const Scene& scene, const Vector& theta)
      : p_(p),
        kin_(kin),
        scene_(scene),
        theta_(theta),
        o_(p.options()),
        interior_(p.options().waypoints - 2),
        checks_(collision_checks()),
        C_(static_cast<int>(checks_.size())),
        K_(p.options().collision_substeps) {
    // The fixed endpoints' own clearances: rows of the first and last segment ask no more than
    // the endpoint has (a scene's start may be nearer an object than the margin).
    KinematicsData d;
    start_clear_.resize(C_), goal_clear_.resize(C_);
    kin_.forward(scene_.start, d);
    for (int c = 0; c < C_; ++c) start_clear_[c] = check_clearance(kin_, d, scene_, checks_[c], nullptr, jac_);
    kin_.forward(scene_.goal, d);
    for (int c = 0; c < C_; ++c) goal_clear_[c] = check_clearance(kin_, d, scene_, checks_[c], nullptr, jac_);
  }

  int segments() const { return o_.waypoints - 1; }
  int checks() const { return C_; }
  const CollisionCheck& check(int c) const { return checks_[c]; }

  // The clearance a row must keep: the margin, or less next to a fixed endpoint that has less.
  double target(std::size_t k) const {
    const int t = static_cast<int>(k) / C_, c = static_cast<int>(k) % C_;
    double b = o_.margin;
    if (t == 0) b = std::min(b, start_clear_[c]);
    if (t == segments() - 1) b = std::min(b, goal_clear_[c]);
    return b;
  }

  // Values at x; with `model`, also the gradients of the reward and of the rows within the
  // check distance, and the reward's convexified curvature.
  void evaluate(const VectorXd& x, bool model, const std::vector<double>* multipliers, PairEvaluation& e) {
    const int T = o_.waypoints, S = segments();
    e.smooth = 0;
    for (int t = 0; t + 1 < T; ++t) e.smooth += (p_.waypoint(x, t + 1) - p_.waypoint(x, t)).squaredNorm();
    e.phi.setZero();
    if (model) {
      e.reward_grad.setZero(interior_ * kDof);
      e.reward_curv.resize(interior_);
    }
    FeatureVec phi;
    FeatureJacobian dphi;
    for (int t = 0; t < T; ++t) {
      kin_.forward(p_.waypoint(x, t), data_);
      const bool interior = t > 0 && t < T - 1;
      waypoint_features(kin_, scene_, o_.features, data_, phi, model && interior ? &dphi : nullptr);
      e.phi += phi;
      if (model && interior) e.reward_grad.segment<kDof>((t - 1) * kDof) = dphi.transpose() * theta_;
    }
    e.reward = theta_.dot(e.phi);
    // Kinematics at every sub-step (u = t·K + j; u = t·K is waypoint t), clearances of every
    // check there (the fixed endpoints' sub-steps are never a row's minimum, so skipped).
    const int U = S * K_ + 1;
    samples_.resize(U);
    sample_clear_.resize(static_cast<std::size_t>(U) * C_);
    for (int u = 1; u < U - 1; ++u) {
      const int t = u / K_, j = u % K_;
      const double s = double(j) / K_;
      const Config q = j == 0 ? p_.waypoint(x, t) : Config((1 - s) * p_.waypoint(x, t) + s * p_.waypoint(x, t + 1));
      kin_.forward(q, samples_[u]);
      // Beyond the check distance a lower bound stands in for the clearance: such a row is
      // neither violated nor in the subproblem either way.
      for (int c = 0; c < C_; ++c) {
        double& d = sample_clear_[static_cast<std::size_t>(u) * C_ + c];
        d = check_lower_bound(kin_, samples_[u], scene_, checks_[c]);
        if (d < o_.margin + o_.check_distance)
          d = check_clearance(kin_, samples_[u], scene_, checks_[c], nullptr, jac_);
      }
    }
    const std::size_t R = static_cast<std::size_t>(S) * C_;
    e.clearance.resize(R);
    e.sample = sample_clear_;
    if (model) e.sample_grad.resize(sample_clear_.size());
    e.violation_sum = e.max_violation = 0;
    e.worst_row = -1;
    for (int t = 0; t < S; ++t)
      for (int c = 0; c < C_; ++c) {
        const int j0 = t == 0 ? 1 : 0, j1 = t == S - 1 ? K_ - 1 : K_;
        double best = std::numeric_limits<double>::infinity();
        for (int j = j0; j <= j1; ++j)
          best = std::min(best, sample_clear_[static_cast<std::size_t>(t * K_ + j) * C_ + c]);
        const std::size_t k = static_cast<std::size_t>(t) * C_ + c;
        e.clearance[k] = best;
        const double v = std::max(0.0, target(k) - best);
        if (v > e.max_violation) e.max_violation = v, e.worst_row = static_cast<int>(k);
        if (best >= o_.margin + o_.check_distance) continue;
        for (int j = j0; j < K_; ++j) {
          const std::size_t u = static_cast<std::size_t>(t * K_ + j) * C_ + c;
          const double dj = sample_clear_[u];
          e.violation_sum += std::max(0.0, target(k) - dj);
          if (model && dj < o_.margin + o_.check_distance)
            check_clearance(kin_, samples_[t * K_ + j], scene_, checks_[c], &e.sample_grad[u], jac_);
        }
      }
    if (!model) return;
    // Curvature of the Lagrangian −θ·φ_t − Σ λ_c clearance_c at each interior waypoint (λ the
    // last subproblem's multipliers of the sub-step rows on that waypoint) by forward
    // differences of the analytic gradients, symmetrised and projected on the positive
    // semidefinite cone. Sub-steps between waypoints add no curvature.
    for (int t = 1; t < T - 1; ++t) {
      const int a = t - 1;
      const Config q = p_.waypoint(x, t);
      const Config grad = e.reward_grad.segment<kDof>(a * kDof);
      active_.clear();
      if (multipliers)
        for (int c = 0; c < C_; ++c) {
          const double lambda = (*multipliers)[static_cast<std::size_t>(t * K_) * C_ + c];
          if (lambda > 0) active_.emplace_back(c, lambda);
        }
      Config lagrangian_grad = -grad;
      for (const auto& [c, lambda] : active_) {
        Config g;
        check_clearance(kin_, samples_[t * K_], scene_, checks_[c], &g, jac_);
        lagrangian_grad -= lambda * g;
      }
      Block hess;
      for (int j = 0; j < kDof; ++j) {
        Config qh = q;
        qh[j] += kCurvatureStep;
        kin_.forward(qh, data_);
        FeatureVec phi_h;
        waypoint_features(kin_, scene_, o_.features, data_, phi_h, &dphi);
        Config gh = -(dphi.transpose() * theta_);
        for (const auto& [c, lambda] : active_) {
          Config g;
          check_clearance(kin_, data_, scene_, checks_[c], &g, jac_);
          gh -= lambda * g;
        }
        hess.col(j) = (gh - lagrangian_grad) / kCurvatureStep;
      }
      hess = 0.5 * (hess + hess.transpose()).eval();
      eig_.computeDirect(hess);
      e.reward_curv[a] =
          eig_.eigenvectors() * eig_.eigenvalues().cwiseMax(0.0).asDiagonal() * eig_.eigenvectors().transpose();
    }
  }

  double merit(const PairEvaluation& e, double mu) const {
    return o_.smoothness_weight * e.smooth - e.reward + mu * e.violation_sum;
  }

  // The convex subproblem in the step d = x' − x: smoothness exactly, −θ·φ to second order
  // (convexified), the near rows linearised as ℓ1 hinges μ·max(0, target − c − ∇c·d) over the
  // one or two interior waypoints of their segment, and the box |d|∞ ≤ trust within the limits.
  void build(const VectorXd& x, const PairEvaluation& e, double mu, double trust, BlockQp& qp) const {
    const int N = interior_, n = N * kDof, T = o_.waypoints;
    const double cs = o_.smoothness_weight;
    qp.diagonal.resize(N);
    qp.below.assign(std::max(0, N - 1), Block(-2 * cs * Block::Identity()));
    for (int a = 0; a < N; ++a) qp.diagonal[a] = 4 * cs * Block::Identity() + e.reward_curv[a];
    qp.g.resize(n);
    for (int a = 0; a < N; ++a) {
      const Config q = x.segment<kDof>(a * kDof);
      const Config prev = p_.waypoint(x, a), next = p_.waypoint(x, a + 2);
      qp.g.segment<kDof>(a * kDof) = cs * (2 * (q - prev) - 2 * (next - q)) - e.reward_grad.segment<kDof>(a * kDof);
    }
    qp.lower.resize(n);
    qp.upper.resize(n);
    for (int i = 0; i < n; ++i) {
      qp.lower[i] = std::max(kin_.limits().lower[i % kDof] - x[i], -trust);
      qp.upper[i] = std::min(kin_.limits().upper[i % kDof] - x[i], trust);
    }
    qp.rows.clear();
    rows_sample_.clear();
    for (std::size_t k = 0; k < e.clearance.size(); ++k) {
      if (e.clearance[k] >= o_.margin + o_.check_distance) continue;
      const int t = static_cast<int>(k) / C_, c = static_cast<int>(k) % C_;
      for (int j = t == 0 ? 1 : 0; j < K_; ++j) {
        const std::size_t u = static_cast<std::size_t>(t * K_ + j) * C_ + c;
        if (e.sample[u] >= o_.margin + o_.check_distance) continue;
        const double s = double(j) / K_;
        const Config& g = e.sample_grad[u];
        BlockQp::Row r;
        if (t == 0) {  // waypoint 0 is fixed
          r.block = 0, r.a = s * g;
        } else if (t + 1 == T - 1 || j == 0) {  // the last waypoint is fixed, or the sub-step is waypoint t
          r.block = t - 1, r.a = (1 - s) * g;
        } else {
          r.block = t - 1, r.a = (1 - s) * g, r.next = s * g, r.spans_next = true;
        }
        r.b = target(k) - e.sample[u];
        r.penalty = mu;
        qp.rows.push_back(r);
        rows_sample_.push_back(u);
      }
    }
  }

  std::size_t row_sample(std::size_t r) const { return rows_sample_[r]; }

  // The rows' multipliers of the subproblem last built, spread over all rows (0 elsewhere).
  void multipliers(const BlockQp& qp, const VectorXd& row_y, const PairEvaluation& e,
                   std::vector<double>& pair_y) const {
    pair_y.assign(e.sample.size(), 0.0);
    for (std::size_t r = 0; r < qp.rows.size() && static_cast<Eigen::Index>(r) < row_y.size(); ++r)
      pair_y[rows_sample_[r]] = row_y[static_cast<Eigen::Index>(r)];
  }

 private:
  static constexpr double kCurvatureStep = 1e-6;  // rad
  const Problem& p_;
  const JacoKinematics& kin_;
  const Scene& scene_;
  const Vector& theta_;
  const PlannerOptions& o_;
  const int interior_;
  const std::vector<CollisionCheck>& checks_;
  const int C_, K_;
  std::vector<double> start_clear_, goal_clear_;
  KinematicsData data_;
  std::vector<KinematicsData> samples_;
  std::vector<double> sample_clear_;
  PointJacobian jac_;
  Eigen::SelfAdjointEigenSolver<Block> eig_;
  std::vector<std::pair<int, double>> active_;
  mutable std::vector<std::size_t> rows_sample_;  // (sub-step, check) of each QP row of the last build
};

#if !IRD_HAVE_IPOPT
// Built without Ipopt: PlannerOptions::IsValid rejects kNlp and kIpopt, so no plan gets here.
BlockQpSummary solve_block_qp_ipopt(const BlockQp&, Vector&, double, Vector*) {
  throw std::logic_error("arm planner: qp_solver kIpopt needs Ipopt (IRD_WITH_IPOPT)");
}
#endif

// TrajOpt's Algorithm 1 from one initial trajectory, with the second-order convex model of
// ScoModel and each subproblem solved by our block-tridiagonal interior point (or Ipopt).
Attempt optimise_sco(Problem& p, ScoModel& model, VectorXd x, BlockQpSolver& solver) {
  const PlannerOptions& o = p.options();
  Attempt a;
  PairEvaluation e, trial, trial2;
  BlockQp qp;
  VectorXd d, zero, row_y;
  std::vector<double> pair_y;  // the last subproblem's multipliers, per pair
  model.evaluate(x, true, nullptr, e);
  double mu = o.initial_penalty, trust = o.initial_trust;
  for (int pen = 0; pen < o.max_penalty_iterations; ++pen) {
    bool inner_converged = false;
    for (int it = 0; it < o.max_convexify_iterations && !inner_converged; ++it) {
      const double current = model.merit(e, mu);
      // Trust-region loop: shrink until the model's promise is kept.
      while (true) {
        model.build(x, e, mu, trust, qp);
        zero.setZero(x.size());
        d = zero;
        const BlockQpSummary s = o.qp_solver == PlannerOptions::QpSolver::kInteriorPoint
                                     ? solver.solve(qp, d, &row_y)
                                     : solve_block_qp_ipopt(qp, d, 1e-9, &row_y);
        ++a.iterations;
        const double predicted = qp.objective(zero) - s.objective;
        if (s.status == BlockQpSummary::Status::kSolved && predicted <= o.tolerance) {
          inner_converged = true;  // the convex model cannot improve: a local optimum of the merit
          break;
        }
        if (s.status == BlockQpSummary::Status::kSolved) {
          model.evaluate(x + d, false, nullptr, trial);
          double actual = current - model.merit(trial, mu);
          if (actual / predicted < 0.75) {
            // Second-order correction (against the Maratos effect of the ℓ1 merit): shift
            // every row by the curvature its linearisation missed at x + d, and solve again.
            const BlockQp first = qp;
            const VectorXd first_y = row_y;
            for (std::size_t r = 0; r < qp.rows.size(); ++r) {
              const std::size_t u = model.row_sample(r);
              qp.rows[r].b -= trial.sample[u] - e.sample[u] - qp.rows[r].dot(d);
            }
            VectorXd d2 = d;
            const BlockQpSummary s2 = o.qp_solver == PlannerOptions::QpSolver::kInteriorPoint
                                          ? solver.solve(qp, d2, &row_y)
                                          : solve_block_qp_ipopt(qp, d2, 1e-9, &row_y);
            ++a.iterations;
            bool better = false;
            if (s2.status == BlockQpSummary::Status::kSolved) {
              model.evaluate(x + d2, false, nullptr, trial2);
              const double actual2 = current - model.merit(trial2, mu);
              if (actual2 > actual) better = true, actual = actual2, d = d2;
            }
            qp = first;
            if (!better) row_y = first_y;
          }
          if (actual / predicted > o.improve_ratio) {
            // Expand only when the model was good and the step used the trust region.
            const bool at_edge = d.lpNorm<Eigen::Infinity>() > 0.9 * trust;
            if (actual / predicted > 0.75 && at_edge) trust = std::min(trust * 2, 1.0);
            x += d;
            model.multipliers(qp, row_y, e, pair_y);
            model.evaluate(x, true, &pair_y, e);
            break;
          }
        }
        trust = std::min(trust, d.lpNorm<Eigen::Infinity>()) * 0.25;  // shrink below the rejected step
        if (trust < o.min_trust) {
          inner_converged = true;
          break;
        }
      }
    }
    if (e.max_violation <= o.constraint_tolerance) {
      a.converged = inner_converged;
      break;
    }
    mu *= o.penalty_growth;
    trust = std::max(trust, o.initial_trust);
  }
  a.x = std::move(x);
  p.evaluate(a.x, false, a.eval);  // the summary's figures, as for the other method
  return a;
}

// Via starts: where the reward pulls the hand far from the straight line (towards the head,
// up, away from the table), SCO from the line stays in the line's basin. The features depend
// only on the end effector's position, so the reward of holding the hand at a point p for the
// T − 2 interior waypoints, (T − 2)·θ·φ(p), less a travel term c_s·3·(|p − a| + |p − b|)
// (a, b the start's and goal's end effector; the weight 3 /m from a 50-scene trial), scores
// the points of a 10 cm grid over the reachable workspace above the table. The k best, at
// least 30 cm apart and solved by position IK (1 cm, 3 cm of clearance, from the line's
// middle), become starts: to the via configuration over the first 30 % of the waypoints, held,
// and on to the goal over the last 30 %.
std::vector<VectorXd> via_starts(const JacoKinematics& kin, const Scene& scene, const Vector& theta,
                                 const PlannerOptions& o) {
  std::vector<VectorXd> out;
  if (o.via_starts <= 0) return out;
  const int T = o.waypoints;
  KinematicsData d;
  kin.forward(scene.start, d);
  const Vec3 a = d.frame[kEndEffector].translation();
  kin.forward(scene.goal, d);
  const Vec3 b = d.frame[kEndEffector].translation();
  const double top = scene.table.center.z() + scene.table.half_extent.z();
  const Vec3 shoulder(0, 0, 0.2755);  // joint 2 (0.15675 + 0.11875 m above the base)
  std::vector<std::pair<double, Vec3>> points;
  for (int i = 0; i <= 14; ++i)
    for (int j = 0; j <= 18; ++j)
      for (int k = 1; top + 0.1 * k <= 1.1 + 1e-9; ++k) {
        const Vec3 p(-0.4 + 0.1 * i, -0.9 + 0.1 * j, top + 0.1 * k);
        if ((p - shoulder).norm() > 0.8 || std::hypot(p.x(), p.y()) < 0.2) continue;  // out of reach, over the base
        const double score = (T - 2) * theta.dot(Vector(point_features(scene, o.features, p))) -
                             o.smoothness_weight * 3.0 * ((p - a).norm() + (p - b).norm());
        points.emplace_back(-score, p);
      }
  // Best first; ties (equal scores) by position, so the order is the same on every platform.
  std::sort(points.begin(), points.end(), [](const auto& u, const auto& v) {
    if (u.first != v.first) return u.first < v.first;
    return std::lexicographical_compare(u.second.data(), u.second.data() + 3, v.second.data(), v.second.data() + 3);
  });
  const Config mid = 0.5 * (scene.start + scene.goal);
  std::vector<Vec3> used;
  int tried = 0;
  for (const auto& [score, p] : points) {
    if (static_cast<int>(out.size()) >= o.via_starts || tried >= 5 * o.via_starts) break;
    bool near = false;
    for (const Vec3& u : used) near = near || (u - p).norm() < 0.3;
    if (near) continue;
    ++tried;
    const std::optional<Config> q = solve_position_ik(kin, scene, p, mid, 1e-2, 0.03);
    if (!q) continue;
    used.push_back(p);
    VectorXd x(static_cast<Eigen::Index>(T - 2) * kDof);
    for (int t = 1; t < T - 1; ++t) {
      const double u = double(t) / (T - 1);
      const Config w = u < 0.3   ? Config(scene.start + (u / 0.3) * (*q - scene.start))
                       : u > 0.7 ? Config(*q + ((u - 0.7) / 0.3) * (scene.goal - *q))
                                 : *q;
      x.segment<kDof>((t - 1) * kDof) = w;
    }
    out.push_back(std::move(x));
  }
  return out;
}

}  // namespace

namespace {
ArmPlan plan_from_starts(const JacoKinematics& kin, const Scene& scene, const Vector& theta,
                         const PlannerOptions& options, const std::vector<std::vector<Config>>& warm_starts,
                         bool line_start);
}  // namespace

ArmPlan plan_trajectory(const JacoKinematics& kin, const Scene& scene, const Vector& theta,
                        const PlannerOptions& options) {
  return plan_from_starts(kin, scene, theta, options, {}, true);
}

ArmPlan plan_trajectory(const JacoKinematics& kin, const Scene& scene, const Vector& theta,
                        const PlannerOptions& options, const std::vector<std::vector<Config>>& warm_starts) {
  return plan_from_starts(kin, scene, theta, options, warm_starts, true);
}

ArmPlan refine_trajectory(const JacoKinematics& kin, const Scene& scene, const Vector& theta,
                          const PlannerOptions& options, const std::vector<Config>& start) {
  if (static_cast<int>(start.size()) != options.waypoints)
    throw InputError("arm plan: start trajectory: expected " + std::to_string(options.waypoints) + " waypoints, got " +
                     std::to_string(start.size()));
  PlannerOptions alone = options;  // none of the planner's own starts, no rescue starts
  alone.restarts = alone.exploration_starts = alone.via_starts = alone.screen_restarts = 0;
  alone.infeasible_restarts = 0;
  return plan_from_starts(kin, scene, theta, alone, {start}, false);
}

namespace {
ArmPlan plan_from_starts(const JacoKinematics& kin, const Scene& scene, const Vector& theta,
                         const PlannerOptions& options, const std::vector<std::vector<Config>>& warm_starts,
                         bool line_start) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("arm planner options: " + error);
  if (theta.size() != kNumFeatures)
    throw InputError("arm plan: weights: expected " + std::to_string(kNumFeatures) + " weights, got " +
                     std::to_string(theta.size()));
  check_finite(theta, "arm plan: weights");
  for (std::size_t i = 0; i < warm_starts.size(); ++i)
    if (static_cast<int>(warm_starts[i].size()) != options.waypoints)
      throw InputError("arm plan: warm start " + std::to_string(i) + ": expected " + std::to_string(options.waypoints) +
                       " waypoints, got " + std::to_string(warm_starts[i].size()));
  auto start = std::chrono::steady_clock::now();
  Problem problem(kin, scene, theta, options);
  const int T = options.waypoints, n = problem.num_vars();
  ArmPlan out;
  if (n == 0) {  // two waypoints: nothing to optimise
    out.waypoints = {scene.start, scene.goal};
    out.features = trajectory_features(kin, scene, options.features, out.waypoints);
    out.summary.status = PlannerSummary::Status::kConverged;
    out.summary.min_swept_clearance = min_swept_clearance(kin, scene, out.waypoints, kDenseSubsteps).clearance;
    out.summary.max_violation = 0;  // nothing to optimise; only a penetration counts
    if (out.summary.min_swept_clearance < 0) {
      out.summary.status = PlannerSummary::Status::kInfeasible;
      out.summary.message = "the straight segment from start to goal collides";
    }
    out.summary.objective =
        options.smoothness_weight * (scene.goal - scene.start).squaredNorm() - theta.dot(Vector(out.features));
    return out;
  }
  // Initial trajectory: the straight line in joint space; restarts perturb its interior.
  VectorXd line(n);
  for (int t = 1; t < T - 1; ++t)
    line.segment<kDof>((t - 1) * kDof) = scene.start + (scene.goal - scene.start) * (double(t) / (T - 1));
  ScoModel model(problem, kin, scene, theta);
  Rng rng(options.seed);
  std::normal_distribution<double> noise(0.0, options.restart_noise);
  auto clamp_to_limits = [&](VectorXd& x) {
    for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], kin.limits().lower[i % kDof], kin.limits().upper[i % kDof]);
  };
  // The starts, in order: the straight line, the noisy restarts, the exploration, via and
  // screen restarts (SCO only), the caller's warm starts.
  std::vector<VectorXd> starts;
  if (line_start) starts.push_back(line);
  for (int r = 0; r < options.restarts; ++r) {
    VectorXd x0 = line;
    for (int i = 0; i < n; ++i) x0[i] += noise(rng);
    clamp_to_limits(x0);
    starts.push_back(std::move(x0));
  }
  const bool sco = options.method == PlannerOptions::Method::kSco;
  // Exploration start (SCO only): the line plus the step that would be optimal if the reward's
  // gradient at the line held everywhere, i.e. the gradient preconditioned by the smoothness
  // Hessian (a smooth bump towards where the reward grows), clamped to the limits.
  const int explore = sco ? options.exploration_starts : 0;
  if (explore > 0) {
    Evaluation e0;
    problem.evaluate(line, true, e0);
    const int N = T - 2;
    Eigen::MatrixXd Hs = Eigen::MatrixXd::Zero(N, N);
    for (int i = 0; i < N; ++i) {
      Hs(i, i) = 4 * options.smoothness_weight;
      if (i + 1 < N) Hs(i, i + 1) = Hs(i + 1, i) = -2 * options.smoothness_weight;
    }
    Eigen::MatrixXd G(N, kDof);
    for (int i = 0; i < N; ++i) G.row(i) = e0.reward_grad.segment<kDof>(i * kDof).transpose();
    Eigen::MatrixXd D = Hs.llt().solve(G);
    VectorXd flung(n);
    for (int i = 0; i < N; ++i) flung.segment<kDof>(i * kDof) = D.row(i).transpose();
    for (int k = 1; k <= explore; ++k) {
      VectorXd x0 = line + double(k) * flung;
      clamp_to_limits(x0);
      starts.push_back(std::move(x0));
    }
  }
  const std::vector<VectorXd> vias = sco ? via_starts(kin, scene, theta, options) : std::vector<VectorXd>{};
  starts.insert(starts.end(), vias.begin(), vias.end());
  // Screen restarts (SCO with screening): noisy lines from their own seeded stream.
  const bool may_screen = sco && options.screen_iterations > 0;
  const int screen_restarts = may_screen ? options.screen_restarts : 0;
  Rng screen_rng(options.seed ^ 0x5bd1e9955bd1e995ULL);
  for (int r = 0; r < screen_restarts; ++r) {
    VectorXd x0 = line;
    for (int i = 0; i < n; ++i) x0[i] += noise(screen_rng);
    clamp_to_limits(x0);
    starts.push_back(std::move(x0));
  }
  const int own_starts = static_cast<int>(starts.size());

  for (const auto& w : warm_starts) {
    VectorXd x0(n);
    for (int t = 1; t < T - 1; ++t) x0.segment<kDof>((t - 1) * kDof) = w[t];
    clamp_to_limits(x0);
    starts.push_back(std::move(x0));
  }
  auto feasible = [&](const Attempt& t) { return t.max_violation <= options.constraint_tolerance && t.clearance >= 0; };
  // One start, with its own workspace (so starts may run in parallel): optimise, then judge by
  // the swept constraints (the nlp method optimises waypoints only) and, where those hold, by
  // the dense check.
  auto run_with = [&](const VectorXd& x0, const PlannerOptions& ro, bool screen) {
    Problem p(kin, scene, theta, ro);
    ScoModel m(p, kin, scene, theta);
    BlockQpOptions qpo;
    qpo.tolerance = options.qp_tolerance;
    BlockQpSolver solver(qpo);
    Attempt a = ro.method == PlannerOptions::Method::kNlp ? optimise_nlp(p, kin, x0) : optimise_sco(p, m, x0, solver);
    PairEvaluation swept;
    m.evaluate(a.x, false, nullptr, swept);
    a.max_violation = swept.max_violation;
    a.worst_row = swept.worst_row;
    a.merit = m.merit(swept, ro.initial_penalty);
    if (screen) return a;
    auto dense_check = [&](Attempt& t) {
      if (t.max_violation > options.constraint_tolerance) return;
      std::vector<Config> w;
      for (int i = 0; i < T; ++i) w.push_back(p.waypoint(t.x, i));
      t.dense = min_swept_clearance(kin, scene, w, kDenseSubsteps);
      t.clearance = t.dense.clearance;
    };
    dense_check(a);
    // Repair (SCO): the swept constraints hold at the sub-steps but a link passes through
    // something between them. Optimise on from there with 2× then 4× the sub-steps (their
    // sub-steps include the plan's own, so its rows still hold); keep the first that passes.
    for (int factor = 2; ro.method == PlannerOptions::Method::kSco && a.clearance < 0 &&
                         a.max_violation <= options.constraint_tolerance && factor <= 4;
         factor *= 2) {
      PlannerOptions fine = ro;
      fine.collision_substeps = std::min(100, ro.collision_substeps * factor);
      Problem pf(kin, scene, theta, fine);
      ScoModel mf(pf, kin, scene, theta);
      Attempt b = optimise_sco(pf, mf, a.x, solver);
      b.iterations += a.iterations;
      m.evaluate(b.x, false, nullptr, swept);
      b.max_violation = swept.max_violation;
      b.worst_row = swept.worst_row;
      b.merit = m.merit(swept, ro.initial_penalty);
      dense_check(b);
      a.iterations = b.iterations;
      if (b.max_violation <= options.constraint_tolerance && b.clearance >= 0) a = std::move(b);
    }
    return a;
  };
  auto run = [&](const VectorXd& x0) { return run_with(x0, options, false); };
  // Screening (SCO only, with screen_iterations > 0 and more own starts than screen_keep):
  // every own start gets screen_iterations convex subproblems at the first penalty on a
  // coarse trajectory of screen_waypoints waypoints (docs/arm.md, "Starts"); the screen_keep
  // best by merit, interpolated back to the full count, go on to a full optimisation. With
  // m = (T − 1)/(T_c − 1) full segments per coarse one, the coarse problem's smoothness weight is
  // c_s/m² and its features count once per coarse waypoint: its objective approximates the
  // full one's divided by m (a trajectory interpolated linearly has m times the waypoints and
  // 1/m of the squared steps).
  const bool screening = may_screen && own_starts > options.screen_keep;
  std::vector<int> screen_order;  // own start of each kept one
  if (screening) {
    // Trajectories as functions of the waypoint position, interpolated linearly.
    auto resample = [&](const VectorXd& x, int from, int to) {
      auto w = [&](int t) -> Config {
        if (t == 0) return scene.start;
        if (t == from - 1) return scene.goal;
        return x.segment<kDof>((t - 1) * kDof);
      };
      VectorXd y(static_cast<Eigen::Index>(to - 2) * kDof);
      for (int t = 1; t < to - 1; ++t) {
        const double pos = double(t) * (from - 1) / (to - 1);
        const int k = std::min(static_cast<int>(pos), from - 2);
        const double f = pos - k;
        y.segment<kDof>((t - 1) * kDof) = (1 - f) * w(k) + f * w(k + 1);
      }
      return y;
    };
    // The first `count` of `xs`, each given `iterations` subproblems at the first penalty on a
    // trajectory of `waypoints` waypoints, and interpolated back to T.
    auto coarse_runs = [&](const std::vector<VectorXd>& xs, int count, int waypoints, int iterations) {
      const int tc = std::min(waypoints, T);
      const double m = double(T - 1) / (tc - 1);
      PlannerOptions co = options;
      co.waypoints = tc;
      co.smoothness_weight = options.smoothness_weight / (m * m);
      co.max_penalty_iterations = 1;
      co.max_convexify_iterations = iterations;
      std::vector<Attempt> runs(static_cast<std::size_t>(count));
      parallel_for(count, Execution{options.start_threads, false}, [&](int i) {
        const VectorXd& x0 = xs[static_cast<std::size_t>(i)];
        Attempt a = run_with(tc == T ? x0 : resample(x0, T, tc), co, true);
        if (tc != T) a.x = resample(a.x, tc, T);
        runs[static_cast<std::size_t>(i)] = std::move(a);
      });
      return runs;
    };
    std::vector<Attempt> screened =
        coarse_runs(starts, own_starts, options.screen_waypoints, options.screen_iterations);
    std::vector<int> order(static_cast<std::size_t>(own_starts));
    for (int i = 0; i < own_starts; ++i) order[static_cast<std::size_t>(i)] = i;
    std::stable_sort(order.begin(), order.end(), [&](int u, int v) {
      return screened[static_cast<std::size_t>(u)].merit < screened[static_cast<std::size_t>(v)].merit;
    });
    std::vector<VectorXd> kept;
    for (int k = 0; k < options.screen_keep; ++k) {
      screen_order.push_back(order[static_cast<std::size_t>(k)]);
      kept.push_back(std::move(screened[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])].x));
    }
    for (const Attempt& t : screened) out.summary.screen_iterations += t.iterations;
    // The race: the kept starts get race_iterations subproblems on race_waypoints waypoints,
    // and only the lowest merit (then the earlier kept start) goes on.
    if (options.race_iterations > 0 && kept.size() > 1) {
      std::vector<Attempt> raced =
          coarse_runs(kept, static_cast<int>(kept.size()), options.race_waypoints, options.race_iterations);
      std::size_t win = 0;
      for (std::size_t i = 0; i < raced.size(); ++i) {
        out.summary.screen_iterations += raced[i].iterations;
        if (raced[i].merit < raced[win].merit) win = i;
      }
      kept = {std::move(raced[win].x)};
      screen_order = {screen_order[win]};
    }
    starts.erase(starts.begin(), starts.begin() + own_starts);
    starts.insert(starts.begin(), kept.begin(), kept.end());
  }
  std::vector<Attempt> attempts(starts.size());
  parallel_for(static_cast<int>(starts.size()), Execution{options.start_threads, false},
               [&](int i) { attempts[static_cast<std::size_t>(i)] = run(starts[static_cast<std::size_t>(i)]); });
  // Keep the best: feasible before infeasible, then the lower objective, then the earlier start.
  auto key = [&](const Attempt& t) {
    return std::make_pair(!feasible(t), options.smoothness_weight * t.eval.smooth - t.eval.reward);
  };
  Attempt best;
  bool have = false;
  out.summary.iterations += out.summary.screen_iterations;
  // Which start gave the plan, in the order of all starts (own, then warm).
  const int kept = static_cast<int>(screen_order.size());
  auto start_index = [&](int i) { return !screening ? i : i < kept ? screen_order[i] : own_starts + i - kept; };
  for (std::size_t i = 0; i < attempts.size(); ++i) {
    out.summary.iterations += attempts[i].iterations;
    if (!have || key(attempts[i]) < key(best))
      best = std::move(attempts[i]), have = true, out.summary.best_start = start_index(static_cast<int>(i));
  }
  // What ran, not what was asked.
  out.summary.restarts_run = options.restarts;
  out.summary.exploration_starts_run = explore;
  out.summary.via_starts_run = static_cast<int>(vias.size());
  out.summary.screen_restarts_run = screen_restarts;
  // Rescue starts: while the best plan is infeasible, up to infeasible_restarts more noisy
  // straight lines, from their own seeded stream (so they leave the restarts' noise as it was).
  Rng rescue_rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
  for (int rescues = 0; rescues < options.infeasible_restarts && !feasible(best); ++rescues) {
    VectorXd x0 = line;
    for (int i = 0; i < n; ++i) x0[i] += noise(rescue_rng);
    clamp_to_limits(x0);
    Attempt a = run(x0);
    out.summary.iterations += a.iterations;
    ++out.summary.restarts_run;
    if (key(a) < key(best))
      best = std::move(a), out.summary.best_start = own_starts + static_cast<int>(warm_starts.size()) + rescues;
  }
  (void)own_starts;
  for (int t = 0; t < T; ++t) out.waypoints.push_back(problem.waypoint(best.x, t));
  out.features = best.eval.phi;
  out.summary.objective = options.smoothness_weight * best.eval.smooth - best.eval.reward;
  out.summary.max_violation = best.max_violation;
  // The dense check: every check at kDenseSubsteps sub-steps of every segment. The planner's
  // constraints hold at collision_substeps sub-steps with the margin; a penetration between
  // them (clearance < 0) makes the plan infeasible whatever the optimiser said.
  const SweepMinimum& dense = best.dense;
  out.summary.min_swept_clearance = dense.clearance;
  if (best.max_violation > options.constraint_tolerance) {
    const int c = best.worst_row % model.checks(), t = best.worst_row / model.checks();
    out.summary.status = PlannerSummary::Status::kInfeasible;
    out.summary.message = "clearance still violated after the penalty iterations: " + check_label(model.check(c)) +
                          " between waypoints " + std::to_string(t) + " and " + std::to_string(t + 1) + " (" +
                          std::to_string(best.max_violation) + " m short of the margin)";
  } else if (dense.clearance < 0) {
    out.summary.status = PlannerSummary::Status::kInfeasible;
    out.summary.message = "collision between sub-steps: " + check_label(collision_checks()[dense.check]) +
                          " between waypoints " + std::to_string(dense.segment) + " and " +
                          std::to_string(dense.segment + 1) + " (clearance " + std::to_string(dense.clearance) + " m)";
  } else {
    out.summary.status = best.converged ? PlannerSummary::Status::kConverged : PlannerSummary::Status::kIterationLimit;
  }
  out.summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}
}  // namespace

FeatureVec trajectory_features(const JacoKinematics& kin, const Scene& scene, const FeatureParams& params,
                               const std::vector<Config>& waypoints) {
  KinematicsData data;
  FeatureVec total = FeatureVec::Zero(), phi;
  for (const Config& q : waypoints) {
    kin.forward(q, data);
    waypoint_features(kin, scene, params, data, phi, nullptr);
    total += phi;
  }
  return total;
}

double min_clearance(const JacoKinematics& kin, const Scene& scene, const std::vector<Config>& waypoints,
                     Object* which) {
  KinematicsData data;
  double best = std::numeric_limits<double>::infinity();
  for (const Config& q : waypoints) {
    kin.forward(q, data);
    for (const LinkCapsule& c : kin.capsules())
      for (int o = 0; o < kNumObjects; ++o) {
        const Eigen::Isometry3d& f = data.frame[c.frame];
        double d = clearance(f * c.a, f * c.b, c.radius, scene, static_cast<Object>(o), nullptr, nullptr);
        if (d < best) {
          best = d;
          if (which) *which = static_cast<Object>(o);
        }
      }
  }
  return best;
}

}  // namespace ird::arm
