// The planner's starts (docs/arm.md, "Starts"): via starts through the end-effector points
// the reward favours, and starts planned in parallel with the same plan for any thread count.
// The 50-scene survey against the best of 20 starts, with times, is BM_ArmStartsSurvey in
// bench/arm_planner_bench.cpp.
#include <gtest/gtest.h>

#include <cstdio>

#include "ird/arm/planner.hpp"
#include "ird/arm/scene_io.hpp"

namespace ird::arm {
namespace {

struct SurveyProblem {
  Scene scene;
  Vector theta;
};

// Random scenes × θ uniform in the proxy box [−1, 1]⁴, seeded.
std::vector<SurveyProblem> problems(int n, std::uint64_t seed, const JacoKinematics& kin) {
  Rng rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<SurveyProblem> out;
  for (int i = 0; i < n; ++i) {
    SurveyProblem p{random_scene(rng, "r" + std::to_string(i), kin), Vector(4)};
    for (int d = 0; d < 4; ++d) p.theta[d] = u(rng);
    out.push_back(std::move(p));
  }
  return out;
}

TEST(ArmStarts, ViaStartsAreNeverWorseAndSometimesMuchBetter) {
  const JacoKinematics kin;
  PlannerOptions line;  // the line alone, every start optimised in full
  line.via_starts = 0;
  line.screen_iterations = 0;
  PlannerOptions via = line;
  via.via_starts = 2;
  int better = 0, ran = 0, compared = 0;
  for (const auto& p : problems(8, 5, kin)) {
    const ArmPlan a = plan_trajectory(kin, p.scene, p.theta, line), b = plan_trajectory(kin, p.scene, p.theta, via);
    if (a.summary.status != PlannerSummary::Status::kInfeasible) {
      EXPECT_NE(b.summary.status, PlannerSummary::Status::kInfeasible);
    }
    // The straight line is still the first start, and the best start is kept (unless the line
    // was infeasible and a's plan came from a rescue start, which b, feasible, did not run).
    if (a.summary.restarts_run == 0) {
      EXPECT_LE(b.summary.objective, a.summary.objective + 1e-12);
      ++compared;
    }
    EXPECT_LE(b.summary.via_starts_run, 2);
    ran += b.summary.via_starts_run;
    if (b.summary.objective < a.summary.objective - 0.1) {
      ++better;
      EXPECT_GT(b.summary.best_start, 0);  // a via start gave the plan
    }
  }
  std::printf("via starts: %d of 16 ran, %d of 8 plans better by > 0.1\n", ran, better);
  EXPECT_GE(compared, 6);
  EXPECT_GE(ran, 12);    // IK found the via points in most scenes
  EXPECT_GE(better, 2);  // 8 problems of the survey's 50: the line's basin was 0.1 worse in several
}

TEST(ArmStarts, SamePlanForAnyNumberOfStartThreads) {
  const JacoKinematics kin;
  PlannerOptions o;
  o.via_starts = 2;
  o.restarts = 2;
  o.exploration_starts = 1;
  for (const auto& p : problems(3, 11, kin)) {
    o.start_threads = 1;
    const ArmPlan a = plan_trajectory(kin, p.scene, p.theta, o);
    o.start_threads = 3;
    const ArmPlan b = plan_trajectory(kin, p.scene, p.theta, o);
    ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
    for (std::size_t t = 0; t < a.waypoints.size(); ++t) EXPECT_TRUE(a.waypoints[t] == b.waypoints[t]);
    EXPECT_EQ(a.summary.objective, b.summary.objective);
    EXPECT_EQ(a.summary.iterations, b.summary.iterations);
    EXPECT_EQ(a.summary.best_start, b.summary.best_start);
    EXPECT_EQ(a.summary.restarts_run, 2);
    EXPECT_EQ(a.summary.exploration_starts_run, 1);
  }
}

TEST(ArmStarts, ScreenedStartsFindAboutWhatTheSameStartsInFullFind) {
  // The default screens its 5 starts (line, 2 via, 2 noisy) on a coarse trajectory, races the
  // best 2 on a finer one and optimises the winner in full; the same 5 starts each optimised in
  // full are the comparison. Screening may pick a worse basin, but rarely; and it beats the
  // line alone.
  const JacoKinematics kin;
  PlannerOptions screened, full, line;
  full.screen_iterations = 0;
  full.restarts = 2;  // the screen restarts' count, as full restarts (another noise stream)
  line.screen_iterations = 0;
  line.via_starts = 0;
  int close = 0, worse = 0, beats_line = 0, fewer = 0, n = 0;
  for (const auto& p : problems(8, 7, kin)) {
    const ArmPlan a = plan_trajectory(kin, p.scene, p.theta, screened),
                  b = plan_trajectory(kin, p.scene, p.theta, full), c = plan_trajectory(kin, p.scene, p.theta, line);
    ++n;
    EXPECT_EQ(a.summary.screen_restarts_run, 2);
    EXPECT_EQ(b.summary.screen_restarts_run, 0);
    EXPECT_GT(a.summary.screen_iterations, 0);
    EXPECT_EQ(b.summary.screen_iterations, 0);
    EXPECT_NE(a.summary.status, PlannerSummary::Status::kInfeasible);
    close += a.summary.objective <= b.summary.objective + 0.02;
    worse += a.summary.objective > b.summary.objective + 0.5;
    beats_line += a.summary.objective < c.summary.objective - 0.1;
    // Fewer full-size subproblems: one start optimised in full instead of five (the race's
    // subproblems count as the screening's).
    fewer += a.summary.iterations - a.summary.screen_iterations < b.summary.iterations;
  }
  std::printf(
      "screened vs 5 starts in full: %d of %d within 0.02, %d worse by > 0.5; %d better than the line by > 0.1\n",
      close, n, worse, beats_line);
  EXPECT_GE(close, 6);
  EXPECT_LE(worse, 1);
  EXPECT_GE(beats_line, 1);
  EXPECT_GE(fewer, 7);
}

TEST(ArmStarts, TheRaceCostsLessThanBothKeptStartsInFullAndFindsAboutAsMuch) {
  // The default keeps 2 screened starts and races them (race_iterations subproblems on
  // race_waypoints waypoints) before one goes on in full; race_iterations 0 optimises both
  // kept starts in full, the comparison.
  const JacoKinematics kin;
  PlannerOptions raced, both;
  both.race_iterations = 0;
  int close = 0, worse = 0, fewer = 0, n = 0;
  for (const auto& p : problems(8, 9, kin)) {
    const ArmPlan a = plan_trajectory(kin, p.scene, p.theta, raced), b = plan_trajectory(kin, p.scene, p.theta, both);
    ++n;
    EXPECT_NE(a.summary.status, PlannerSummary::Status::kInfeasible);
    close += a.summary.objective <= b.summary.objective + 0.02;
    worse += a.summary.objective > b.summary.objective + 0.5;
    // The race adds subproblems to the screening's count, and leaves one full optimisation.
    EXPECT_GT(a.summary.screen_iterations, b.summary.screen_iterations);
    fewer += a.summary.iterations - a.summary.screen_iterations < b.summary.iterations - b.summary.screen_iterations;
  }
  std::printf("raced vs both kept in full: %d of %d within 0.02, %d worse by > 0.5, %d with fewer full-size QPs\n",
              close, n, worse, fewer);
  EXPECT_GE(close, 6);
  EXPECT_LE(worse, 1);
  EXPECT_GE(fewer, 6);
}

TEST(ArmStarts, BadStartSettingsNameTheField) {
  PlannerOptions o;
  std::string error;
  o.via_starts = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("via_starts"), std::string::npos) << error;
  o = {};
  o.start_threads = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("start_threads"), std::string::npos) << error;
  for (auto set :
       {+[](PlannerOptions& p) { p.screen_waypoints = 2; }, +[](PlannerOptions& p) { p.screen_keep = 0; },
        +[](PlannerOptions& p) { p.screen_iterations = -1; }, +[](PlannerOptions& p) { p.qp_tolerance = 0; },
        +[](PlannerOptions& p) { p.screen_restarts = -2; }, +[](PlannerOptions& p) { p.race_iterations = -1; },
        +[](PlannerOptions& p) { p.race_waypoints = 2; }}) {
    o = {};
    set(o);
    EXPECT_FALSE(o.IsValid(&error));
    EXPECT_TRUE(error.find("screen_") != std::string::npos || error.find("race_") != std::string::npos ||
                error.find("qp_tolerance") != std::string::npos)
        << error;
  }
}

}  // namespace
}  // namespace ird::arm
