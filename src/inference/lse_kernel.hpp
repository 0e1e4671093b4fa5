// The likelihood's hot loop (docs/algorithms.md, "The likelihood kernel"): per table, the
// log-sum-exp of the scores s_i = Σ_j a_ij θ_j + log w_i of its atoms. One exact sequence of
// double operations, implemented twice: a portable scalar one and an AVX2 one picked at run time
// when the CPU has AVX2. Both give the same bits on every input (no FMA contraction, the same
// exp polynomial, the same summation order), so results never depend on the machine.
#pragma once

#include <cstdint>

namespace ird::detail {

/// Atoms of all tables, structure of arrays: table t's atoms are columns [begin[t], begin[t+1])
/// of `atoms` (k rows, `stride` columns, row j holding feature j of every atom), each table's
/// block padded to a multiple of 4 columns with zero features and log-weight −∞ (their exp is 0).
struct LseProblem {
  const double* atoms = nullptr;  ///< k × stride, row-major
  const double* log_w = nullptr;  ///< stride
  const int* begin = nullptr;     ///< tables + 1 offsets, multiples of 4
  const double* uses = nullptr;   ///< per table: weight of its log Ẑ (0: skipped)
  int tables = 0, k = 0, stride = 0;
};

/// Σ_t uses_t · log Σ_{i in t} exp(s_i) at θ (k entries); `scores` has room for `stride`.
using LseKernel = double (*)(const LseProblem& p, const double* theta, double* scores);

double lse_scalar(const LseProblem& p, const double* theta, double* scores);
#if defined(__x86_64__)
double lse_avx2(const LseProblem& p, const double* theta, double* scores);
#endif

/// The kernel for this CPU: AVX2 when it has it (and IRD_SIMD is not "scalar"), else scalar.
LseKernel lse_kernel();
/// "avx2" or "scalar": which kernel lse_kernel() returns.
const char* lse_kernel_name();

/// exp(x) for x ≤ 0 as the kernels compute it (one scalar lane): 0 below −708, NaN for NaN.
double kernel_exp(double x);

}  // namespace ird::detail
