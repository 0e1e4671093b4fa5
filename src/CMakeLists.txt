# The library in layers; each layer links only those below it, so the link graph enforces the
# seam (a domain plans and returns features; inference sees only feature tables):
#
#   ird::core     the seam (core/), tables, inference, evaluation, studies, io, analysis: knows
#                 no domain
#   ird::grid     the grid world            -> core
#   ird::arm      the Jaco arm (Ipopt opt.) -> core
#   ird::domains  the built-in domain kinds -> core, grid, arm
#   ird::studio   the studio server (src/studio/) -> core
#   ird::ird      umbrella (interface): core + grid + arm + domains, the whole library but the server
#
# World files name their domain by kind ({"domain": {"kind": "grid"}}), and core reads them
# (experiments, projects, the CLI's --world). Rather than core knowing every domain, it keeps a
# registry of kinds (register_domain_kind in io/world_file.hpp); ird::domains registers "grid"
# and "arm" (register_builtin_domains, called once by each program). So core and the studio stay
# domain-free, and a new domain is one library plus one line in src/domains/builtin.cpp.
# tests/layers_test.sh checks that no layer includes the headers of one it does not link.

# Headers: include/ (ours) and the build tree's include/ (the generated ird/config.hpp).
set(ird_include_dirs $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                     $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# ird_add_layer(name alias source...): one layer's library, its alias and its export name.
function(ird_add_layer name alias)
  add_library(${name} ${ARGN})
  add_library(ird::${alias} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${alias} OUTPUT_NAME ${name}
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(${name} PUBLIC ${ird_include_dirs})
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:ird_warnings>)
  # The Python module (a shared object) links the static layers, so they need -fPIC.
  if(IRD_BUILD_PYTHON)
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endfunction()

ird_add_layer(ird_core core
  core/common.cpp
  core/data_dir.cpp
  core/domain.cpp
  core/parallel.cpp
  core/progress.cpp
  core/settings.cpp
  tables/proxy_table.cpp
  tables/table_cache.cpp
  tables/table_chunks.cpp
  tables/tables_file.cpp
  evaluation/posterior_planning.cpp
  evaluation/evaluation.cpp
  studies/designer.cpp
  studies/combine.cpp
  studies/training_set.cpp
  studies/experiment.cpp
  studies/study_measures.cpp
  studies/slider_designer.cpp
  studies/study_config.cpp
  studies/study_runner.cpp
  studies/study_csv.cpp
  io/plot.cpp
  io/xml.cpp
  io/json_reader.cpp
  io/text_file.cpp
  io/npz.cpp
  io/csv.cpp
  io/output_files.cpp
  io/world_file.cpp
  io/formats.cpp
  inference/likelihood.cpp
  inference/lse_kernel.cpp
  inference/prior.cpp
  inference/diagnostics.cpp
  inference/metropolis.cpp
  inference/posterior.cpp
  analysis/distributions.cpp
  analysis/statistics.cpp
  analysis/study_export.cpp
  analysis/analysis.cpp
  analysis/figures.cpp
  analysis/report.cpp
)
# The likelihood kernel (docs/algorithms.md, "The likelihood kernel"): a portable scalar version
# and, on x86-64, an AVX2 one chosen at run time; no FMA contraction in either, so both give the
# same bits and results never depend on the CPU.
set_source_files_properties(inference/lse_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_sources(ird_core PRIVATE inference/lse_kernel_avx2.cpp)
  set_source_files_properties(inference/lse_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
endif()
target_link_libraries(ird_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE $<BUILD_INTERFACE:Boost::headers> PkgConfig::LIBZIP)  # header-only, in .cpp files only
if(IRD_SANITIZE)  # instrumented libraries need the sanitizer runtimes in whatever links them
  target_link_options(ird_core PUBLIC -fsanitize=${IRD_SANITIZE})
endif()
# Where the bundled data is found (ird/core/data_dir.hpp); only this file sees the paths.
set_property(SOURCE core/data_dir.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             IRD_RELATIVE_DATA_DIR="${IRD_RELATIVE_DATA_DIR}"
             IRD_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/ird")

ird_add_layer(ird_grid grid
  grid/grid_domain.cpp
)
target_link_libraries(ird_grid PUBLIC ird_core)

# Without Ipopt the arm keeps its default planner (sco with its own QP solver); `method: nlp`
# is then rejected naming the field (ird/config.hpp: IRD_HAVE_IPOPT).
set(ird_arm_ipopt_sources)
if(IRD_HAVE_IPOPT)
  set(ird_arm_ipopt_sources arm/block_qp_ipopt.cpp arm/nlp_planner.cpp)
endif()
ird_add_layer(ird_arm arm
  arm/kinematics.cpp
  arm/scene.cpp
  arm/scene_io.cpp
  arm/collision.cpp
  arm/features.cpp
  arm/block_qp.cpp
  ${ird_arm_ipopt_sources}
  arm/planner.cpp
  arm/arm_domain.cpp
)
target_link_libraries(ird_arm PUBLIC ird_core)
if(IRD_HAVE_IPOPT)
  target_link_libraries(ird_arm PRIVATE PkgConfig::IPOPT)
endif()

ird_add_layer(ird_domains domains
  domains/builtin.cpp
)
target_link_libraries(ird_domains PUBLIC ird_core ird_grid ird_arm)

# The umbrella: what `ird::ird` meant before the split, so existing users keep working.
add_library(ird INTERFACE)
add_library(ird::ird ALIAS ird)
target_link_libraries(ird INTERFACE ird_core ird_grid ird_arm ird_domains)

add_subdirectory(studio)
