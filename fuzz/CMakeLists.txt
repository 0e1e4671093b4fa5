# libFuzzer harnesses, one per reader (docs/robustness.md). Configured with IRD_BUILD_FUZZERS=ON
# in a clang build with IRD_SANITIZE (top CMakeLists.txt); every target of that build carries
# -fsanitize=fuzzer-no-link (coverage for the fuzzers).
set(IRD_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzzer runs under CTest")
set(IRD_FUZZ_CORPUS ${CMAKE_BINARY_DIR}/fuzz-corpus)

# Seeds from examples/ and from files the CLI writes, before any fuzzer runs.
add_test(NAME fuzz_seed_corpus
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/seed_corpus.sh $<TARGET_FILE:ird_cli> ${PROJECT_SOURCE_DIR} ${IRD_FUZZ_CORPUS})
set_tests_properties(fuzz_seed_corpus PROPERTIES FIXTURES_SETUP fuzz_corpus TIMEOUT 300)

function(ird_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ird::ird ird_warnings ${ARGN})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE IRD_DATA_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}> ${IRD_FUZZ_CORPUS}
                   ${CMAKE_BINARY_DIR}/fuzz-artifacts ${IRD_FUZZ_SECONDS})
  math(EXPR timeout "${IRD_FUZZ_SECONDS} * 3 + 120")
  set_tests_properties(fuzz_${name} PROPERTIES FIXTURES_REQUIRED fuzz_corpus TIMEOUT ${timeout} LABELS fuzz
                       ENVIRONMENT "IRD_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache")
endfunction()

ird_add_fuzzer(world)
ird_add_fuzzer(plan)
ird_add_fuzzer(weights)
ird_add_fuzzer(proxies)
ird_add_fuzzer(prior)
ird_add_fuzzer(posterior)
ird_add_fuzzer(tables)
ird_add_fuzzer(tables_npz)
ird_add_fuzzer(experiment)
ird_add_fuzzer(study)
ird_add_fuzzer(project ird_studio)
ird_add_fuzzer(studio ird_studio PkgConfig::HTTPLIB)
