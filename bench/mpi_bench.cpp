// 1 vs 2 MPI ranks against 1 and 2 threads (issue 14, item 4; docs/benchmarks.md, "MPI: 1 vs 2
// ranks"): whole `ird tables` processes, as a user runs them, timed by wall clock. Each run
// writes a fresh tables file and must exit 0. The arm's bundled training scenes (plans dominate)
// and the grid's (cheap plans: start-up, gathering and joining show).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;

enum class Split { kOneThread, kTwoThreads, kTwoRanks };

// `ird tables` on `world` with the given split; the file is removed after each run.
void BM_Tables(benchmark::State& state, const std::string& world, const std::string& args, Split split) {
  // mpirun refuses root unless told (benchmarks run as root in CI-like machines), and needs no
  // network for ranks on one host.
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  setenv("OMPI_MCA_btl", "self,vader", 1);
  const fs::path out = fs::temp_directory_path() / ("ird-mpi-bench-" + std::to_string(::getpid()) + ".npz");
  const std::string ird = std::string("'") + IRD_CLI + "' tables -w '" + std::string(IRD_DATA_DIR) + "/" + world +
                          "' " + args + " -o '" + out.string() + "' 2>/dev/null";
  const std::string cmd = split == Split::kTwoRanks ? std::string("'") + IRD_MPIRUN + "' -np 2 " + ird + " --threads 1"
                          : split == Split::kTwoThreads ? ird + " --threads 2"
                                                        : ird + " --threads 1";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError(("failed: " + cmd).c_str());
      break;
    }
    state.PauseTiming();
    fs::remove(out);
    state.ResumeTiming();
  }
}

constexpr const char* kArm = "examples/arm/train3.json";
constexpr const char* kArmArgs = "-m 100 --chunk-proxies 25";  // 300 plans, 4 chunks per scene
constexpr const char* kGrid = "examples/grid/train5.json";
constexpr const char* kGridArgs = "-m 100000";  // 500,000 plans, 100 chunks per environment

#define IRD_TABLES_BENCH(name, world, args, split)       \
  BENCHMARK_CAPTURE(BM_Tables, name, world, args, split) \
      ->Iterations(1)                                    \
      ->Repetitions(3)                                   \
      ->UseRealTime()                                    \
      ->Unit(benchmark::kSecond)
IRD_TABLES_BENCH(arm_1_thread, kArm, kArmArgs, Split::kOneThread);
IRD_TABLES_BENCH(arm_2_ranks, kArm, kArmArgs, Split::kTwoRanks);
IRD_TABLES_BENCH(arm_2_threads, kArm, kArmArgs, Split::kTwoThreads);
IRD_TABLES_BENCH(grid_1_thread, kGrid, kGridArgs, Split::kOneThread);
IRD_TABLES_BENCH(grid_2_ranks, kGrid, kGridArgs, Split::kTwoRanks);
IRD_TABLES_BENCH(grid_2_threads, kGrid, kGridArgs, Split::kTwoThreads);

}  // namespace
BENCHMARK_MAIN();
