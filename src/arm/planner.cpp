#include "ird/arm/planner.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

namespace ird::arm {

bool PlannerOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (waypoints < 2 || waypoints > 1000) return fail("waypoints: expected 2..1000");
  if (!(smoothness_weight > 0) || !std::isfinite(smoothness_weight)) return fail("smoothness_weight: expected > 0");
  if (!(margin >= 0) || !std::isfinite(margin)) return fail("margin: expected >= 0");
  if (!(constraint_tolerance > 0)) return fail("constraint_tolerance: expected > 0");
  if (!(initial_penalty > 0) || !(penalty_growth > 1)) return fail("initial_penalty > 0 and penalty_growth > 1 expected");
  if (max_penalty_iterations < 1 || max_convexify_iterations < 1) return fail("iteration limits: expected >= 1");
  if (!(initial_trust > min_trust) || !(min_trust > 0)) return fail("initial_trust > min_trust > 0 expected");
  if (!(improve_ratio > 0 && improve_ratio < 1)) return fail("improve_ratio: expected in (0, 1)");
  if (!(tolerance > 0)) return fail("tolerance: expected > 0");
  if (!(solver_tolerance > 0) || !std::isfinite(solver_tolerance)) return fail("solver_tolerance: expected > 0");
  if (restarts < 0 || restarts > 1000) return fail("restarts: expected 0..1000");
  if (!(restart_noise >= 0) || !std::isfinite(restart_noise)) return fail("restart_noise: expected >= 0");
  if (!(features.sigma_head > 0 && features.sigma_torso > 0 && features.sigma_vase > 0))
    return fail("features.sigma_*: expected > 0");
  return true;
}

const char* PlannerSummary::status_name(Status s) {
  switch (s) {
    case Status::kConverged: return "converged";
    case Status::kIterationLimit: return "iteration_limit";
    case Status::kInfeasible: return "infeasible";
  }
  return "?";
}

namespace {

using Eigen::VectorXd;

// The problem at one trajectory: values, and (optionally) first-order information.
// Interior waypoints 1..T−2 are the variables x (7 per waypoint); constraint rows are
// (interior waypoint, object) pairs, each the smallest clearance over the arm's capsules.
struct Evaluation {
  double smooth = 0;         // Σ |q_{t+1} − q_t|²
  FeatureVec phi;            // Σ_t φ(q_t)
  double reward = 0;         // θ·φ
  VectorXd reward_grad;      // d(θ·φ)/dx
  VectorXd clearance;        // per row
  Eigen::Matrix<double, Eigen::Dynamic, kDof, Eigen::RowMajor> clearance_grad;  // d clearance / d q_t
  double violation_sum = 0;  // Σ max(0, margin − clearance)
  double max_violation = 0;
};

class Problem {
 public:
  Problem(const JacoKinematics& kin, const Scene& scene, const Vector& theta, const PlannerOptions& o)
      : kin_(kin), scene_(scene), theta_(theta), o_(o), interior_(o.waypoints - 2) {}

  int num_vars() const { return interior_ * kDof; }
  int num_rows() const { return interior_ * kNumObjects; }
  const PlannerOptions& options() const { return o_; }

  Config waypoint(const VectorXd& x, int t) const {
    if (t == 0) return scene_.start;
    if (t == o_.waypoints - 1) return scene_.goal;
    return x.segment<kDof>((t - 1) * kDof);
  }

