// Primal-dual interior point (Mehrotra predictor–corrector) for the block-tridiagonal QP of
// include/ird/arm/block_qp.hpp. Notation: v = (x, s); inequalities G v − h = w ≥ 0 with duals
// y ≥ 0, in four groups: rows a·x + s ≥ b, s ≥ 0, x ≥ lower, −x ≥ −upper. The Newton system
//   Q Δv − Gᵀ Δy = −r_d,  G Δv − Δw = −r_p,  Y Δw + W Δy = −r_c
// reduces with D = Y W⁻¹ to (Q + Gᵀ D G) Δv = −r_d − Gᵀ W⁻¹ (r_c + Y r_p); the s block of that
// matrix is diagonal, and eliminating it leaves H + D_lower + D_upper + Σ_r e_r a_r a_rᵀ with
// e_r = D_row D_s / (D_row + D_s), block tridiagonal like H (a row spanning blocks i, i+1 adds
// to both diagonal blocks and to the sub-diagonal block between them).
#include "ird/arm/block_qp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace ird::arm {

void BlockQp::validate() const {
  const int nb = blocks(), n = nb * kDof;
  auto fail = [](const std::string& m) { throw InputError("block QP: " + m); };
  if (nb < 1) fail("diagonal: expected at least one block");
  if (static_cast<int>(below.size()) != nb - 1) fail("below: expected blocks() - 1 blocks");
  if (g.size() != n || lower.size() != n || upper.size() != n) fail("g, lower, upper: expected 7 * blocks() entries");
  if (!g.allFinite()) fail("g: expected finite numbers");
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || !(lower[i] <= upper[i]))
      fail("lower, upper: expected finite bounds with lower <= upper (index " + std::to_string(i) + ")");
  for (const Block& d : diagonal)
    if (!d.allFinite()) fail("diagonal: expected finite blocks");
  for (const Block& d : below)
    if (!d.allFinite()) fail("below: expected finite blocks");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Row& row = rows[r];
    if (row.block < 0 || row.block >= nb) fail("rows[" + std::to_string(r) + "].block: out of range");
    if (row.spans_next && row.block + 1 >= nb) fail("rows[" + std::to_string(r) + "].spans_next: no next block");
    if (!row.a.allFinite() || !row.next.allFinite() || !std::isfinite(row.b))
      fail("rows[" + std::to_string(r) + "]: expected finite a and b");
    if (!(row.penalty > 0) || !std::isfinite(row.penalty))
      fail("rows[" + std::to_string(r) + "].penalty: expected > 0");
  }
}

Vector BlockQp::hessian_times(const Vector& x) const {
  Vector out(x.size());
  hessian_times(x, out);
  return out;
}

void BlockQp::hessian_times(const Vector& x, Vector& out) const {
  const int nb = blocks();
  out.resize(x.size());
  for (int i = 0; i < nb; ++i) {
    Config y = diagonal[i] * x.segment<kDof>(i * kDof);
    if (i > 0) y += below[i - 1] * x.segment<kDof>((i - 1) * kDof);
    if (i + 1 < nb) y += below[i].transpose() * x.segment<kDof>((i + 1) * kDof);
    out.segment<kDof>(i * kDof) = y;
  }
}

double BlockQp::objective(const Vector& x) const {
  double f = 0.5 * x.dot(hessian_times(x)) + g.dot(x);
  for (const Row& r : rows) f += r.penalty * std::max(0.0, r.b - r.dot(x));
  return f;
}

bool BlockQpOptions::IsValid(std::string* error) const {
  if (!(tolerance > 0) || !(tolerance < 1)) {
    if (error) *error = "tolerance: expected in (0, 1)";
    return false;
  }
  if (max_iterations < 1) {
    if (error) *error = "max_iterations: expected >= 1";
    return false;
  }
  return true;
}

const char* BlockQpSummary::status_name(Status s) {
  switch (s) {
    case Status::kSolved:
      return "solved";
    case Status::kIterationLimit:
      return "iteration_limit";
    case Status::kNumericalFailure:
      return "numerical_failure";
  }
  return "?";
}

BlockQpSolver::BlockQpSolver(BlockQpOptions options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("block QP options: " + error);
}

