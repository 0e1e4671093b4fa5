// The block-tridiagonal QP of block_qp.hpp handed to Ipopt, in the slack form the interior
// point solver uses (variables x, s; rows a·x + s ≥ b; s ≥ 0; box bounds), so both solve the
// identical problem. For tests and benchmarks only.
#include <IpTNLP.hpp>
#include <algorithm>

#include "ipopt_support.hpp"
#include "ird/arm/block_qp.hpp"

namespace ird::arm {

namespace detail {

std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> quiet_ipopt() {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  return app;
}

}  // namespace detail

namespace {

class QpTnlp : public detail::CountingTnlp {
 public:
  QpTnlp(const BlockQp& qp, const Vector& x0)
      : qp_(qp), x0_(x0), n_(qp.blocks() * kDof), m_(static_cast<int>(qp.rows.size())) {}
  Vector solution, multipliers;
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_ + m_, m = m_, nnz_jac = m_ * (kDof + 1), style = C_STYLE;
    for (const auto& r : qp_.rows) nnz_jac += r.spans_next ? kDof : 0;
    nnz_h = qp_.blocks() * kDof * (kDof + 1) / 2 + (qp_.blocks() - 1) * kDof * kDof;  // lower triangle
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    for (int i = 0; i < n_; ++i) xl[i] = qp_.lower[i], xu[i] = qp_.upper[i];
    for (int r = 0; r < m_; ++r) xl[n_ + r] = 0, xu[n_ + r] = 2e19, gl[r] = qp_.rows[r].b, gu[r] = 2e19;
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    for (int i = 0; i < n_; ++i)
      x[i] = x0_.size() == n_ ? std::clamp(x0_[i], qp_.lower[i], qp_.upper[i]) : 0.5 * (qp_.lower[i] + qp_.upper[i]);
    for (int r = 0; r < m_; ++r) {
      const auto& row = qp_.rows[r];
      const double lin = row.dot(Eigen::Map<const Vector>(x, n_));
      x[n_ + r] = std::max(0.0, row.b - lin) + 1e-3;
    }
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number& f) override {
    Eigen::Map<const Vector> x(z, n_);
    f = 0.5 * x.dot(qp_.hessian_times(x)) + qp_.g.dot(x);
    for (int r = 0; r < m_; ++r) f += qp_.rows[r].penalty * z[n_ + r];
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number* g) override {
    Eigen::Map<const Vector> x(z, n_);
    Eigen::Map<Vector>(g, n_) = qp_.hessian_times(x) + qp_.g;
    for (int r = 0; r < m_; ++r) g[n_ + r] = qp_.rows[r].penalty;
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Index, Ipopt::Number* g) override {
    for (int r = 0; r < m_; ++r) {
      const auto& row = qp_.rows[r];
      g[r] = z[n_ + r] + row.dot(Eigen::Map<const Vector>(z, n_));
    }
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* row,
                  Ipopt::Index* col, Ipopt::Number* v) override {
    for (int r = 0, k = 0; r < m_; ++r) {
      const auto& rr = qp_.rows[r];
      for (int j = 0; j < kDof; ++j, ++k) {
        if (row)
          row[k] = r, col[k] = rr.block * kDof + j;
        else
          v[k] = rr.a[j];
      }
      for (int j = 0; rr.spans_next && j < kDof; ++j, ++k) {
        if (row)
          row[k] = r, col[k] = (rr.block + 1) * kDof + j;
        else
          v[k] = rr.next[j];
      }
      if (row)
        row[k] = r, col[k] = n_ + r;
      else
        v[k] = 1.0;
      ++k;
    }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number factor, Ipopt::Index, const Ipopt::Number*, bool,
              Ipopt::Index, Ipopt::Index* row, Ipopt::Index* col, Ipopt::Number* v) override {
    int k = 0;
    for (int b = 0; b < qp_.blocks(); ++b) {
      for (int i = 0; i < kDof; ++i)
        for (int j = 0; j <= i; ++j, ++k) {
          if (row)
            row[k] = b * kDof + i, col[k] = b * kDof + j;
          else
            v[k] = factor * qp_.diagonal[b](i, j);
        }
      if (b + 1 < qp_.blocks())
        for (int i = 0; i < kDof; ++i)
          for (int j = 0; j < kDof; ++j, ++k) {
            if (row)
              row[k] = (b + 1) * kDof + i, col[k] = b * kDof + j;
            else
              v[k] = factor * qp_.below[b](i, j);
          }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn s, Ipopt::Index, const Ipopt::Number* z, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number* lambda,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status = s;
    multipliers = Eigen::Map<const Vector>(lambda, m_);
    solution = Eigen::Map<const Vector>(z, n_);
  }

 private:
  const BlockQp& qp_;
  const Vector& x0_;
  const int n_, m_;
};

}  // namespace

BlockQpSummary solve_block_qp_ipopt(const BlockQp& qp, Vector& x, double tolerance, Vector* row_multipliers) {
  qp.validate();
  Ipopt::SmartPtr<QpTnlp> nlp = new QpTnlp(qp, x);
  {
    std::lock_guard<std::mutex> lock(detail::ipopt_mutex());
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = detail::quiet_ipopt();
    app->Options()->SetStringValue("hessian_constant", "yes");
    app->Options()->SetStringValue("jac_c_constant", "yes");
    app->Options()->SetStringValue("jac_d_constant", "yes");
    app->Options()->SetStringValue("mu_strategy", "adaptive");
    app->Options()->SetNumericValue("tol", tolerance);
    app->Options()->SetIntegerValue("max_iter", 200);
    app->Initialize();
    app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  }
  BlockQpSummary sum;
  sum.iterations = nlp->iterations;
  sum.status = nlp->status == Ipopt::SUCCESS || nlp->status == Ipopt::STOP_AT_ACCEPTABLE_POINT
                   ? BlockQpSummary::Status::kSolved
                   : BlockQpSummary::Status::kIterationLimit;
  if (nlp->solution.size() == qp.blocks() * kDof) x = nlp->solution.cwiseMax(qp.lower).cwiseMin(qp.upper);
  // Ipopt's Lagrangian is f + λᵀg, so a row pressing on its lower bound has λ ≤ 0.
  if (row_multipliers)
    *row_multipliers = nlp->multipliers.size() == static_cast<Eigen::Index>(qp.rows.size())
                           ? Vector((-nlp->multipliers).cwiseMax(0.0))
                           : Vector::Zero(static_cast<Eigen::Index>(qp.rows.size()));
  sum.objective = qp.objective(x);
  return sum;
}

}  // namespace ird::arm
