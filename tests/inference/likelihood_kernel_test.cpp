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

// The grouped kernel (chains advanced together): at 1 to 4 points in one pass, each value is the
// bits of one evaluation at that point, by the dispatched kernel (AVX2 here) and by the scalar
// one. Tables of train5 at several M and of the two-feature world (1 to many atoms per table, so
// 0 to 3 padding atoms skipped), product and joint normalisers, points over the whole box and
// on its corners (where the scores are most spread).
TEST(LikelihoodKernel, GroupedEvaluationGivesEachPointTheBitsOfOneEvaluation) {
  const World w = read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json");
  const World two = test::two_feature_world();
  Rng rng(17);
  int compared = 0, lanes_short = 0;
  for (const World* world : {&w, &two})
    for (int m : {3, 40, 3000}) {
      const auto& box = world->domain->proxy_space();
      const auto tables = build_tables(world->environments, sample_proxies(box, m, 5), {1, false});
      const Vector designed = (box.lower + box.upper) / 2;
      const int envs = static_cast<int>(world->environments.size());
      for (double beta : {0.5, 20.0, 400.0})
        for (JointNormaliser n : {JointNormaliser::kProduct, JointNormaliser::kJoint}) {
          const bool joint = n == JointNormaliser::kJoint;
          const auto o = observe_proxies(*world->domain, world->environments,
                                         joint ? std::vector<Vector>{designed} : std::vector<Vector>(envs, designed),
                                         joint ? DesignMode::kJoint : DesignMode::kIndependent);
          LogLikelihood lik(tables, o, beta, n);
          auto ws = lik.workspace();
          for (int i = 0; i < 40; ++i) {
            const int count = 1 + i % LogLikelihood::kGroup;
            std::vector<Vector> points;
            for (int c = 0; c < count; ++c) {
              Vector theta = box.sample(rng);
              if ((i + c) % 5 == 0)  // a corner of the box
                for (Eigen::Index d = 0; d < theta.size(); ++d) theta[d] = (i + d) % 2 ? box.upper[d] : box.lower[d];
              points.push_back(theta);
            }
            const Vector* ptrs[LogLikelihood::kGroup];
            for (int c = 0; c < count; ++c) ptrs[c] = &points[static_cast<std::size_t>(c)];
            double grouped[LogLikelihood::kGroup], grouped_scalar[LogLikelihood::kGroup];
            lik.evaluate_group(ptrs, count, grouped, ws);
            lik.evaluate_group_scalar(ptrs, count, grouped_scalar, ws);
            for (int c = 0; c < count; ++c) {
              const double one = lik(points[static_cast<std::size_t>(c)], ws);
              const double one_scalar = lik.evaluate_scalar(points[static_cast<std::size_t>(c)], ws);
              ASSERT_TRUE(std::isfinite(one));
              ASSERT_EQ(std::bit_cast<std::uint64_t>(grouped[c]), std::bit_cast<std::uint64_t>(one))
                  << m << " " << beta << " " << i << " " << c;
              ASSERT_EQ(std::bit_cast<std::uint64_t>(grouped_scalar[c]), std::bit_cast<std::uint64_t>(one_scalar));
              ASSERT_EQ(std::bit_cast<std::uint64_t>(grouped[c]), std::bit_cast<std::uint64_t>(one_scalar));
              ++compared;
            }
            lanes_short += count < LogLikelihood::kGroup;
          }
        }
    }
  EXPECT_EQ(compared, 2 * 3 * 3 * 2 * 10 * (1 + 2 + 3 + 4));
  EXPECT_EQ(lanes_short, 2 * 3 * 3 * 2 * 30);
}

// Synthetic tables of 1 to 9 features (the AVX2 kernels specialise 2 to 6 features and take any
// other count at run time) and 1 to 13 atoms per table, with fixed rewards: every kernel and the
// grouped ones give the same bits at every point.
TEST(LikelihoodKernel, AnyFeatureCountAndTableSizeGivesTheSameBitsGroupedOrNot) {
  Rng rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (int k : {1, 2, 3, 5, 6, 7, 9}) {
    std::vector<ProxyTable> tables;
    std::vector<Observation> obs;
    for (int t = 0; t < 4; ++t) {
      ProxyTable table;
      table.environment = "synthetic " + std::to_string(t);
      const int rows = 1 + (3 * t + k) % 13;
      table.features.resize(rows, k);
      for (int r = 0; r < rows; ++r) {
        for (int d = 0; d < k; ++d) table.features(r, d) = u(rng);
        table.counts.push_back(1 + r % 3);
        table.fixed_reward.push_back(u(rng));
        for (int c = 0; c < table.counts.back(); ++c) table.assignment.push_back(r);
      }
      obs.push_back({t, table.features.row(0).transpose(), table.fixed_reward[0]});
      tables.push_back(std::move(table));
    }
    for (double beta : {1.0, 50.0}) {
      LogLikelihood lik(tables, obs, beta);
      auto ws = lik.workspace();
      for (int i = 0; i < 50; ++i) {
        const int count = 1 + i % LogLikelihood::kGroup;
        std::vector<Vector> points(static_cast<std::size_t>(count), Vector(k));
        for (Vector& p : points)
          for (int d = 0; d < k; ++d) p[d] = 2 * u(rng);
        const Vector* ptrs[LogLikelihood::kGroup];
        for (int c = 0; c < count; ++c) ptrs[c] = &points[static_cast<std::size_t>(c)];
        double grouped[LogLikelihood::kGroup], grouped_scalar[LogLikelihood::kGroup];
        lik.evaluate_group(ptrs, count, grouped, ws);
        lik.evaluate_group_scalar(ptrs, count, grouped_scalar, ws);
        for (int c = 0; c < count; ++c) {
          const Vector& theta = points[static_cast<std::size_t>(c)];
          const double one = lik(theta, ws), one_scalar = lik.evaluate_scalar(theta, ws);
          ASSERT_TRUE(std::isfinite(one));
          ASSERT_EQ(std::bit_cast<std::uint64_t>(one), std::bit_cast<std::uint64_t>(one_scalar)) << k << " " << i;
          ASSERT_EQ(std::bit_cast<std::uint64_t>(grouped[c]), std::bit_cast<std::uint64_t>(one)) << k << " " << i;
          ASSERT_EQ(std::bit_cast<std::uint64_t>(grouped_scalar[c]), std::bit_cast<std::uint64_t>(one));
          // The reference loop: equal to the rounding of scores up to β·(2k + 1) in 4 tables.
          EXPECT_NEAR(one, lik.evaluate_reference(theta, ws), 1e-13 * beta * (2 * k + 1) * 4);
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 7 * 2 * (12 * (1 + 2 + 3 + 4) + 1 + 2));
}

}  // namespace
}  // namespace ird
