find_package(GTest REQUIRED)
include(GoogleTest)

# Table caches go to the build tree, never to the user's ~/.cache. Tests name their input files
# in the source tree (the IRD_DATA_DIR macro below); what the code finds by itself through
# ird::data_dir() (bundled projects, web/dist) it finds as an installed binary does, in
# build/share/ird (links into the source tree, see the top CMakeLists.txt).
set(ird_test_env "IRD_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache")

# ird_add_test(name source...): one GoogleTest binary per area, registered with CTest.
function(ird_add_test name)
  add_executable(${name} ${ARGN} support/main.cpp)
  target_link_libraries(${name} PRIVATE ird::ird GTest::gtest ird_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE IRD_DATA_DIR="${PROJECT_SOURCE_DIR}"
                             IRD_CLI="$<TARGET_FILE:ird_cli>")
  # A sanitizer build: the heaviest tests take a smaller sample (support/sanitized.hpp).
  if(IRD_SANITIZE)
    target_compile_definitions(${name} PRIVATE IRD_SANITIZED=1)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${ird_test_env}")
endfunction()

ird_add_test(test_grid grid/grid_domain_test.cpp)
ird_add_test(test_inference inference/likelihood_test.cpp inference/metropolis_test.cpp inference/joint_normaliser_test.cpp
             inference/diagnostics_test.cpp inference/fixed_reward_test.cpp inference/likelihood_kernel_test.cpp)
ird_add_test(test_core core/parallel_test.cpp tables/proxy_table_test.cpp tables/tables_npz_test.cpp evaluation/evaluation_test.cpp studies/experiment_test.cpp
             studies/study_measures_test.cpp studies/slider_designer_test.cpp studies/study_runner_test.cpp)
ird_add_test(test_io io/json_reader_test.cpp io/formats_test.cpp io/settings_test.cpp io/domain_kinds_test.cpp)
ird_add_test(test_arm arm/kinematics_test.cpp arm/scene_test.cpp arm/scene_io_test.cpp arm/features_test.cpp arm/planner_test.cpp
             arm/block_qp_test.cpp arm/collision_test.cpp arm/planner_starts_test.cpp
             arm/feature_scales_test.cpp arm/shared_plans_test.cpp)
ird_add_test(test_cli cli/cli_test.cpp cli/cli_bad_input_test.cpp cli/cli_outputs_test.cpp cli/study_cli_test.cpp cli/data_dir_test.cpp cli/fault_injection_test.cpp)
add_dependencies(test_cli ird_cli)

