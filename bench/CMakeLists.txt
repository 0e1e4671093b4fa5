# Google Benchmark suite: `make bench` (configures build-bench and runs ird_bench).
# Targets and measured figures: docs/benchmarks.md.
find_package(benchmark REQUIRED CONFIG)
# The arm benchmarks measure the default planner against Ipopt (docs/benchmarks.md).
if(NOT IRD_HAVE_IPOPT)
  message(FATAL_ERROR "bench: the arm benchmarks compare with Ipopt, which this build has not "
                      "(IRD_WITH_IPOPT=${IRD_WITH_IPOPT}); install coinor-libipopt-dev")
endif()

add_executable(ird_bench
  main.cpp
  support.cpp
  grid_bench.cpp
  tables_bench.cpp
  tables_io_bench.cpp
  likelihood_bench.cpp
  sampler_bench.cpp
  experiment_bench.cpp
  study_bench.cpp
  log_sum_exp_bench.cpp
  arm_kinematics_bench.cpp
  arm_planner_bench.cpp
)
target_link_libraries(ird_bench PRIVATE ird::ird benchmark::benchmark ird_warnings)
target_compile_definitions(ird_bench PRIVATE IRD_DATA_DIR="${PROJECT_SOURCE_DIR}")

# 1 vs 2 MPI ranks (whole `ird tables` processes under mpirun): its own binary, since it runs
# `ird` and mpirun, not the library. ./mpi_bench (docs/benchmarks.md, "MPI: 1 vs 2 ranks").
find_program(IRD_BENCH_MPIRUN mpirun)
if(IRD_HAVE_MPI AND IRD_BENCH_MPIRUN)
  add_executable(mpi_bench mpi_bench.cpp)
  target_link_libraries(mpi_bench PRIVATE benchmark::benchmark ird_warnings)
  target_compile_features(mpi_bench PRIVATE cxx_std_20)
  target_compile_definitions(mpi_bench PRIVATE IRD_DATA_DIR="${PROJECT_SOURCE_DIR}" IRD_CLI="$<TARGET_FILE:ird_cli>"
                                               IRD_MPIRUN="${IRD_BENCH_MPIRUN}")
  add_dependencies(mpi_bench ird_cli)
endif()

# Study mode's load test (50 simulated participants on loopback): its own binary, since it runs
# a server for tens of seconds per project. ./studio_load_bench (IRD_STUDIO_LOAD_SECONDS).
add_executable(studio_load_bench main.cpp studio_load_bench.cpp studio_load.cpp)
target_link_libraries(studio_load_bench PRIVATE ird::ird ird_studio PkgConfig::HTTPLIB benchmark::benchmark ird_warnings)
target_compile_definitions(studio_load_bench PRIVATE IRD_DATA_DIR="${PROJECT_SOURCE_DIR}")

# The studio soak: `ird studio` in its own process, driven over HTTP for minutes (bounded);
# checks memory, WAL and answers. ./studio_soak --seconds 300 (docs/benchmarks.md).
if(NOT TARGET studio_soak)
  pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
  add_executable(studio_soak studio_soak.cpp)
  target_link_libraries(studio_soak PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads ird_warnings)
  target_compile_features(studio_soak PRIVATE cxx_std_20)  # it links no ird library, which would carry it (clang 14 defaults to C++14)
  target_compile_definitions(studio_soak PRIVATE IRD_DATA_DIR="${PROJECT_SOURCE_DIR}" IRD_CLI="$<TARGET_FILE:ird_cli>")
  add_dependencies(studio_soak ird_cli)
endif()
