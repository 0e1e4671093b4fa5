// Item 1: one grid planner call (A*) on a 12×12 random environment.
//   BM_GridPlan          GridEnvironment::plan with a reused workspace (as tables plan): shortest
//                        path + features + GridPath (its key)
//   BM_GridShortestPath  the bare shortest_path (A*), no features and no trajectory object
//   BM_GridDijkstraPath  the same paths by the plain Dijkstra A* stands in for (dijkstra_path)
//   BM_GridEnvironment   making the environment, its move table and its A* bound tables (a
//                        backward search per subset of its terrains; made at the first plan)
// θ cycles over kBoxPoints points of the proxy box. Target (issue 14): plan ≤ 3 µs median.
#include <benchmark/benchmark.h>

#include "ird/grid/grid_domain.hpp"
#include "support.hpp"

namespace ird::bench {
namespace {

const grid::GridEnvironment& random_12x12() {
  static const grid::GridDomain domain;  // default spec: 12×12, 2..5 of 5 terrains, 10 patches
  static const std::unique_ptr<Environment> env = [] {
    Rng rng(1);
    return domain.random_environment(rng, "bench-12x12");
  }();
  return dynamic_cast<const grid::GridEnvironment&>(*env);
}

void BM_GridPlan(benchmark::State& state) {
  const auto& env = random_12x12();
  const auto& thetas = box_points();
  std::size_t i = 0;
  auto workspace = env.make_workspace();
  for (auto _ : state) {
    Plan p = env.plan(thetas[i++ % thetas.size()], workspace.get());
    benchmark::DoNotOptimize(p);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["cells"] = env.rows() * env.cols();
}
BENCHMARK(BM_GridPlan)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_GridShortestPath(benchmark::State& state) {
  const auto& env = random_12x12();
  const auto& thetas = box_points();
  std::size_t i = 0;
  double length = 0;
  grid::GridWorkspace workspace;
  for (auto _ : state) {
    const auto& path = grid::shortest_path(env, thetas[i++ % thetas.size()], workspace);  // no copy
    length += static_cast<double>(path.size());
    benchmark::DoNotOptimize(path);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["path_cells"] = benchmark::Counter(length, benchmark::Counter::kAvgIterations);
  state.counters["fallbacks"] = static_cast<double>(workspace.fallbacks);  // near-ties left to Dijkstra
}
BENCHMARK(BM_GridShortestPath)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_GridDijkstraPath(benchmark::State& state) {
  const auto& env = random_12x12();
  const auto& thetas = box_points();
  std::size_t i = 0;
  grid::GridWorkspace workspace;
  for (auto _ : state) benchmark::DoNotOptimize(grid::dijkstra_path(env, thetas[i++ % thetas.size()], workspace));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GridDijkstraPath)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_GridEnvironment(benchmark::State& state) {
  const auto& env = random_12x12();
  std::vector<std::int8_t> terrain;
  for (int r = 0; r < env.rows(); ++r)
    for (int c = 0; c < env.cols(); ++c) terrain.push_back(static_cast<std::int8_t>(env.terrain({r, c})));
  auto spec = std::make_shared<const grid::GridSpec>(env.spec());
  for (auto _ : state) {
    grid::GridEnvironment made(spec, "copy", env.rows(), env.cols(), terrain, env.start(), env.goal(), "bench");
    benchmark::DoNotOptimize(made.goal_lengths(0));
  }
  state.counters["present"] = static_cast<double>(env.present_terrains().size());
}
BENCHMARK(BM_GridEnvironment)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace ird::bench
