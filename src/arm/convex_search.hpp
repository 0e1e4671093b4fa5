// Internal: minimisation of a convex function on [0, 1] (a distance along a segment), shared
// by the scene's distances and its reader. Allocation-free.
#pragma once

#include <algorithm>

namespace ird::arm::detail {

/// Returns t ∈ [0, 1] minimising the convex function f to within about 1e-10 in t: golden-
/// section search (48 iterations) plus both ends, where a monotone f has its minimum.
template <class F>
double minimise_convex(const F& f) {
  constexpr double kInvPhi = 0.6180339887498949;
  constexpr int kIterations = 48;  // 0.618^48 ≈ 1e-10
  double lo = 0.0, hi = 1.0;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < kIterations; ++i) {
    // Keep the bracket holding the smaller of the two interior values.
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kInvPhi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kInvPhi * (hi - lo);
      f2 = f(x2);
    }
  }
  // The best interior point, unless an end is at least as good.
  double best_t = f1 <= f2 ? x1 : x2, best = std::min(f1, f2);
  const double f0 = f(0.0), f_end = f(1.0);
  if (f0 <= best) {
    best_t = 0.0;
    best = f0;
  }
  if (f_end < best) best_t = 1.0;
  return best_t;
}

}  // namespace ird::arm::detail
