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
  const int* end = nullptr;       ///< per table: one past its last real atom (the rest is padding)
  int tables = 0, k = 0, stride = 0;
};

/// Σ_t uses_t · log Σ_{i in t} exp(s_i) at θ (k entries); `scores` has room for `stride`.
using LseKernel = double (*)(const LseProblem& p, const double* theta, double* scores);

double lse_scalar(const LseProblem& p, const double* theta, double* scores);
#if defined(__x86_64__)
double lse_avx2(const LseProblem& p, const double* theta, double* scores);
#endif

/// Chains advanced together (docs/algorithms.md, "Chains advanced together"): the kernel's value
/// at `count` θ at once (1 ≤ count ≤ kGroup; thetas[c] has k entries, all finite), out[c] the
/// bits lse_kernel() gives at thetas[c]. `scratch` has room for kGroup · (k + stride) doubles.
inline constexpr int kGroup = 4;
using LseGroupKernel = void (*)(const LseProblem& p, const double* const* thetas, int count, double* scratch,
                                double* out);

/// The portable one: lse_scalar at each θ in turn.
void lse_group_scalar(const LseProblem& p, const double* const* thetas, int count, double* scratch, double* out);
#if defined(__x86_64__)
/// One pass over the atoms for all θ: a lane per θ, each atom's features loaded once.
void lse_group_avx2(const LseProblem& p, const double* const* thetas, int count, double* scratch, double* out);
#endif

/// The kernel for this CPU: AVX2 when it has it (and IRD_SIMD is not "scalar"), else scalar.
LseKernel lse_kernel();
/// The grouped kernel of the same choice.
LseGroupKernel lse_group_kernel();
/// "avx2" or "scalar": which kernel lse_kernel() returns.
const char* lse_kernel_name();

/// exp(x) for x ≤ 0 as the kernels compute it (one scalar lane): 0 below −708, NaN for NaN.
double kernel_exp(double x);

}  // namespace ird::detail
