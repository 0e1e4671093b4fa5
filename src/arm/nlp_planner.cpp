// The arm planner's `method: nlp`: the whole trajectory problem handed to Ipopt at once (a
// comparison baseline for the default SCO; built only with Ipopt, IRD_WITH_IPOPT).
#include <IpTNLP.hpp>
#include <mutex>

#include "ipopt_support.hpp"
#include "waypoint_problem.hpp"

namespace ird::arm::detail {

namespace {

// The whole problem for Ipopt: min c_s S(x) − θ·φ(x) s.t. clearance rows ≥ margin, limits.
class WholeProblem : public detail::CountingTnlp {
 public:
  WholeProblem(Problem& p, const JacoKinematics& kin, const VectorXd& x0)
      : p_(p), kin_(kin), x0_(x0), n_(p.num_vars()), m_(p.num_rows()) {}
  VectorXd solution;
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;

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
    for (int i = 0; i < n_; ++i)
      x[i] = std::clamp(x0_[i], kin_.limits().lower[i % kDof], kin_.limits().upper[i % kDof]);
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

}  // namespace

// Ipopt on the whole problem from one initial trajectory.
Attempt optimise_nlp(Problem& p, const JacoKinematics& kin, const VectorXd& x0) {
  const PlannerOptions& o = p.options();
  Ipopt::SmartPtr<WholeProblem> nlp = new WholeProblem(p, kin, x0);
  {
    std::lock_guard<std::mutex> lock(detail::ipopt_mutex());
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = detail::quiet_ipopt();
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

}  // namespace ird::arm::detail
