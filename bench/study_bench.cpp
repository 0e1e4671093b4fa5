// The simulated studies (`ird study`): the main grid study's target (30 designers × 2
// conditions × 100 test environments ≤ 60 s on 2 cores) per designer model and normaliser,
// and each sensitivity study once; the arm study (examples/studies/arm.json: 30 designers per
// model, 100 test scenes, both normalisers, the reference the best of 52 starts; target ≤ 15
// min on 2 cores). Cells are written to a fresh temporary folder each time.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "ird/studies/study_runner.hpp"

namespace ird::bench {
namespace {

namespace fs = std::filesystem;

void run(benchmark::State& state, const std::string& kind, std::vector<DesignerModel> models,
         std::vector<JointNormaliser> normalisers) {
  StudyConfig c = read_study_config(std::string(IRD_DATA_DIR) + "/examples/studies/" + kind + ".json");
  c.models = std::move(models);
  c.joint_normalisers = std::move(normalisers);
  int n = 0;
  for (auto _ : state) {
    const fs::path dir =
        fs::temp_directory_path() / ("ird-study-bench-" + std::to_string(::getpid()) + "-" + std::to_string(n++));
    fs::remove_all(dir);
    StudySummary s = run_study(c, dir.string(), Execution{0, false});
    benchmark::DoNotOptimize(s);
    fs::remove_all(dir);
  }
  state.counters["designers_per_cell"] = c.designers;
  state.counters["test_envs"] = c.test_count;
}

void BM_MainStudySliderProduct(benchmark::State& s) {
  run(s, "main", {DesignerModel::kSlider}, {JointNormaliser::kProduct});
}
void BM_MainStudyBoltzmannProduct(benchmark::State& s) {
  run(s, "main", {DesignerModel::kBoltzmann}, {JointNormaliser::kProduct});
}
void BM_MainStudySliderJoint(benchmark::State& s) {
  run(s, "main", {DesignerModel::kSlider}, {JointNormaliser::kJoint});
}
void BM_MainStudyBundled(benchmark::State& s) {
  run(s, "main", {DesignerModel::kSlider, DesignerModel::kBoltzmann},
      {JointNormaliser::kProduct, JointNormaliser::kJoint});
}
void BM_SensitivityStudy(benchmark::State& s, const char* kind) {
  run(s, kind, {DesignerModel::kSlider, DesignerModel::kBoltzmann}, {JointNormaliser::kProduct});
}
void BM_ArmStudy(benchmark::State& s) {
  run(s, "arm", {DesignerModel::kSlider, DesignerModel::kBoltzmann},
      {JointNormaliser::kProduct, JointNormaliser::kJoint});
}
BENCHMARK(BM_MainStudySliderProduct)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_MainStudyBoltzmannProduct)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_MainStudySliderJoint)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_MainStudyBundled)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_SensitivityStudy, environments, "environments")
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_SensitivityStudy, features, "features")->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_SensitivityStudy, factorial, "factorial")->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_ArmStudy)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace ird::bench