bool BlockQpSolver::factor(const BlockQp& qp) {
  // K_i = H_ii + diag(D_lower + D_upper)_i + Σ_{rows in block i} e_r a_r a_rᵀ, with e_ in e_.
  const int nb = qp.blocks(), n = nb * kDof, m = static_cast<int>(qp.rows.size());
  chol_.resize(nb);
  coupling_.resize(nb);
  for (int i = 0; i < nb; ++i) {
    chol_[i] = qp.diagonal[i];
    for (int j = 0; j < kDof; ++j) chol_[i](j, j) += d_[2 * m + i * kDof + j] + d_[2 * m + n + i * kDof + j];
  }
  below_.assign(qp.below.begin(), qp.below.end());
  for (int r = 0; r < m; ++r) {
    const BlockQp::Row& row = qp.rows[r];
    chol_[row.block].noalias() += e_[r] * row.a * row.a.transpose();
    if (row.spans_next) {
      chol_[row.block + 1].noalias() += e_[r] * row.next * row.next.transpose();
      below_[row.block].noalias() += e_[r] * row.next * row.a.transpose();
    }
  }
  // Block Cholesky: L_0 L_0ᵀ = K_0; B_i = K_{i,i−1} L_{i−1}^{−T}; L_i L_iᵀ = K_i − B_i B_iᵀ.
  for (int i = 0; i < nb; ++i) {
    if (i > 0) {
      coupling_[i] = chol_[i - 1].triangularView<Eigen::Lower>().solve(below_[i - 1].transpose()).transpose();
      chol_[i].noalias() -= coupling_[i] * coupling_[i].transpose();
    }
    Eigen::LLT<Block> llt(chol_[i]);
    if (llt.info() != Eigen::Success) return false;
    chol_[i] = llt.matrixL();
  }
  return true;
}

void BlockQpSolver::back_solve(Vector& v) const {
  // Forward: z_i = L_i⁻¹ (r_i − B_i z_{i−1}); backward: x_i = L_i^{−T} (z_i − B_{i+1}ᵀ x_{i+1}).
  const int nb = static_cast<int>(chol_.size());
  for (int i = 0; i < nb; ++i) {
    Config r = v.segment<kDof>(i * kDof);
    if (i > 0) r.noalias() -= coupling_[i] * v.segment<kDof>((i - 1) * kDof);
    v.segment<kDof>(i * kDof) = chol_[i].triangularView<Eigen::Lower>().solve(r);
  }
  for (int i = nb - 1; i >= 0; --i) {
    Config r = v.segment<kDof>(i * kDof);
    if (i + 1 < nb) r.noalias() -= coupling_[i + 1].transpose() * v.segment<kDof>((i + 1) * kDof);
    v.segment<kDof>(i * kDof) = chol_[i].transpose().triangularView<Eigen::Upper>().solve(r);
  }
}

