// Arm: one plan with 25 waypoints on the first bundled training scene (examples/arm/train3.json)
// on one core, for the default planner and its alternatives; and the planner's convex QP solved
// by our block-tridiagonal interior point against Ipopt on identical problems. Target:
// BM_ArmPlan/0 ≤ 20 ms median (docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>

#include "ird/arm/arm_domain.hpp"
#include "ird/arm/block_qp.hpp"
#include "ird/arm/scene_io.hpp"
#include "ird/io/world_file.hpp"

namespace ird::bench {
namespace {

// 0: default (SCO, own QP), 1: whole-problem Ipopt (nlp), 2: SCO + 1 exploration start,
// 3: SCO with Ipopt solving every QP.
void BM_ArmPlan(benchmark::State& state) {
  static const World world = read_world(IRD_DATA_DIR "/examples/arm/train3.json");
  const auto& env = dynamic_cast<const arm::ArmEnvironment&>(*world.environments[0]);
  const arm::JacoKinematics kin;
  arm::PlannerOptions o;
  const char* labels[] = {"sco", "nlp", "sco+explore", "sco/ipopt-qp"};
  if (state.range(0) == 1) o.method = arm::PlannerOptions::Method::kNlp;
  if (state.range(0) == 2) o.exploration_starts = 1;
  if (state.range(0) == 3) o.qp_solver = arm::PlannerOptions::QpSolver::kIpopt;
  Vector theta(4);
  theta << -0.5, -0.3, -0.6, -0.2;
  int converged = 0, plans = 0;
  double objective = 0, swept = 0;
  for (auto _ : state) {
    arm::ArmPlan p = arm::plan_trajectory(kin, env.scene(), theta, o);
    converged += p.summary.status == arm::PlannerSummary::Status::kConverged;
    objective = p.summary.objective;
    swept = p.summary.min_swept_clearance;
    ++plans;
    benchmark::DoNotOptimize(p.features);
  }
  state.counters["converged_fraction"] = plans ? double(converged) / plans : 0.0;
  state.counters["objective"] = objective;
  state.counters["min_swept_clearance"] = swept;
  state.SetLabel(labels[state.range(0)]);
}
BENCHMARK(BM_ArmPlan)
    ->DenseRange(0, 3)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// Survey (docs/arm.md, "Planner"): 50 random scenes (seed 5) × θ uniform in the proxy box
// [−1, 1]⁴, planned by the default and by the whole-problem Ipopt method; counters give each
// one's converged fraction and largest violation, and how SCO's objective compares.
void BM_ArmPlanSurvey(benchmark::State& state) {
  const arm::JacoKinematics kin;
  arm::PlannerOptions sco, nlp;
  sco.exploration_starts = static_cast<int>(state.range(0));
  nlp.method = arm::PlannerOptions::Method::kNlp;
  for (auto _ : state) {
    Rng rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    int n = 50, sco_conv = 0, nlp_conv = 0, worse = 0, worse_big = 0, better = 0, sco_infeasible = 0,
        nlp_infeasible = 0;
    double sco_viol = 0, nlp_viol = 0, diff = 0, sco_s = 0, nlp_s = 0;
    for (int i = 0; i < n; ++i) {
      arm::Scene s = arm::random_scene(rng, "r", kin);
      Vector theta(4);
      for (int d = 0; d < 4; ++d) theta[d] = u(rng);
      arm::ArmPlan a = arm::plan_trajectory(kin, s, theta, sco), b = arm::plan_trajectory(kin, s, theta, nlp);
      sco_conv += a.summary.status == arm::PlannerSummary::Status::kConverged;
      sco_infeasible += a.summary.status == arm::PlannerSummary::Status::kInfeasible;
      nlp_infeasible += b.summary.status == arm::PlannerSummary::Status::kInfeasible;
      nlp_conv += b.summary.status == arm::PlannerSummary::Status::kConverged;
      sco_viol = std::max(sco_viol, a.summary.max_violation);
      nlp_viol = std::max(nlp_viol, b.summary.max_violation);
      const double d = a.summary.objective - b.summary.objective;
      diff += d / n;
      worse += d > 1e-3, worse_big += d > 0.1, better += d < -1e-3;
      sco_s += a.summary.seconds / n, nlp_s += b.summary.seconds / n;
    }
    state.counters["sco_converged"] = sco_conv;
    state.counters["sco_infeasible"] = sco_infeasible;  // swept rows violated or a collision at 40 sub-steps
    state.counters["nlp_infeasible"] = nlp_infeasible;
    state.counters["nlp_converged"] = nlp_conv;
    state.counters["sco_max_violation"] = sco_viol;
    state.counters["nlp_max_violation"] = nlp_viol;
    state.counters["mean_objective_diff"] = diff;
    state.counters["sco_worse_1e-3"] = worse;
    state.counters["sco_worse_0.1"] = worse_big;
    state.counters["sco_better_1e-3"] = better;
    state.counters["sco_mean_s"] = sco_s;
    state.counters["nlp_mean_s"] = nlp_s;
  }
}
BENCHMARK(BM_ArmPlanSurvey)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);

// The starts survey (issue 12, item 2; docs/arm.md, "Starts"): 50 random scenes (seed 5) × θ
// uniform in [−1, 1]⁴, planned with range(0) = 0: the default options (5 starts screened on a
// coarse trajectory, the best optimised in full); 1: the straight line alone (no via starts,
// no screening); 2: the default with its 5 starts each optimised in full (no screening).
// Reference: the best of that plan and of 20 starts each optimised in full (the line and 19
// noisy restarts, subproblems solved to 1e-9). Counters: the fraction within 0.02 of the
// reference (target ≥ 0.9), converged (≥ 0.98), the median CPU time per plan on this thread
// (≤ 20 ms), and the gap's median and 90th percentile. range(1): the scenes' seed.
double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void BM_ArmStartsSurvey(benchmark::State& state) {
  const arm::JacoKinematics kin;
  arm::PlannerOptions o, reference;
  if (state.range(0) == 1) o.via_starts = 0, o.screen_iterations = 0;
  if (state.range(0) == 2) o.screen_iterations = 0, o.restarts = o.screen_restarts;
  reference.restarts = 19;
  reference.via_starts = 0;
  reference.screen_iterations = 0;
  reference.qp_tolerance = 1e-9;
  const char* labels[] = {"default (screened)", "line alone", "default starts in full"};
  state.SetLabel(labels[state.range(0)]);
  for (auto _ : state) {
    Rng rng(static_cast<std::uint64_t>(state.range(1)));
    std::uniform_real_distribution<double> u(-1, 1);
    const int n = 50;
    int within = 0, converged = 0;
    std::vector<double> gaps, cpu;
    for (int i = 0; i < n; ++i) {
      arm::Scene s = arm::random_scene(rng, "r", kin);
      Vector theta(4);
      for (int d = 0; d < 4; ++d) theta[d] = u(rng);
      const double t0 = thread_cpu_seconds();
      arm::ArmPlan a = arm::plan_trajectory(kin, s, theta, o);
      cpu.push_back(thread_cpu_seconds() - t0);
      const arm::ArmPlan b = arm::plan_trajectory(kin, s, theta, reference, {a.waypoints});
      const double gap = a.summary.objective - std::min(a.summary.objective, b.summary.objective);
      gaps.push_back(gap);
      within += gap <= 0.02;
      converged += a.summary.status == arm::PlannerSummary::Status::kConverged;
    }
    std::sort(gaps.begin(), gaps.end());
    std::sort(cpu.begin(), cpu.end());
    state.counters["within_0.02"] = double(within) / n;
    state.counters["converged"] = double(converged) / n;
    state.counters["median_cpu_ms"] = 1e3 * 0.5 * (cpu[n / 2 - 1] + cpu[n / 2]);
    state.counters["gap_median"] = 0.5 * (gaps[n / 2 - 1] + gaps[n / 2]);
    state.counters["gap_p90"] = gaps[n * 9 / 10];
  }
}
BENCHMARK(BM_ArmStartsSurvey)
    ->Args({0, 5})
    ->Args({1, 5})
    ->Args({2, 5})
    ->Args({0, 6})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

// A QP shaped like the planner's: 23 blocks, smoothness Hessian plus a random PSD block per
// waypoint, 150 hinge rows, a trust-region box. Seeded, the same problem for both solvers.
arm::BlockQp planner_like_qp() {
  Rng rng(3);
  std::normal_distribution<double> n01;
  arm::BlockQp qp;
  const int N = 23;
  for (int i = 0; i < N; ++i) {
    arm::Block r;
    for (int a = 0; a < 7; ++a)
      for (int b = 0; b < 7; ++b) r(a, b) = n01(rng);
    qp.diagonal.push_back(4 * arm::Block::Identity() + 0.3 * r * r.transpose());
    if (i + 1 < N) qp.below.push_back(-2 * arm::Block::Identity());
  }
  qp.g = Vector(7 * N);
  for (int i = 0; i < 7 * N; ++i) qp.g[i] = n01(rng);
  qp.lower = Vector::Constant(7 * N, -0.2);
  qp.upper = Vector::Constant(7 * N, 0.2);
  for (int r = 0; r < 150; ++r) {
    arm::BlockQp::Row row;
    row.block = r % N;
    for (int j = 0; j < 7; ++j) row.a[j] = 0.3 * n01(rng);
    row.b = 0.02 * n01(rng);
    row.penalty = 10;
    qp.rows.push_back(row);
  }
  return qp;
}

void BM_BlockQp(benchmark::State& state) {
  static const arm::BlockQp qp = planner_like_qp();
  arm::BlockQpSolver solver;
  double objective = 0;
  for (auto _ : state) {
    Vector x = Vector::Zero(qp.g.size());
    arm::BlockQpSummary s = state.range(0) == 0 ? solver.solve(qp, x) : arm::solve_block_qp_ipopt(qp, x);
    objective = s.objective;
    benchmark::DoNotOptimize(x);
  }
  state.counters["objective"] = objective;
  state.SetLabel(state.range(0) == 0 ? "interior point (ours)" : "ipopt");
}
BENCHMARK(BM_BlockQp)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace ird::bench
