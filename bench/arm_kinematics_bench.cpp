// Arm: forward kinematics of all 9 frames plus the end effector's point Jacobian (3 × 7), the
// inner step of the planner's features and constraints. Configurations cycle over kConfigs
// seeded draws inside the joint limits. Target: ≤ 1 µs.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "ird/arm/kinematics.hpp"

namespace ird::bench {
namespace {

constexpr int kConfigs = 1024;

const std::vector<arm::Config>& configs(const arm::JacoKinematics& kin) {
  static const std::vector<arm::Config> qs = [&] {
    std::mt19937_64 rng(1);
    std::vector<arm::Config> out(kConfigs);
    for (arm::Config& q : out)
      for (int j = 0; j < arm::kDof; ++j)
        q[j] = std::uniform_real_distribution<double>(kin.limits().lower[j], kin.limits().upper[j])(rng);
    return out;
  }();
  return qs;
}

void BM_ArmForwardJacobian(benchmark::State& state) {
  const arm::JacoKinematics kin;
  const auto& qs = configs(kin);
  arm::KinematicsData data;
  arm::PointJacobian jac;
  std::size_t i = 0;
  for (auto _ : state) {
    kin.forward(qs[i++ % qs.size()], data);
    kin.point_jacobian(data, arm::kEndEffector, data.frame[arm::kEndEffector].translation(), jac);
    benchmark::DoNotOptimize(jac.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ArmForwardJacobian)->Unit(benchmark::kNanosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_ArmForward(benchmark::State& state) {
  const arm::JacoKinematics kin;
  const auto& qs = configs(kin);
  arm::KinematicsData data;
  std::size_t i = 0;
  for (auto _ : state) {
    kin.forward(qs[i++ % qs.size()], data);
    benchmark::DoNotOptimize(data.frame.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ArmForward)->Unit(benchmark::kNanosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace ird::bench
