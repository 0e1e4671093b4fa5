// The likelihood kernel (docs/algorithms.md, "The likelihood kernel"): its exp against std::exp,
// the AVX2 and scalar kernels against each other bit for bit, and both against the plain
// reference loop over std::exp.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "../../src/inference/lse_kernel.hpp"
#include "fixtures.hpp"
#include "ird/inference/likelihood.hpp"
#include "ird/inference/posterior.hpp"
#include "ird/io/world_file.hpp"

namespace ird {
namespace {

// Distance in units in the last place between two positive doubles.
long ulps(double a, double b) { return std::abs(std::bit_cast<long>(a) - std::bit_cast<long>(b)); }

TEST(LikelihoodKernel, ExpIsWithinTwoUlpsOfStdExp) {
  Rng rng(3);
  std::uniform_real_distribution<double> wide(-708.0, 0.0), near(-1.0, 0.0);
  long worst = 0, checked = 0, exact = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 ? wide(rng) : near(rng);
    const double got = detail::kernel_exp(x), want = std::exp(x);
    ASSERT_GT(got, 0.0) << x;
    worst = std::max(worst, ulps(got, want));
    exact += got == want;
    ++checked;
  }
  EXPECT_LE(worst, 2) << "worst error in ulps over " << checked << " points";
  EXPECT_GT(exact, checked / 2);  // most values are std::exp's own
  // Edges: exp(0) = 1 exactly; below −708 the kernel's 0; NaN stays NaN; −∞ gives 0.
  EXPECT_EQ(detail::kernel_exp(0.0), 1.0);
  EXPECT_EQ(detail::kernel_exp(-708.5), 0.0);
  EXPECT_EQ(detail::kernel_exp(-1e300), 0.0);
  EXPECT_EQ(detail::kernel_exp(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_TRUE(std::isnan(detail::kernel_exp(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_LE(ulps(detail::kernel_exp(-707.9), std::exp(-707.9)), 2);
}

// Tables of the bundled training set and of a two-feature world, with several β: the
// kernels see tables of many sizes (padding of 0–3 atoms) and scores of every spread.
TEST(LikelihoodKernel, DispatchTargetsGiveTheSameBitsAndMatchTheReference) {
  const World w = read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json");
  const ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 3000, 4);
  const auto tables = build_tables(w.environments, proxies, {1, false});
  Vector designed = (w.domain->proxy_space().lower + w.domain->proxy_space().upper) / 2;
  auto obs = observe_proxies(*w.domain, w.environments, std::vector<Vector>(5, designed), DesignMode::kIndependent);
  Rng rng(11);
  int compared_with_avx2 = 0, evaluations = 0;
  for (double beta : {0.5, 20.0, 400.0})
    for (JointNormaliser n : {JointNormaliser::kProduct, JointNormaliser::kJoint}) {
      const auto o = n == JointNormaliser::kJoint
                         ? observe_proxies(*w.domain, w.environments, {designed}, DesignMode::kJoint)
                         : obs;
      LogLikelihood lik(tables, o, beta, n);
      auto ws = lik.workspace();
      for (int i = 0; i < 200; ++i) {
        const Vector theta = w.domain->proxy_space().sample(rng);
        const double fast = lik(theta, ws), scalar = lik.evaluate_scalar(theta, ws),
                     reference = lik.evaluate_reference(theta, ws);
        ASSERT_TRUE(std::isfinite(fast));
        // Bit for bit: the chosen kernel (AVX2 on this CPU if it has it) and the portable one.
        ASSERT_EQ(std::bit_cast<std::uint64_t>(fast), std::bit_cast<std::uint64_t>(scalar)) << beta << " " << i;
        compared_with_avx2 += std::string(LogLikelihood::kernel_name()) == "avx2";
        // The reference: std::exp, Eigen's products, sequential sums; a few ulps of the terms.
        // The terms are the scores β θ·φ (and their log-sum-exps), so the rounding error is
        // bounded by ulps of the largest score per table, not of the result, which can be small
        // beside them (a difference of large terms).
        double scale = 1.0;
        for (const auto& t : tables) scale += beta * (t.features * theta).cwiseAbs().maxCoeff();
        EXPECT_NEAR(fast, reference, 16 * std::numeric_limits<double>::epsilon() * scale) << beta << " " << i;
        ++evaluations;
      }
    }
  EXPECT_EQ(evaluations, 3 * 2 * 200);
  // On an AVX2 machine (every machine this project runs on so far) the comparison above was
  // between two kernels; elsewhere it compared the scalar kernel with itself.
#if defined(__x86_64__)
  const bool avx2 = __builtin_cpu_supports("avx2") && std::getenv("IRD_SIMD") == nullptr;
#else
  const bool avx2 = false;
#endif
  EXPECT_EQ(compared_with_avx2, avx2 ? evaluations : 0);
}

}  // namespace
}  // namespace ird
