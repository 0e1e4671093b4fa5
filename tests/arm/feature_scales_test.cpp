// The arm features' scales (docs/arm.md, "Features", issue 12 item 3): over random scenes ×
// random θ in the proxy box, each feature's range over the plans of a scene must be comparable
// to the others', so that one weight box [−1, 1]⁴ means the same for every feature.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "ird/arm/planner.hpp"
#include "ird/arm/scene_io.hpp"
#include "support/sanitized.hpp"

namespace ird::arm {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

TEST(FeatureScales, RangesOverPlansAreComparable) {
  const JacoKinematics kin;
  const PlannerOptions options;
  const int scenes = test::full_or_sanitized(12, 2), thetas = test::full_or_sanitized(8, 3);
  Rng rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  // Per feature: the range (max − min) over one scene's plans, one entry per scene; and the
  // smallest and largest value over every plan.
  std::array<std::vector<double>, kNumFeatures> ranges;
  FeatureVec lo = FeatureVec::Constant(1e300), hi = FeatureVec::Constant(-1e300);
  int plans = 0;
  for (int s = 0; s < scenes; ++s) {
    const Scene scene = random_scene(rng, "r" + std::to_string(s), kin);
    FeatureVec slo = FeatureVec::Constant(1e300), shi = FeatureVec::Constant(-1e300);
    for (int k = 0; k < thetas; ++k) {
      Vector theta(kNumFeatures);
      for (int d = 0; d < kNumFeatures; ++d) theta[d] = u(rng);
      const ArmPlan plan = plan_trajectory(kin, scene, theta, options);
      if (plan.summary.status == PlannerSummary::Status::kInfeasible) continue;
      ++plans;
      slo = slo.cwiseMin(plan.features), shi = shi.cwiseMax(plan.features);
    }
    lo = lo.cwiseMin(slo), hi = hi.cwiseMax(shi);
    for (int f = 0; f < kNumFeatures; ++f) ranges[f].push_back(shi[f] - slo[f]);
  }
  ASSERT_GE(plans, scenes * thetas * 9 / 10);
  std::array<double, kNumFeatures> med{};
  for (int f = 0; f < kNumFeatures; ++f) {
    med[f] = median(ranges[f]);
    std::printf("%-6s values %.3f .. %.3f, median range over a scene's plans %.3f\n", feature_names()[f], lo[f], hi[f],
                med[f]);
  }
  const auto [smallest, largest] = std::minmax_element(med.begin(), med.end());
  std::printf("largest / smallest median range: %.2f (%d plans)\n", *largest / *smallest, plans);
  if (!test::kSanitized) {
    EXPECT_GT(*smallest, 0.0);
    EXPECT_LE(*largest / *smallest, 3.0);  // comparable: within a factor of 3
  }
}

}  // namespace
}  // namespace ird::arm