  void evaluate(const VectorXd& x, bool gradients, Evaluation& e) {
    const int n = num_vars(), T = o_.waypoints;
    e.smooth = 0;
    for (int t = 0; t + 1 < T; ++t) e.smooth += (waypoint(x, t + 1) - waypoint(x, t)).squaredNorm();
    e.phi.setZero();
    e.clearance.resize(num_rows());
    if (gradients) {
      e.reward_grad.setZero(n);
      e.clearance_grad.setZero(num_rows(), kDof);
    }
    e.violation_sum = e.max_violation = 0;
    FeatureVec phi;
    FeatureJacobian dphi;
    for (int t = 0; t < T; ++t) {
      const Config q = waypoint(x, t);
      kin_.forward(q, data_);
      const bool interior = t > 0 && t < T - 1;
      waypoint_features(kin_, scene_, o_.features, data_, phi, gradients && interior ? &dphi : nullptr);
      e.phi += phi;
      if (!interior) continue;
      if (gradients) e.reward_grad.segment<kDof>((t - 1) * kDof) = dphi.transpose() * theta_;
      // Smallest clearance per object over the arm's capsules, with its gradient.
      for (int obj = 0; obj < kNumObjects; ++obj) {
        double best = std::numeric_limits<double>::infinity();
        Vec3 best_link = Vec3::Zero(), best_object = Vec3::Zero();
        int best_frame = 0;
        for (const LinkCapsule& c : kin_.capsules()) {
          const Eigen::Isometry3d& f = data_.frame[c.frame];
          Vec3 on_link, on_object;
          double d = arm::clearance(f * c.a, f * c.b, c.radius, scene_, static_cast<Object>(obj), &on_link, &on_object);
          if (d < best) best = d, best_link = on_link, best_object = on_object, best_frame = c.frame;
        }
        const int row = (t - 1) * kNumObjects + obj;
        e.clearance[row] = best;
        double v = std::max(0.0, o_.margin - best);
        e.violation_sum += v;
        e.max_violation = std::max(e.max_violation, v);
        if (gradients) {
          Vec3 dir = best_link - best_object;
          double len = dir.norm();
          // Degenerate witness (core contact): push up out of the table, else away from the object.
          if (len < 1e-12) dir = Vec3::UnitZ(), len = 1;
          kin_.point_jacobian(data_, best_frame, best_link, jac_);
          e.clearance_grad.row(row) = (dir / len).transpose() * jac_;
        }
      }
    }
    e.reward = theta_.dot(e.phi);
  }

  double merit(const Evaluation& e, double mu) const {
    return o_.smoothness_weight * e.smooth - e.reward + mu * e.violation_sum;
  }

 private:
  const JacoKinematics& kin_;
  const Scene& scene_;
  const Vector& theta_;
  const PlannerOptions& o_;
  const int interior_;
  KinematicsData data_;
  PointJacobian jac_;
};

// The convex subproblem at x_k, in variables (x, s):
//   min c_s S(x) − ∇(θ·φ)·(x − x_k) + μ Σ s_i
//   s.t. s_i + ∇c_i·(x_t − x_k,t) ≥ margin − c_i,  s ≥ 0,  |x − x_k|∞ ≤ Δ,  joint limits.
class Subproblem : public Ipopt::TNLP {
 public:
  Subproblem(const Problem& p, const JacoKinematics& kin, const VectorXd& xk, const Evaluation& e, double mu,
             double trust)
      : p_(p), kin_(kin), xk_(xk), e_(e), mu_(mu), trust_(trust), n_(p.num_vars()), m_(p.num_rows()) {}

