cmake_minimum_required(VERSION 3.22)
project(famvr VERSION 0.1.0 LANGUAGES CXX)

# famvr: parametric studies and sensitivity analysis of variable-recruitment
# fluidic artificial muscle bundles. Physics contract: docs/model.md.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FAMVR_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FAMVR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FAMVR_WITH_MPI "Distribute sweeps and tuning over MPI ranks (Open MPI)" ON)
# Sanitizers (make test-sanitize): e.g. -DFAMVR_SANITIZE=address,undefined or thread.
set(FAMVR_SANITIZE "" CACHE STRING "Build everything with -fsanitize=<list> (address,undefined | thread)")
# libFuzzer targets in fuzz/ (make fuzz): configure with clang++; builds only the
# libraries the readers need, no tests, benchmarks, MPI or famvr program.
option(FAMVR_FUZZ "Build the libFuzzer targets of fuzz/ (clang++ only)" OFF)
# The libraries of fitting/ and studies/ compiled in batches of sources, each batch one
# translation unit: their headers (nlohmann_json, CLI11, Eigen) are parsed and their templates
# instantiated once per batch instead of once per file (docs/decisions.md: the cold-build times).
# core/ is compiled file by file, its code generation as measured for the simulation step.
option(FAMVR_UNITY_BUILD "Compile each library's sources in batches (unity build)" ON)
if(FAMVR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "famvr: -DFAMVR_FUZZ=ON needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  set(FAMVR_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(FAMVR_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
  set(FAMVR_WITH_MPI OFF CACHE BOOL "" FORCE)
  set(FAMVR_WITH_PYTHON OFF CACHE BOOL "" FORCE)
endif()

# Every famvr library is linked into the Python module (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FamvrDependencies)

add_compile_options(-Wall -Wextra)
if(FAMVR_SANITIZE)
  # UBSan must fail the test, not print and go on. -g1: line tables for the reports (docs/decisions.md).
  add_compile_options(-fsanitize=${FAMVR_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all -g1)
  add_link_options(-fsanitize=${FAMVR_SANITIZE})
endif()
if(FAMVR_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Version and git commit of the build, for the provenance of every output
# (studies/io/provenance.h): regenerated at every build, rewritten only when it changes.
set(FAMVR_BUILD_INFO_HEADER ${PROJECT_BINARY_DIR}/generated/famvr_build_info.h)
add_custom_target(famvr_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${FAMVR_BUILD_INFO_HEADER}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/FamvrBuildInfo.cmake
  BYPRODUCTS ${FAMVR_BUILD_INFO_HEADER}
  COMMENT "famvr: git commit of the build"
  VERBATIM)

add_subdirectory(base)
add_subdirectory(core)
add_subdirectory(fitting)
add_subdirectory(studies)
if(FAMVR_SANITIZE AND TARGET famvr_commands)
  # The commands' argument handling and output: -O0 compiles faster; the physics they call stays -O1.
  target_compile_options(famvr_commands PRIVATE -O0)
endif()
if(FAMVR_PYTHON_FOUND)
  add_subdirectory(python)
endif()
if(NOT FAMVR_FUZZ)  # no famvr program to install
  include(FamvrInstall)
endif()

if(FAMVR_FUZZ)
  add_subdirectory(fuzz)
endif()
if(FAMVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FAMVR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