# JSON Schemas of every file format: bundled examples and fresh CLI outputs (docs/schemas/).
add_test(NAME schemas COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/schemas/validate.sh $<TARGET_FILE:ird_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(schemas PROPERTIES ENVIRONMENT "${ird_test_env}")

# The studio (ird studio): API tests in process, and the kill -9 durability test.
ird_add_test(test_studio studio/api_designer_test.cpp studio/http_test.cpp studio/project_settings_test.cpp)
find_package(SQLite3 REQUIRED)
target_link_libraries(test_studio PRIVATE ird_studio PkgConfig::HTTPLIB SQLite::SQLite3)
add_dependencies(test_studio ird_cli)
add_test(NAME studio_kill9 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/studio/kill9_test.sh $<TARGET_FILE:ird_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(studio_kill9 PROPERTIES ENVIRONMENT "${ird_test_env}" TIMEOUT 120)
# The deployment of docs/deploy.md on loopback: a participant completes a study through nginx (TLS).
add_test(NAME studio_proxy COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/studio/proxy_test.sh $<TARGET_FILE:ird_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(studio_proxy PROPERTIES ENVIRONMENT "${ird_test_env}" TIMEOUT 180)

# Study mode: the study routes and services (in process; the measures are tested in test_core),
# the job queue, and the load test's smoke run.
ird_add_test(test_study studio/study_api_test.cpp studio/study_analysis_api_test.cpp studio/services_test.cpp studio/jobs_test.cpp)
target_link_libraries(test_study PRIVATE ird_studio PkgConfig::HTTPLIB SQLite::SQLite3)
# The load generator lives with the load benchmark (bench/studio_load.*); the smoke run builds it too.
add_executable(test_study_load_smoke studio/study_load_smoke_test.cpp ${PROJECT_SOURCE_DIR}/bench/studio_load.cpp support/main.cpp)
target_include_directories(test_study_load_smoke PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(test_study_load_smoke PRIVATE ird::ird ird_studio PkgConfig::HTTPLIB GTest::gtest ird_warnings)
target_compile_definitions(test_study_load_smoke PRIVATE IRD_DATA_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME studio_load_smoke COMMAND test_study_load_smoke)
set_tests_properties(studio_load_smoke PROPERTIES ENVIRONMENT "${ird_test_env}" TIMEOUT 120)

# docs/defaults.md's settings tables are the field lists' (`ird defaults --markdown`).
add_test(NAME defaults_doc COMMAND ${PROJECT_SOURCE_DIR}/scripts/defaults_doc.sh --check $<TARGET_FILE:ird_cli> ${PROJECT_SOURCE_DIR})

# Study analysis (ird analyze): distributions, statistics, the export reader, figures and
# report in process, and the command through the built binary.
ird_add_test(test_analysis analysis/distributions_test.cpp analysis/statistics_test.cpp
             analysis/study_export_test.cpp analysis/analysis_test.cpp cli/analyze_cli_test.cpp)
add_dependencies(test_analysis ird_cli)
# The command's numbers against SciPy and statsmodels (Debian's python3-scipy, python3-statsmodels).
add_test(NAME analysis_reference
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/analysis/reference_check.py $<TARGET_FILE:ird_cli>)
set_tests_properties(analysis_reference PROPERTIES ENVIRONMENT "${ird_test_env}" TIMEOUT 300)

# Install to a scratch prefix, move it, and build and run a separate project against it
# (find_package(ird 0.2 CONFIG) and pkg-config): tests/consumer/run.sh.
add_test(NAME install_consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install-consumer ${CMAKE_CXX_COMPILER})
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900 LABELS install)

# No layer includes the headers of a layer it does not link (src/CMakeLists.txt).
add_test(NAME layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.sh ${PROJECT_SOURCE_DIR})

# Every C++ file is formatted by .clang-format (scripts/format.sh applies it).
add_test(NAME format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh ${PROJECT_SOURCE_DIR})

# The studio soak (bench/studio_soak.cpp): `ird studio` driven over HTTP by designers and study
# participants. A short bounded run is a test (memory, WAL and answers checked from outside);
# longer runs by hand (figures: docs/benchmarks.md).
if(NOT TARGET studio_soak)
  pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
  add_executable(studio_soak ${PROJECT_SOURCE_DIR}/bench/studio_soak.cpp)
  target_link_libraries(studio_soak PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads ird_warnings)
  target_compile_features(studio_soak PRIVATE cxx_std_20)  # it links no ird library, which would carry it (clang 14 defaults to C++14)
  target_compile_definitions(studio_soak PRIVATE IRD_DATA_DIR="${PROJECT_SOURCE_DIR}" IRD_CLI="$<TARGET_FILE:ird_cli>")
  add_dependencies(studio_soak ird_cli)
endif()
# 30 s with 4 designers and 4 participants; the bounds are those of a long run (defaults of
# studio_soak) but for growth, which a short run has less time for, and the probe's wait, a
# liveness bound (30 s) rather than a speed check on a loaded machine. IRD_SOAK_SECONDS overrides.
set(IRD_SOAK_SECONDS 30 CACHE STRING "Seconds of the studio soak under CTest")
add_test(NAME studio_soak
         COMMAND studio_soak --seconds ${IRD_SOAK_SECONDS} --designers 4 --participants 4 --rss-limit-mb 1500
                 --rss-growth-mb 300 --wal-limit-mb 64 --probe-limit-s 30)
math(EXPR ird_soak_timeout "${IRD_SOAK_SECONDS} * 3 + 240")
set_tests_properties(studio_soak PROPERTIES ENVIRONMENT "${ird_test_env}" TIMEOUT ${ird_soak_timeout} LABELS soak)

# The JSON Schemas' settings objects have the field lists' fields, types and ranges.
add_test(NAME schemas_fields COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/schemas/fields_match.py $<TARGET_FILE:ird_cli> ${PROJECT_SOURCE_DIR}/docs/schemas)

# Under mpirun (issue 14, item 4): tables and a study split across 2 and 3 ranks write the same
# files as one process; a killed `ird tables` resumes from its chunks. Only with MPI built in.
find_program(IRD_MPIRUN mpirun)
if(IRD_HAVE_MPI)
  add_test(NAME mpi COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_test.sh $<TARGET_FILE:ird_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(mpi PROPERTIES TIMEOUT 600)
elseif(IRD_MPIRUN)
  # Built without MPI (make test-minimal): under mpirun it refuses instead of racing.
  add_test(NAME mpi_refused COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/no_mpi_test.sh $<TARGET_FILE:ird_cli> ${PROJECT_SOURCE_DIR})
endif()
