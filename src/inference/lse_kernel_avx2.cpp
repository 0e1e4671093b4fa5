// The likelihood kernel for CPUs with AVX2, four atoms per instruction. Compiled with -mavx2
// -ffp-contract=off (src/CMakeLists.txt) and called only when the CPU has AVX2 (lse_kernel()).
// Every operation is the scalar kernel's (lse_kernel.cpp), lane by lane: the same bits.
#include <immintrin.h>

#include <cmath>

#include "lse_kernel.hpp"
#include "lse_kernel_ops.hpp"

namespace ird::detail {

namespace {

// kernel_exp on four lanes.
inline __m256d exp4(__m256d x) {
  using namespace ops;
  const __m256d shifter = _mm256_set1_pd(kShifter);
  const __m256d t = _mm256_add_pd(_mm256_mul_pd(x, _mm256_set1_pd(kLog2e)), shifter);
  const __m256d n = _mm256_sub_pd(t, shifter);
  const __m256d r = _mm256_sub_pd(_mm256_sub_pd(x, _mm256_mul_pd(n, _mm256_set1_pd(kLn2Hi))),
                                  _mm256_mul_pd(n, _mm256_set1_pd(kLn2Lo)));
  __m256d p = _mm256_set1_pd(kC[0]);
  for (int j = 1; j < 12; ++j) p = _mm256_add_pd(_mm256_mul_pd(p, r), _mm256_set1_pd(kC[j]));
  const __m256d one = _mm256_set1_pd(1.0);
  p = _mm256_add_pd(_mm256_mul_pd(p, r), one);
  p = _mm256_add_pd(_mm256_mul_pd(p, r), one);
  const __m256i bits =
      _mm256_slli_epi64(_mm256_add_epi64(_mm256_castpd_si256(t), _mm256_set1_epi64x(1023 - kShifterBits)), 52);
  const __m256d y = _mm256_mul_pd(p, _mm256_castsi256_pd(bits));
  return _mm256_andnot_pd(_mm256_cmp_pd(x, _mm256_set1_pd(kMinX), _CMP_LT_OQ), y);
}

// The scalar kernel's "a > b ? a : b", lane by lane.
inline __m256d greater(__m256d a, __m256d b) { return _mm256_blendv_pd(b, a, _mm256_cmp_pd(a, b, _CMP_GT_OQ)); }

}  // namespace

double lse_avx2(const LseProblem& p, const double* theta, double* scores) {
  double total = 0.0;
  for (int t = 0; t < p.tables; ++t) {
    if (p.uses[t] == 0.0) continue;
    const int b = p.begin[t], e = p.begin[t + 1];  // e − b is a multiple of 4 (padded)
    // Scores and the lane maxima.
    __m256d m4 = _mm256_set1_pd(-HUGE_VAL);
    for (int i = b; i < e; i += 4) {
      __m256d s = _mm256_mul_pd(_mm256_loadu_pd(p.atoms + i), _mm256_set1_pd(theta[0]));
      for (int j = 1; j < p.k; ++j)
        s = _mm256_add_pd(s, _mm256_mul_pd(_mm256_loadu_pd(p.atoms + static_cast<std::ptrdiff_t>(j) * p.stride + i),
                                           _mm256_set1_pd(theta[j])));
      s = _mm256_add_pd(s, _mm256_loadu_pd(p.log_w + i));
      _mm256_storeu_pd(scores + i, s);
      m4 = greater(s, m4);
    }
    alignas(32) double m[4];
    _mm256_store_pd(m, m4);
    const double m01 = m[1] > m[0] ? m[1] : m[0], m23 = m[3] > m[2] ? m[3] : m[2];
    const double mx = m23 > m01 ? m23 : m01;
    double lse = mx;
    if (std::isfinite(mx)) {
      __m256d s4 = _mm256_setzero_pd();
      const __m256d mv = _mm256_set1_pd(mx);
      for (int i = b; i < e; i += 4) s4 = _mm256_add_pd(s4, exp4(_mm256_sub_pd(_mm256_loadu_pd(scores + i), mv)));
      alignas(32) double s[4];
      _mm256_store_pd(s, s4);
      lse = mx + std::log((s[0] + s[1]) + (s[2] + s[3]));
    }
    total = total + p.uses[t] * lse;
  }
  return total;
}

}  // namespace ird::detail
