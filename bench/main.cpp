// Entry point of ird_bench; every benchmark registers itself in its own file.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