  VectorXd solution;
  double predicted_merit = 0;  // model merit at the solution
  bool ok = false;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_ + m_;
    m = m_;
    nnz_jac = m_ * (kDof + 1);
    const int interior = n_ / kDof;
    nnz_h = n_ + std::max(0, interior - 1) * kDof;  // tridiagonal per joint (lower part)
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    const JointLimits& lim = kin_.limits();
    for (int i = 0; i < n_; ++i) {
      xl[i] = std::max(lim.lower[i % kDof], xk_[i] - trust_);
      xu[i] = std::min(lim.upper[i % kDof], xk_[i] + trust_);
    }
    for (int i = 0; i < m_; ++i) xl[n_ + i] = 0, xu[n_ + i] = 2e19;
    for (int r = 0; r < m_; ++r) {
      const int t = r / kNumObjects;
      gl[r] = p_.options().margin - e_.clearance[r] + e_.clearance_grad.row(r).dot(xk_.segment<kDof>(t * kDof));
      gu[r] = 2e19;
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    const JointLimits& lim = kin_.limits();
    for (int i = 0; i < n_; ++i) x[i] = std::clamp(xk_[i], lim.lower[i % kDof], lim.upper[i % kDof]);
    for (int r = 0; r < m_; ++r) x[n_ + r] = std::max(0.0, p_.options().margin - e_.clearance[r]) + 1e-3;
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number& f) override {
    f = model(z);
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number* g) override {
    const double cs = p_.options().smoothness_weight;
    for (int i = 0; i < n_; ++i) g[i] = -e_.reward_grad[i];
    // d S / d q_t = 2(q_t − q_{t−1}) − 2(q_{t+1} − q_t), endpoints fixed.
    const int interior = n_ / kDof;
    for (int a = 0; a < interior; ++a)
      for (int j = 0; j < kDof; ++j) {
        double q = z[a * kDof + j];
        double prev = a == 0 ? p_.waypoint(xk_, 0)[j] : z[(a - 1) * kDof + j];
        double next = a == interior - 1 ? p_.waypoint(xk_, interior + 1)[j] : z[(a + 1) * kDof + j];
        g[a * kDof + j] += cs * (2 * (q - prev) - 2 * (next - q));
      }
    for (int r = 0; r < m_; ++r) g[n_ + r] = mu_;
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Index, Ipopt::Number* g) override {
    for (int r = 0; r < m_; ++r) {
      const int t = r / kNumObjects;
      double lin = 0;
      for (int j = 0; j < kDof; ++j) lin += e_.clearance_grad(r, j) * z[t * kDof + j];
      g[r] = z[n_ + r] + lin;
    }
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* row,
                  Ipopt::Index* col, Ipopt::Number* v) override {
    int k = 0;
    for (int r = 0; r < m_; ++r) {
      const int t = r / kNumObjects;
      for (int j = 0; j < kDof; ++j, ++k) {
        if (row) row[k] = r, col[k] = t * kDof + j;
        else v[k] = e_.clearance_grad(r, j);
      }
      if (row) row[k] = r, col[k] = n_ + r;
      else v[k] = 1.0;
      ++k;
    }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number factor, Ipopt::Index, const Ipopt::Number*, bool,
              Ipopt::Index, Ipopt::Index* row, Ipopt::Index* col, Ipopt::Number* v) override {
    const double cs = p_.options().smoothness_weight;
    const int interior = n_ / kDof;
    int k = 0;
    for (int a = 0; a < interior; ++a)
      for (int j = 0; j < kDof; ++j) {
        if (row) row[k] = col[k] = a * kDof + j;
        else v[k] = factor * 4 * cs;
        ++k;
        if (a + 1 < interior) {
          if (row) row[k] = (a + 1) * kDof + j, col[k] = a * kDof + j;
          else v[k] = factor * -2 * cs;
          ++k;
        }
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index, const Ipopt::Number* z, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    ok = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT || status == Ipopt::MAXITER_EXCEEDED;
    solution = Eigen::Map<const VectorXd>(z, n_);
    // Model merit with exact hinge terms (the slacks may be loose).
    double f = 0;
    VectorXd zz(n_ + m_);
    zz.head(n_) = solution;
    for (int r = 0; r < m_; ++r) {
      const int t = r / kNumObjects;
      double lin = e_.clearance[r] + e_.clearance_grad.row(r).dot(solution.segment<kDof>(t * kDof) - xk_.segment<kDof>(t * kDof));
      zz[n_ + r] = std::max(0.0, p_.options().margin - lin);
    }
    f = model(zz.data());
    predicted_merit = f;
  }

 private:
  // c_s S(x) − θ·φ(x_k) − ∇(θ·φ)·(x − x_k) + μ Σ s.
  double model(const Ipopt::Number* z) const {
    const int T = p_.options().waypoints;
    Eigen::Map<const VectorXd> x(z, n_);
    double s = 0;
    for (int t = 0; t + 1 < T; ++t) {
      Config a = t == 0 ? p_.waypoint(xk_, 0) : Config(x.segment<kDof>((t - 1) * kDof));
      Config b = t + 1 == T - 1 ? p_.waypoint(xk_, T - 1) : Config(x.segment<kDof>(t * kDof));
      s += (b - a).squaredNorm();
    }
    double slack = 0;
    for (int r = 0; r < m_; ++r) slack += z[n_ + r];
    return p_.options().smoothness_weight * s - e_.reward - e_.reward_grad.dot(x - xk_) + mu_ * slack;
  }

  const Problem& p_;
  const JacoKinematics& kin_;
  const VectorXd& xk_;
  const Evaluation& e_;
  const double mu_, trust_;
  const int n_, m_;
};

// MUMPS, Ipopt's linear solver in Debian, is not thread-safe (coin-or/Ipopt#733): one solve at
// a time per process. Parallel proxy tables for the arm therefore use worker processes.
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

// An Ipopt application that prints nothing; callers add options and Initialize() it.
Ipopt::SmartPtr<Ipopt::IpoptApplication> quiet_ipopt() {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  return app;
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> make_qp_solver() {
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = quiet_ipopt();
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  // The subproblem is a convex QP re-solved every step: moderate accuracy is enough, since the
  // trust-region test compares against the exact merit anyway.
  app->Options()->SetNumericValue("tol", 1e-6);
  app->Options()->SetIntegerValue("max_iter", 100);
  app->Options()->SetStringValue("linear_solver", "mumps");
  app->Initialize();
  return app;
}

// The whole problem for Ipopt: min c_s S(x) − θ·φ(x) s.t. clearance rows ≥ margin, limits.
class WholeProblem : public Ipopt::TNLP {
 public:
  WholeProblem(Problem& p, const JacoKinematics& kin, const VectorXd& x0) : p_(p), kin_(kin), x0_(x0), n_(p.num_vars()), m_(p.num_rows()) {}
  VectorXd solution;
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;
  int iterations = 0;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_, m = m_, nnz_jac = m_ * kDof, nnz_h = 0, style = C_STYLE;  // limited-memory Hessian
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    for (int i = 0; i < n_; ++i) xl[i] = kin_.limits().lower[i % kDof], xu[i] = kin_.limits().upper[i % kDof];
    for (int r = 0; r < m_; ++r) gl[r] = p_.options().margin, gu[r] = 2e19;
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    for (int i = 0; i < n_; ++i) x[i] = std::clamp(x0_[i], kin_.limits().lower[i % kDof], kin_.limits().upper[i % kDof]);
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number& f) override {
    update(x, new_x);
    f = p_.options().smoothness_weight * e_.smooth - e_.reward;
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number* g) override {
    update(x, new_x);
    const int interior = n_ / kDof;
    const double cs = p_.options().smoothness_weight;
    for (int a = 0; a < interior; ++a) {
      Config q = x_.segment<kDof>(a * kDof);
      Config prev = a == 0 ? p_.waypoint(x_, 0) : Config(x_.segment<kDof>((a - 1) * kDof));
      Config next = a == interior - 1 ? p_.waypoint(x_, interior + 1) : Config(x_.segment<kDof>((a + 1) * kDof));
      Config grad = cs * (2 * (q - prev) - 2 * (next - q)) - e_.reward_grad.segment<kDof>(a * kDof);
      for (int j = 0; j < kDof; ++j) g[a * kDof + j] = grad[j];
    }
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Number* g) override {
    update(x, new_x);
    for (int r = 0; r < m_; ++r) g[r] = e_.clearance[r];
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Index, Ipopt::Index* row,
                  Ipopt::Index* col, Ipopt::Number* v) override {
    if (row) {
      for (int r = 0, k = 0; r < m_; ++r)
        for (int j = 0; j < kDof; ++j, ++k) row[k] = r, col[k] = (r / kNumObjects) * kDof + j;
      return true;
    }
    update(x, new_x);
    for (int r = 0, k = 0; r < m_; ++r)
      for (int j = 0; j < kDof; ++j, ++k) v[k] = e_.clearance_grad(r, j);
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn s, Ipopt::Index, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status = s;
    solution = Eigen::Map<const VectorXd>(x, n_);
  }

 private:
  // One evaluation (values and gradients) per new point, shared by all callbacks.
  void update(const Ipopt::Number* x, bool new_x) {
    if (!new_x && have_) return;
    x_ = Eigen::Map<const VectorXd>(x, n_);
    p_.evaluate(x_, true, e_);
    have_ = true;
  }
  Problem& p_;
  const JacoKinematics& kin_;
  const VectorXd& x0_;
  const int n_, m_;
  VectorXd x_;
  Evaluation e_;
  bool have_ = false;
};

struct Attempt {
  VectorXd x;
  Evaluation eval;
  int iterations = 0;
  bool converged = false;
};

// Ipopt on the whole problem from one initial trajectory.
Attempt optimise_nlp(Problem& p, const JacoKinematics& kin, const VectorXd& x0) {
  const PlannerOptions& o = p.options();
  Ipopt::SmartPtr<WholeProblem> nlp = new WholeProblem(p, kin, x0);
  {
    std::lock_guard<std::mutex> lock(ipopt_mutex());
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = quiet_ipopt();
    // Measured (docs/arm.md, "Planner"): L-BFGS with the adaptive barrier beat both the monotone
    // barrier and an exact smoothness-only Hessian, which stalled.
    app->Options()->SetStringValue("hessian_approximation", "limited-memory");
    app->Options()->SetStringValue("mu_strategy", "adaptive");
    app->Options()->SetNumericValue("tol", o.solver_tolerance);
    app->Options()->SetNumericValue("constr_viol_tol", o.constraint_tolerance * 0.1);
    app->Options()->SetIntegerValue("max_iter", 50 * o.max_convexify_iterations);
    app->Initialize();
    app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  }
  Attempt a;
  a.x = nlp->solution.size() == x0.size() ? nlp->solution : x0;
  a.iterations = nlp->iterations;
  a.converged = nlp->status == Ipopt::SUCCESS || nlp->status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
  p.evaluate(a.x, false, a.eval);
  return a;
}

// TrajOpt's Algorithm 1 from one initial trajectory.
Attempt optimise(Problem& p, const JacoKinematics& kin, VectorXd x, Ipopt::IpoptApplication& qp) {
  const PlannerOptions& o = p.options();
  Attempt a;
  Evaluation e, trial;
  p.evaluate(x, true, e);
  double mu = o.initial_penalty, trust = o.initial_trust;
  for (int pen = 0; pen < o.max_penalty_iterations; ++pen) {
    bool inner_converged = false;
    for (int it = 0; it < o.max_convexify_iterations && !inner_converged; ++it) {
      const double current = p.merit(e, mu);
      // Trust-region loop: shrink until the model's promise is kept.
      while (true) {
        Ipopt::SmartPtr<Subproblem> sub = new Subproblem(p, kin, x, e, mu, trust);
        {
          std::lock_guard<std::mutex> lock(ipopt_mutex());
          qp.OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(sub)));
        }
        ++a.iterations;
        const double predicted = current - sub->predicted_merit;
        if (!sub->ok || predicted <= o.tolerance) {
          inner_converged = true;  // the convex model cannot improve: a local optimum of the merit
          break;
        }
        p.evaluate(sub->solution, false, trial);
        const double actual = current - p.merit(trial, mu);
        if (actual / predicted > o.improve_ratio) {
          x = sub->solution;
          p.evaluate(x, true, e);
          trust = std::min(trust * 1.5, 1.0);
          break;
        }
        trust *= 0.1;  // TrajOpt's trust_shrink_ratio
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
  a.eval = std::move(e);
  return a;
}

}  // namespace

ArmPlan plan_trajectory(const JacoKinematics& kin, const Scene& scene, const Vector& theta,
                        const PlannerOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("arm planner options: " + error);
  if (theta.size() != kNumFeatures)
    throw InputError("arm plan: weights: expected " + std::to_string(kNumFeatures) + " weights, got " +
                     std::to_string(theta.size()));
  check_finite(theta, "arm plan: weights");
  auto start = std::chrono::steady_clock::now();
  Problem problem(kin, scene, theta, options);
  const int T = options.waypoints, n = problem.num_vars();
  ArmPlan out;
  if (n == 0) {  // two waypoints: nothing to optimise
    out.waypoints = {scene.start, scene.goal};
    out.features = trajectory_features(kin, scene, options.features, out.waypoints);
    out.summary.status = PlannerSummary::Status::kConverged;
    out.summary.max_violation = std::max(0.0, options.margin - min_clearance(kin, scene, out.waypoints));
    out.summary.objective = options.smoothness_weight * (scene.goal - scene.start).squaredNorm() - theta.dot(Vector(out.features));
    return out;
  }
  // Initial trajectory: the straight line in joint space; restarts perturb its interior.
  VectorXd line(n);
  for (int t = 1; t < T - 1; ++t)
    line.segment<kDof>((t - 1) * kDof) = scene.start + (scene.goal - scene.start) * (double(t) / (T - 1));
  auto qp = make_qp_solver();
  Rng rng(options.seed);
  std::normal_distribution<double> noise(0.0, options.restart_noise);
  Attempt best;
  bool have = false;
  for (int r = 0; r <= options.restarts; ++r) {
    VectorXd x0 = line;
    if (r > 0)
      for (int i = 0; i < n; ++i)
        x0[i] = std::clamp(x0[i] + noise(rng), kin.limits().lower[i % kDof], kin.limits().upper[i % kDof]);
    Attempt a = options.method == PlannerOptions::Method::kNlp ? optimise_nlp(problem, kin, x0)
                                                                 : optimise(problem, kin, x0, *qp);
    out.summary.iterations += a.iterations;
    // Keep the best: feasible before infeasible, then the lower objective.
    auto key = [&](const Attempt& t) {
      bool feasible = t.eval.max_violation <= options.constraint_tolerance;
      return std::make_pair(!feasible, options.smoothness_weight * t.eval.smooth - t.eval.reward);
    };
    if (!have || key(a) < key(best)) best = std::move(a), have = true;
  }
  out.summary.restarts_run = options.restarts;
  for (int t = 0; t < T; ++t) out.waypoints.push_back(problem.waypoint(best.x, t));
  out.features = best.eval.phi;
  out.summary.objective = options.smoothness_weight * best.eval.smooth - best.eval.reward;
  out.summary.max_violation = best.eval.max_violation;
  if (best.eval.max_violation > options.constraint_tolerance) {
    out.summary.status = PlannerSummary::Status::kInfeasible;
    out.summary.message = "clearance constraints still violated after the penalty iterations";
  } else {
    out.summary.status = best.converged ? PlannerSummary::Status::kConverged : PlannerSummary::Status::kIterationLimit;
  }
  out.summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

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

double min_clearance(const JacoKinematics& kin, const Scene& scene, const std::vector<Config>& waypoints, Object* which) {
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
