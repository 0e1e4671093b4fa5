// The likelihood kernel's scalar implementation, and the choice of kernel at run time.
// Compiled with -ffp-contract=off (src/CMakeLists.txt): its bits must equal the AVX2 kernel's.
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "lse_kernel.hpp"
#include "lse_kernel_ops.hpp"

namespace ird::detail {

double kernel_exp(double x) {
  using namespace ops;
  // n = round(x / ln 2) in t's low mantissa bits; r = x − n ln 2 in two parts.
  const double t = x * kLog2e + kShifter;
  const double n = t - kShifter;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  // exp(r): Taylor polynomial of degree 13, Horner.
  double p = kC[0];
  for (int j = 1; j < 12; ++j) p = p * r + kC[j];
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2^n from the exponent bits; below kMinX the result is 0 (NaN stays NaN).
  const auto e = static_cast<std::uint64_t>(std::bit_cast<std::int64_t>(t) - kShifterBits + 1023) << 52;
  const double y = p * std::bit_cast<double>(e);
  return x < kMinX ? 0.0 : y;
}

double lse_scalar(const LseProblem& p, const double* theta, double* scores) {
  double total = 0.0;
  for (int t = 0; t < p.tables; ++t) {
    if (p.uses[t] == 0.0) continue;
    const int b = p.begin[t], e = p.begin[t + 1];
    // Scores: Σ_j a_ij θ_j in feature order, then + log w_i.
    for (int i = b; i < e; ++i) {
      double s = p.atoms[i] * theta[0];
      for (int j = 1; j < p.k; ++j) s = s + p.atoms[static_cast<std::ptrdiff_t>(j) * p.stride + i] * theta[j];
      scores[i] = s + p.log_w[i];
    }
    // Maximum per lane (i − b mod 4), then of the lanes, as the AVX2 kernel does.
    double m4[4];
    for (double& m : m4) m = -std::numeric_limits<double>::infinity();
    for (int i = b; i < e; ++i) m4[(i - b) & 3] = scores[i] > m4[(i - b) & 3] ? scores[i] : m4[(i - b) & 3];
    const double m01 = m4[1] > m4[0] ? m4[1] : m4[0], m23 = m4[3] > m4[2] ? m4[3] : m4[2];
    const double m = m23 > m01 ? m23 : m01;
    double lse = m;
    if (std::isfinite(m)) {
      // Σ exp(s_i − m) in four lane sums, joined pairwise.
      double s4[4] = {0.0, 0.0, 0.0, 0.0};
      for (int i = b; i < e; ++i) s4[(i - b) & 3] = s4[(i - b) & 3] + kernel_exp(scores[i] - m);
      lse = m + std::log((s4[0] + s4[1]) + (s4[2] + s4[3]));
    }
    total = total + p.uses[t] * lse;
  }
  return total;
}

void lse_group_scalar(const LseProblem& p, const double* const* thetas, int count, double* scratch, double* out) {
  for (int c = 0; c < count; ++c) out[c] = lse_scalar(p, thetas[c], scratch);
}

LseKernel lse_kernel() {
  static const LseKernel chosen = []() -> LseKernel {
    // IRD_SIMD=scalar forces the portable kernel (the two give the same bits; for comparisons).
    const char* env = std::getenv("IRD_SIMD");
    if (env && std::strcmp(env, "scalar") == 0) return &lse_scalar;
#if defined(__x86_64__)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) return &lse_avx2;
#endif
    return &lse_scalar;
  }();
  return chosen;
}

LseGroupKernel lse_group_kernel() {
#if defined(__x86_64__)
  if (lse_kernel() == &lse_avx2) return &lse_group_avx2;
#endif
  return &lse_group_scalar;
}

const char* lse_kernel_name() { return lse_kernel() == &lse_scalar ? "scalar" : "avx2"; }

}  // namespace ird::detail
