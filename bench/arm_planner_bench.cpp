// Arm: one plan with 25 waypoints on the first bundled training scene (examples/arm/train3.json),
// for each planner method, on one core. Target: ≤ 20 ms median (missed; see docs/arm.md).
#include <benchmark/benchmark.h>

#include "ird/arm/arm_domain.hpp"
#include "ird/io/world_file.hpp"

namespace ird::bench {
namespace {

void BM_ArmPlan(benchmark::State& state) {
  static const World world = read_world(IRD_DATA_DIR "/examples/arm/train3.json");
  const auto& env = dynamic_cast<const arm::ArmEnvironment&>(*world.environments[0]);
  const arm::JacoKinematics kin;
  arm::PlannerOptions o;
  o.method = state.range(0) == 0 ? arm::PlannerOptions::Method::kNlp : arm::PlannerOptions::Method::kSco;
  Vector theta(4);
  theta << -0.5, -0.3, -0.6, -0.2;
  int converged = 0, plans = 0;
  for (auto _ : state) {
    arm::ArmPlan p = arm::plan_trajectory(kin, env.scene(), theta, o);
    converged += p.summary.status == arm::PlannerSummary::Status::kConverged;
    ++plans;
    benchmark::DoNotOptimize(p.features);
  }
  state.counters["converged_fraction"] = plans ? double(converged) / plans : 0.0;
  state.SetLabel(state.range(0) == 0 ? "nlp" : "sco");
}
BENCHMARK(BM_ArmPlan)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3)->Repetitions(3)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace ird::bench
