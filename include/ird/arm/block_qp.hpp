// A convex QP with a block-tridiagonal Hessian (7 × 7 blocks, one per waypoint), box bounds and
// ℓ1 hinge penalties on rows that each touch one block or two consecutive ones (a swept
// collision between two waypoints): TrajOpt's convex subproblem,
//   minimise   ½ xᵀ H x + gᵀ x + Σ_r μ_r · max(0, b_r − a_rᵀ x_{block(r)} − n_rᵀ x_{block(r)+1})
//   subject to lower ≤ x ≤ upper.
// Solved by a primal-dual interior point method (Mehrotra predictor–corrector) on the slack
// form (s_r ≥ 0, a_rᵀ x + s_r ≥ b_r). Every Newton system reduces exactly to one
// block-tridiagonal system in x, factored by block Cholesky in O(N · 7³): a row adds to its
// diagonal blocks and, spanning two, to the sub-diagonal block between them. Pure Eigen, no global state: safe to call
// from many threads, each with its own solver object.
#pragma once

#include <string>
#include <vector>

#include "ird/arm/kinematics.hpp"
#include "ird/config.hpp"
#include "ird/core/common.hpp"

namespace ird::arm {

using Block = Eigen::Matrix<double, kDof, kDof>;

/// The QP's data; x has blocks() · 7 entries, block i being entries 7i .. 7i + 6.
struct BlockQp {
  struct Row {
    int block = 0;  ///< which block of x the row touches (the first of two)
    Config a = Config::Zero();
    Config next = Config::Zero();  ///< coefficients on block + 1 when spans_next
    bool spans_next = false;
    double b = 0;        ///< the row asks a·x_block (+ next·x_{block+1}) ≥ b
    double penalty = 1;  ///< μ_r > 0: price per unit of violation
    double dot(const Vector& x) const {
      double v = a.dot(x.segment<kDof>(block * kDof));
      if (spans_next) v += next.dot(x.segment<kDof>((block + 1) * kDof));
      return v;
    }
    /// out += scale · (the row's coefficients, spread over x's layout).
    void add_to(Vector& out, double scale) const {
      out.segment<kDof>(block * kDof) += scale * a;
      if (spans_next) out.segment<kDof>((block + 1) * kDof) += scale * next;
    }
  };
  std::vector<Block> diagonal;  ///< H_ii, N blocks (symmetric; H must be positive semidefinite)
  std::vector<Block> below;     ///< H_{i+1,i}, N − 1 blocks
  Vector g;                     ///< 7N
  Vector lower, upper;          ///< 7N, finite, lower ≤ upper
  std::vector<Row> rows;

  int blocks() const { return static_cast<int>(diagonal.size()); }
  /// Throws InputError naming the first inconsistent field (sizes, bounds, penalties).
  void validate() const;
  /// ½ xᵀHx + gᵀx + Σ μ_r max(0, b_r − a_r·x): the penalised objective at x.
  double objective(const Vector& x) const;
  /// Hx (7N).
  Vector hessian_times(const Vector& x) const;
  void hessian_times(const Vector& x, Vector& out) const;  ///< the same into out, no allocation once sized
};

struct BlockQpOptions {
  double tolerance = 1e-9;  ///< relative primal, dual and complementarity tolerance
  int max_iterations = 60;  ///< Mehrotra iterations; typical solves take 10–25
  bool IsValid(std::string* error) const;
};

struct BlockQpSummary {
  enum class Status { kSolved, kIterationLimit, kNumericalFailure };
  Status status = Status::kIterationLimit;
  int iterations = 0;
  double objective = 0;        ///< BlockQp::objective at the returned x
  double primal_residual = 0;  ///< ∞-norm of the last primal residual
  double dual_residual = 0;    ///< ∞-norm of the last dual residual
  double gap = 0;              ///< mean complementarity
  static const char* status_name(Status s);
};

/// Interior point solver with a reusable workspace (allocates only when the problem grows).
class BlockQpSolver {
 public:
  explicit BlockQpSolver(BlockQpOptions options = {});
  /// Solves `qp`; x gets the solution (7N), row_multipliers (if not null) the rows' duals
  /// (0 ≤ y_r ≤ μ_r). Throws InputError for inconsistent data; a poor solve is a status.
  BlockQpSummary solve(const BlockQp& qp, Vector& x, Vector* row_multipliers = nullptr);

 private:
  // Block-tridiagonal Cholesky of the reduced Newton matrix, then a solve with it.
  bool factor(const BlockQp& qp);
  void back_solve(Vector& v) const;

  BlockQpOptions options_;
  // Iterates: x (n), s (m); inequality slacks w and duals y in the order rows (a·x + s ≥ b),
  // s ≥ 0, x ≥ lower, x ≤ upper (sizes m, m, n, n).
  Vector x_, s_, w_, y_;
  Vector rd_, rp_, rc_, dx_, ds_, dw_, dy_, dw_aff_, dy_aff_, rhs_x_, rhs_s_, d_, e_, t_, hx_;
  std::vector<Block> chol_, coupling_;  // L_i (lower-triangular) and B_i = K_{i,i−1} L_{i−1}^{−T}
  std::vector<Block> below_;            // K_{i+1,i}: H's plus the two-block rows' terms
};

#if IRD_HAVE_IPOPT
/// The same QP handed to Ipopt (MUMPS), for comparisons in tests and benchmarks. Serialised by
/// the planner's process-wide Ipopt mutex. Returns the summary with objective and status
/// (kSolved on Ipopt's success); row_multipliers as for BlockQpSolver::solve. Only in builds
/// with Ipopt (ird/config.hpp).
BlockQpSummary solve_block_qp_ipopt(const BlockQp& qp, Vector& x, double tolerance = 1e-9,
                                    Vector* row_multipliers = nullptr);
#endif

}  // namespace ird::arm
