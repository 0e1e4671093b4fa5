cmake_minimum_required(VERSION 3.25)
project(ird VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Independent reward design: library, command line and studio")

include(GNUInstallDirs)

# Options; docs/install.md gives each default with its reason.
option(IRD_BUILD_TESTS "Build the unit and CLI tests" ON)
option(IRD_BUILD_BENCHMARKS "Build the Google Benchmark suite" OFF)
option(IRD_BUILD_EXAMPLES "Build the examples" ON)
option(IRD_BUILD_WEB "Build the studio's front end (npm) and its browser tests" ON)
set(IRD_WITH_MPI AUTO CACHE STRING "Open MPI for `ird tables` and `ird study` under mpirun: AUTO, ON or OFF")
set_property(CACHE IRD_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
set(IRD_WITH_IPOPT AUTO CACHE STRING "Ipopt for the arm's `nlp` method and QP comparisons: AUTO, ON or OFF")
set_property(CACHE IRD_WITH_IPOPT PROPERTY STRINGS AUTO ON OFF)
# Warnings fail the build in a git checkout (developers, CI), not in a source release, where a
# newer compiler's new warning must not stop a user's build.
if(EXISTS ${PROJECT_SOURCE_DIR}/.git)
  set(ird_werror_default ON)
else()
  set(ird_werror_default OFF)
endif()
option(IRD_WERROR "Treat compiler warnings in ird's own code as errors" ${ird_werror_default})

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
find_package(CLI11 2.1 REQUIRED CONFIG)
find_package(Threads REQUIRED)
# Boost.Math (header-only, Debian's libboost-dev): the F and t distributions and quadrature.
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
# libzip (Debian's libzip-dev): the binary proxy tables, NumPy's .npz archives (docs/formats.md).
# By pkg-config: Debian's CMake config of libzip names tools (zipcmp) its -dev package lacks.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip>=1.7)
# Ipopt (Debian's coinor-libipopt-dev): only the arm's `nlp` method (the whole problem at once)
# and the Ipopt side of the QP comparisons use it; the default planner does not.
set(IRD_HAVE_IPOPT 0)
if(NOT IRD_WITH_IPOPT STREQUAL "OFF")
  if(IRD_WITH_IPOPT STREQUAL "ON")
    pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
  else()
    pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
  endif()
  if(IPOPT_FOUND)
    set(IRD_HAVE_IPOPT 1)
  endif()
endif()
# MPI (Debian's libopenmpi-dev, openmpi-bin): only the `ird` program uses it, to split
# `ird tables` and `ird study` across the ranks of an mpirun; the library sees an interface
# (ird/core/ranks.hpp) and never links MPI.
set(IRD_HAVE_MPI 0)
if(NOT IRD_WITH_MPI STREQUAL "OFF")
  if(IRD_WITH_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    set(IRD_HAVE_MPI 1)
  endif()
endif()
# The Python module `import ird` (python/; docs/python.md): pybind11 and Python from Debian
# (pybind11-dev, python3-dev, python3-numpy). On when both are found, so a C++-only build without
# them configures as before; ON insists, OFF skips it (the C++-only configuration of `make
# test-minimal` and the sanitizer builds).
# Debian's interpreter (its python3-numpy and python3-pytest), not another one first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(ird_python_default ON)
else()
  set(ird_python_default OFF)
endif()
option(IRD_BUILD_PYTHON "Build the Python module `import ird` (pybind11)" ${ird_python_default})
if(IRD_BUILD_PYTHON AND NOT (Python3_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "IRD_BUILD_PYTHON=ON needs Python 3 (python3-dev) and pybind11 (pybind11-dev); "
                      "install them (scripts/setup.sh) or configure with -DIRD_BUILD_PYTHON=OFF")
endif()
message(STATUS "ird ${PROJECT_VERSION}: Ipopt ${IRD_HAVE_IPOPT}, MPI ${IRD_HAVE_MPI}, web ${IRD_BUILD_WEB}, Python ${IRD_BUILD_PYTHON}, "
               "-Werror ${IRD_WERROR}, sanitizers ${IRD_SANITIZE}")

# Warnings in our own code. -Wrestrict is off: g++ 12 at -O3 reports false positives inside
# std::string concatenation (GCC bug 105329); clang has no such warning (and no such flag).
# Linked as $<BUILD_INTERFACE:ird_warnings> by the libraries, so installed targets do not carry
# our flags to consumers.
add_library(ird_warnings INTERFACE)
target_compile_options(ird_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> $<$<BOOL:${IRD_WERROR}>:-Werror>)

# What this build is and has (version, Ipopt), for the code: ird/config.hpp in the build tree.
configure_file(cmake/config.hpp.in ${PROJECT_BINARY_DIR}/include/ird/config.hpp @ONLY)

# The bundled data (examples/, web/dist) as an installed tree finds it: <bin>/../share/ird. The
# build tree gets the same layout (build/share/ird, links into the source tree), so a built
# binary finds its data exactly as an installed one does (ird/core/data_dir.hpp).
set(IRD_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/ird)
file(RELATIVE_PATH IRD_RELATIVE_DATA_DIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/ird)
set(IRD_BUILD_DATA_DIR ${PROJECT_BINARY_DIR}/share/ird)
file(MAKE_DIRECTORY ${IRD_BUILD_DATA_DIR})
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/examples ${IRD_BUILD_DATA_DIR}/examples SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/web ${IRD_BUILD_DATA_DIR}/web SYMBOLIC)

# Sanitizers for every target (docs/robustness.md): "address,undefined" or "thread". UBSan
# findings abort, so a test that triggers one fails.
set(IRD_SANITIZE "" CACHE STRING "Sanitizers to build with: empty, address,undefined, or thread")
if(IRD_SANITIZE)
  add_compile_options(-fsanitize=${IRD_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${IRD_SANITIZE})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_compile_options(-gline-tables-only)  # file:line in reports, at little build cost
  endif()
endif()

# libFuzzer harnesses (fuzz/, docs/robustness.md): clang only, with IRD_SANITIZE (whose runtime
# carries the coverage callbacks of the instrumented libraries and tests).
option(IRD_BUILD_FUZZERS "Build the libFuzzer harnesses and their short runs under CTest (clang, IRD_SANITIZE)" OFF)
if(IRD_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "IRD_BUILD_FUZZERS=ON needs clang (libFuzzer), but the compiler is ${CMAKE_CXX_COMPILER_ID} "
                        "${CMAKE_CXX_COMPILER}: configure with -DCMAKE_CXX_COMPILER=clang++ (or `make sanitize`)")
  endif()
  if(NOT IRD_SANITIZE)
    message(FATAL_ERROR "IRD_BUILD_FUZZERS=ON needs IRD_SANITIZE, e.g. -DIRD_SANITIZE=address,undefined")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(src)
add_subdirectory(apps)

if(IRD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# After enable_testing(): the module's tests are registered with it.
if(IRD_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(IRD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(IRD_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(IRD_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
# The studio's front end (npm run build -> web/dist) and its browser tests.
if(IRD_BUILD_WEB)
  add_subdirectory(web)
endif()

include(cmake/install.cmake)
