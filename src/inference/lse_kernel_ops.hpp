// The exact operations of the likelihood kernel, shared by its scalar and AVX2 translation units
// (lse_kernel.cpp, lse_kernel_avx2.cpp; both compiled with -ffp-contract=off, so a·b + c stays a
// rounded product and a rounded sum). Written once over a "lane" type V: double, or __m256d.
#pragma once

#include <cstdint>

namespace ird::detail::ops {

// exp(x), x ≤ 0: x = n ln2 + r with n = round(x / ln2) (by the 1.5·2^52 trick, round to even),
// r = (x − n·ln2_hi) − n·ln2_lo, |r| ≤ ln2/2; exp(r) by its Taylor polynomial of degree 13 in
// Horner form (truncation below 2e-18 relative); times 2^n built in the exponent bits. Below
// −708 (where 2^n leaves the normal range) the result is 0: next to the sum's largest term, 1,
// such terms are below 1e-307 and cannot change it.
inline constexpr double kLog2e = 1.4426950408889634;
inline constexpr double kLn2Hi = 0.693145751953125;          // 22 significant bits: n·kLn2Hi is exact
inline constexpr double kLn2Lo = 1.42860682030941723212e-6;  // ln 2 − kLn2Hi
inline constexpr double kShifter = 6755399441055744.0;       // 1.5 · 2^52
inline constexpr double kMinX = -708.0;
inline constexpr std::int64_t kShifterBits = 0x4338000000000000LL;
// 1/j!, j = 13 .. 2 (the Horner order); then 1, 1.
inline constexpr double kC[12] = {1.0 / 6227020800.0, 1.0 / 479001600.0, 1.0 / 39916800.0, 1.0 / 3628800.0,
                                  1.0 / 362880.0,     1.0 / 40320.0,     1.0 / 5040.0,     1.0 / 720.0,
                                  1.0 / 120.0,        1.0 / 24.0,        1.0 / 6.0,        0.5};

}  // namespace ird::detail::ops
