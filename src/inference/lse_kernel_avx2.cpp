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

// The features per atom: a template argument for the common counts (so the θ broadcasts stay in
// registers and the feature loop unrolls), 0 for any other count (p.k at run time). The order of
// the operations is the same either way.
template <int K>
int features(const LseProblem& p) {
  return K > 0 ? K : p.k;
}

template <int K>
double lse_avx2_k(const LseProblem& p, const double* theta, double* scores) {
  const int k = features<K>(p);
  double total = 0.0;
  for (int t = 0; t < p.tables; ++t) {
    if (p.uses[t] == 0.0) continue;
    const int b = p.begin[t], e = p.begin[t + 1];  // e − b is a multiple of 4 (padded)
    // Scores and the lane maxima.
    __m256d m4 = _mm256_set1_pd(-HUGE_VAL);
    for (int i = b; i < e; i += 4) {
      __m256d s = _mm256_mul_pd(_mm256_loadu_pd(p.atoms + i), _mm256_set1_pd(theta[0]));
      for (int j = 1; j < k; ++j)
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

// The grouped kernel: lane c is θ_c (lanes past `count` repeat θ_0, their results unused), one
// atom per step. Each lane performs lse_scalar's operations in lse_scalar's order: the score
// Σ_j a_ij θ_j + log w_i feature by feature; the four running maxima and the four running sums
// over the atoms i − b ≡ 0, 1, 2, 3 (mod 4), joined as lse_scalar joins them; the same exp; the
// same glibc log; the same accumulation over tables. The padding atoms are skipped: lse_scalar
// gives them the score −∞ (θ finite), which changes no maximum and adds exp(−∞) = +0 to a sum
// that is already ≥ +0, so skipping them leaves every bit as it was.
template <int K>
inline __m256d score4(const LseProblem& p, const double* tv, int i) {
  const int k = features<K>(p);
  __m256d s = _mm256_mul_pd(_mm256_set1_pd(p.atoms[i]), _mm256_loadu_pd(tv));
  for (int j = 1; j < k; ++j)
    s = _mm256_add_pd(s, _mm256_mul_pd(_mm256_set1_pd(p.atoms[static_cast<std::ptrdiff_t>(j) * p.stride + i]),
                                       _mm256_loadu_pd(tv + 4 * j)));
  return _mm256_add_pd(s, _mm256_set1_pd(p.log_w[i]));
}

template <int K>
void lse_group_avx2_k(const LseProblem& p, const double* const* thetas, int count, double* scratch, double* out) {
  const int k = features<K>(p);
  // θ_j of every lane (tv[4j + c]): a local array when K is fixed (the compiler keeps it in
  // registers), else the scratch space.
  alignas(32) double tv_fixed[4 * (K > 0 ? K : 1)];
  double* tv = K > 0 ? tv_fixed : scratch;
  double* sv = scratch + 4 * k;  // per atom of the current table, its 4 lanes' scores
  for (int j = 0; j < k; ++j)
    for (int c = 0; c < kGroup; ++c) tv[4 * j + c] = thetas[c < count ? c : 0][j];
  __m256d total = _mm256_setzero_pd();
  for (int t = 0; t < p.tables; ++t) {
    if (p.uses[t] == 0.0) continue;
    const int b = p.begin[t], e = p.end[t];
    const __m256d lowest = _mm256_set1_pd(-HUGE_VAL);
    __m256d m0 = lowest, m1 = lowest, m2 = lowest, m3 = lowest;  // atoms i − b ≡ 0, 1, 2, 3 (mod 4)
    int i = b;
    for (; i + 4 <= e; i += 4) {
      const __m256d s0 = score4<K>(p, tv, i), s1 = score4<K>(p, tv, i + 1), s2 = score4<K>(p, tv, i + 2),
                    s3 = score4<K>(p, tv, i + 3);
      double* o = sv + 4 * (i - b);
      _mm256_storeu_pd(o, s0), _mm256_storeu_pd(o + 4, s1), _mm256_storeu_pd(o + 8, s2), _mm256_storeu_pd(o + 12, s3);
      m0 = greater(s0, m0), m1 = greater(s1, m1), m2 = greater(s2, m2), m3 = greater(s3, m3);
    }
    // The last 0 to 3 atoms.
    if (i < e) {
      const __m256d s = score4<K>(p, tv, i);
      _mm256_storeu_pd(sv + 4 * (i - b), s);
      m0 = greater(s, m0);
    }
    if (i + 1 < e) {
      const __m256d s = score4<K>(p, tv, i + 1);
      _mm256_storeu_pd(sv + 4 * (i + 1 - b), s);
      m1 = greater(s, m1);
    }
    if (i + 2 < e) {
      const __m256d s = score4<K>(p, tv, i + 2);
      _mm256_storeu_pd(sv + 4 * (i + 2 - b), s);
      m2 = greater(s, m2);
    }
    const __m256d mx = greater(greater(m3, m2), greater(m1, m0));
    __m256d a0 = _mm256_setzero_pd(), a1 = a0, a2 = a0, a3 = a0;
    const double* v = sv;
    const int n = e - b;
    int q = 0;
    for (; q + 4 <= n; q += 4, v += 16) {
      a0 = _mm256_add_pd(a0, exp4(_mm256_sub_pd(_mm256_loadu_pd(v), mx)));
      a1 = _mm256_add_pd(a1, exp4(_mm256_sub_pd(_mm256_loadu_pd(v + 4), mx)));
      a2 = _mm256_add_pd(a2, exp4(_mm256_sub_pd(_mm256_loadu_pd(v + 8), mx)));
      a3 = _mm256_add_pd(a3, exp4(_mm256_sub_pd(_mm256_loadu_pd(v + 12), mx)));
    }
    if (q < n) a0 = _mm256_add_pd(a0, exp4(_mm256_sub_pd(_mm256_loadu_pd(v), mx)));
    if (q + 1 < n) a1 = _mm256_add_pd(a1, exp4(_mm256_sub_pd(_mm256_loadu_pd(v + 4), mx)));
    if (q + 2 < n) a2 = _mm256_add_pd(a2, exp4(_mm256_sub_pd(_mm256_loadu_pd(v + 8), mx)));
    alignas(32) double m[4], sum[4], lse[4];
    _mm256_store_pd(m, mx);
    _mm256_store_pd(sum, _mm256_add_pd(_mm256_add_pd(a0, a1), _mm256_add_pd(a2, a3)));
    for (int c = 0; c < kGroup; ++c) lse[c] = c < count && std::isfinite(m[c]) ? m[c] + std::log(sum[c]) : m[c];
    total = _mm256_add_pd(total, _mm256_mul_pd(_mm256_set1_pd(p.uses[t]), _mm256_load_pd(lse)));
  }
  alignas(32) double result[4];
  _mm256_store_pd(result, total);
  for (int c = 0; c < count; ++c) out[c] = result[c];
}

}  // namespace

double lse_avx2(const LseProblem& p, const double* theta, double* scores) {
  switch (p.k) {
    case 2:
      return lse_avx2_k<2>(p, theta, scores);
    case 3:
      return lse_avx2_k<3>(p, theta, scores);
    case 4:
      return lse_avx2_k<4>(p, theta, scores);
    case 5:
      return lse_avx2_k<5>(p, theta, scores);
    case 6:
      return lse_avx2_k<6>(p, theta, scores);
    default:
      return lse_avx2_k<0>(p, theta, scores);
  }
}

void lse_group_avx2(const LseProblem& p, const double* const* thetas, int count, double* scratch, double* out) {
  switch (p.k) {
    case 2:
      return lse_group_avx2_k<2>(p, thetas, count, scratch, out);
    case 3:
      return lse_group_avx2_k<3>(p, thetas, count, scratch, out);
    case 4:
      return lse_group_avx2_k<4>(p, thetas, count, scratch, out);
    case 5:
      return lse_group_avx2_k<5>(p, thetas, count, scratch, out);
    case 6:
      return lse_group_avx2_k<6>(p, thetas, count, scratch, out);
    default:
      return lse_group_avx2_k<0>(p, thetas, count, scratch, out);
  }
}

}  // namespace ird::detail