BlockQpSummary BlockQpSolver::solve(const BlockQp& qp, Vector& x_out, Vector* row_multipliers) {
  qp.validate();
  const int nb = qp.blocks(), n = nb * kDof, m = static_cast<int>(qp.rows.size()), K = 2 * m + 2 * n;
  const auto& rows = qp.rows;
  BlockQpSummary sum;

  // G v − h for the current (x, s), into out (K).
  auto constraint_values = [&](const Vector& x, const Vector& s, Vector& out) {
    for (int r = 0; r < m; ++r) out[r] = rows[r].dot(x) + s[r] - rows[r].b;
    out.segment(m, m) = s;
    out.segment(2 * m, n) = x - qp.lower;
    out.segment(2 * m + n, n) = qp.upper - x;
  };
  // Gᵀ y into (gx, gs).
  auto transpose_times = [&](const Vector& y, Vector& gx, Vector& gs) {
    gx = y.segment(2 * m, n) - y.segment(2 * m + n, n);
    for (int r = 0; r < m; ++r) rows[r].add_to(gx, y[r]);
    gs = y.head(m) + y.segment(m, m);
  };

  // Starting point: the caller's x clamped to the box (or the box's centre), slacks that
  // satisfy the rows, every inequality slack at least a fraction of the box and unit duals
  // (half the penalty for the rows and their slacks, so the s part is dual feasible).
  x_.resize(n);
  if (x_out.size() == n && x_out.allFinite())
    x_ = x_out.cwiseMax(qp.lower).cwiseMin(qp.upper);
  else
    x_ = 0.5 * (qp.lower + qp.upper);
  s_.resize(m);
  for (int r = 0; r < m; ++r) s_[r] = std::max(0.0, rows[r].b - rows[r].dot(x_));
  w_.resize(K);
  y_.resize(K);
  constraint_values(x_, s_, w_);
  const double floor = std::max(1e-2, 0.1 * (qp.upper - qp.lower).maxCoeff());
  w_ = w_.cwiseMax(floor);
  for (int r = 0; r < m; ++r) y_[r] = y_[m + r] = 0.5 * rows[r].penalty;
  y_.tail(2 * n).setOnes();

  double scale_p = 1, scale_d = 1 + qp.g.lpNorm<Eigen::Infinity>();
  for (const auto& r : rows) scale_p = std::max(scale_p, std::abs(r.b)), scale_d = std::max(scale_d, r.penalty);
  scale_p = std::max({scale_p, qp.lower.lpNorm<Eigen::Infinity>(), qp.upper.lpNorm<Eigen::Infinity>()});

  rd_.resize(n + m), rp_.resize(K), rc_.resize(K), d_.resize(K), e_.resize(m);
  dw_.resize(K), dy_.resize(K), dw_aff_.resize(K), dy_aff_.resize(K);
  Vector gx(n), gs(m), gv(K);

  // One Newton direction for complementarity target rc_ (given the factor): dx_, ds_, dw, dy.
  auto direction = [&](Vector& dw, Vector& dy) {
    // ρ = −r_d − Gᵀ W⁻¹ (r_c + Y r_p).
    t_ = (rc_.array() + y_.array() * rp_.array()) / w_.array();
    transpose_times(t_, gx, gs);
    rhs_x_ = -rd_.head(n) - gx;
    rhs_s_ = -rd_.tail(m) - gs;
    // Δx from the reduced system, then Δs.
    dx_ = rhs_x_;
    for (int r = 0; r < m; ++r) {
      const double dsum = d_[r] + d_[m + r];
      rows[r].add_to(dx_, -(d_[r] * rhs_s_[r] / dsum));
    }
    back_solve(dx_);
    // Δs, and Δw = G Δv + r_p, Δy = −W⁻¹ (r_c + Y Δw).
    ds_.resize(m);
    for (int r = 0; r < m; ++r) {
      const double adx = rows[r].dot(dx_);
      ds_[r] = (rhs_s_[r] - d_[r] * adx) / (d_[r] + d_[m + r]);
      dw[r] = adx + ds_[r];
    }
    dw.segment(m, m) = ds_;
    dw.segment(2 * m, n) = dx_;
    dw.segment(2 * m + n, n) = -dx_;
    dw += rp_;
    dy = -(rc_.array() + y_.array() * dw.array()) / w_.array();
  };
  // Largest α ≤ 1 keeping w + αΔw ≥ 0 and y + αΔy ≥ 0.
  auto max_step = [&](const Vector& dw, const Vector& dy) {
    double a = 1;
    for (int i = 0; i < K; ++i) {
      if (dw[i] < 0) a = std::min(a, -w_[i] / dw[i]);
      if (dy[i] < 0) a = std::min(a, -y_[i] / dy[i]);
    }
    return a;
  };

  sum.status = BlockQpSummary::Status::kIterationLimit;
  for (int it = 0; it < options_.max_iterations; ++it) {
    // Residuals: r_d = Q v + c − Gᵀ y, r_p = G v − h − w, mean complementarity.
    transpose_times(y_, gx, gs);
    qp.hessian_times(x_, hx_);
    rd_.head(n) = hx_ + qp.g - gx;
    for (int r = 0; r < m; ++r) rd_[n + r] = rows[r].penalty - gs[r];
    constraint_values(x_, s_, gv);
    rp_ = gv - w_;
    const double mu = w_.dot(y_) / K;
    sum.primal_residual = rp_.lpNorm<Eigen::Infinity>();
    sum.dual_residual = rd_.lpNorm<Eigen::Infinity>();
    sum.gap = mu;
    sum.iterations = it;
    if (sum.primal_residual <= options_.tolerance * scale_p && sum.dual_residual <= options_.tolerance * scale_d &&
        mu <= options_.tolerance * scale_d * 1e-2) {
      sum.status = BlockQpSummary::Status::kSolved;
      break;
    }
    // Factor the reduced matrix for D = Y/W.
    d_ = y_.array() / w_.array();
    for (int r = 0; r < m; ++r) e_[r] = d_[r] * d_[m + r] / (d_[r] + d_[m + r]);
    if (!factor(qp)) {
      sum.status = BlockQpSummary::Status::kNumericalFailure;
      break;
    }
    // Predictor (affine scaling), then Mehrotra's centring σ = (μ_aff/μ)³ and corrector.
    rc_ = w_.cwiseProduct(y_);
    direction(dw_aff_, dy_aff_);
    const double a_aff = max_step(dw_aff_, dy_aff_);
    const double mu_aff = (w_ + a_aff * dw_aff_).dot(y_ + a_aff * dy_aff_) / K;
    const double sigma = std::pow(mu_aff / mu, 3);
    rc_.array() += dw_aff_.array() * dy_aff_.array() - sigma * mu;
    direction(dw_, dy_);
    // Step with fraction-to-the-boundary 0.99, the same length for primal and dual.
    const double alpha = std::min(1.0, 0.99 * max_step(dw_, dy_));
    // dx_, ds_ belong to the corrector direction (the last one computed).
    x_ += alpha * dx_;
    s_ += alpha * ds_;
    w_ += alpha * dw_;
    y_ += alpha * dy_;
    sum.iterations = it + 1;
  }
  x_out = x_;
  if (row_multipliers) *row_multipliers = y_.head(m);
  sum.objective = qp.objective(x_out);
  return sum;
}

}  // namespace ird::arm
