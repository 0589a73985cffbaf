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

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FamvrDependencies)

add_compile_options(-Wall -Wextra)

# Version and commit for manifests (reports).
execute_process(COMMAND git rev-parse --short HEAD
                WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE FAMVR_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT FAMVR_GIT_COMMIT)
  set(FAMVR_GIT_COMMIT "unknown")
endif()

add_subdirectory(core)
add_subdirectory(fitting)
add_subdirectory(studies)

if(FAMVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FAMVR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
