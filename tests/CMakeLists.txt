# tests/: GoogleTest suites mirroring the source folders (base/, core/, fitting/, studies/<room>/);
# shared helpers in support/. Every test gets a ctest TIMEOUT.
include(GoogleTest)

# Where the tests read the project's data files (data/, studies-data/, tests/data/). The
# mutation tool (tools/mutate.py) builds a mutated copy with this set to the
# unmodified repository, so the tests' compile commands, and ccache, are unchanged.
set(FAMVR_TEST_SOURCE_DIR "${PROJECT_SOURCE_DIR}" CACHE PATH "Source folder the tests read data files from")

# Under ASan, a test that starts Open MPI unwinds every allocation in full: its leaks at exit
# come from MPI_Init through plugins Open MPI has unloaded by then, so the fast unwinder's one
# frame names no library, and only the whole stack reaches the libmpi.so / libopen-rte.so that
# tools/sanitizers/lsan.supp suppresses (slow: only these tests pay it).
set(FAMVR_MPI_TEST_ENV_MOD "")
if(FAMVR_SANITIZE MATCHES "address")
  set(FAMVR_MPI_TEST_ENV_MOD "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0")
endif()

# famvr_suite_flags(target): what every suite and the precompiled header's owner share. GCC uses a
# precompiled header only when the flags it was made with match (-fPIE, -O level, -fopenmp, which
# defines _OPENMP), so both take them from here.
function(famvr_suite_flags target)
  target_link_libraries(${target} PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
  target_compile_definitions(${target} PRIVATE FAMVR_SOURCE_DIR="${FAMVR_TEST_SOURCE_DIR}")
  if(FAMVR_SANITIZE)
    # A suite's own code (gtest assertions, fixtures) at -O0 compiles in less than half the CPU
    # of -O1; the famvr code it calls keeps -O1 (docs/decisions.md).
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

# One precompiled header (support/precompiled.h: GoogleTest, nlohmann_json, the standard headers)
# built once and reused by every suite. Its owner is an executable like the suites; it runs no test.
add_executable(famvr_test_pch support/precompiled.cpp)
famvr_suite_flags(famvr_test_pch)
target_precompile_headers(famvr_test_pch PRIVATE support/precompiled.h)

# famvr_add_test(name sources... LIBS libs... [CLI] [MPI]): one suite; CLI suites run the famvr
# binary, MPI suites start Open MPI (mpirun).
function(famvr_add_test name)
  cmake_parse_arguments(T "CLI;MPI" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS})
  famvr_suite_flags(${name})
  target_precompile_headers(${name} REUSE_FROM famvr_test_pch)
  if(T_CLI)
    target_compile_definitions(${name} PRIVATE FAMVR_BINARY="$<TARGET_FILE:famvr>")
    add_dependencies(${name} famvr)
  endif()
  set(env_mod "")
  if(T_MPI AND FAMVR_MPI_TEST_ENV_MOD)
    set(env_mod ENVIRONMENT_MODIFICATION "${FAMVR_MPI_TEST_ENV_MOD}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ${env_mod})
endfunction()

if(FAMVR_WITH_MPI AND FAMVR_MPIEXEC)
  # Open MPI refuses root without --allow-run-as-root; CI runs as root.
  set(FAMVR_MPIRUN ${FAMVR_MPIEXEC} --oversubscribe --allow-run-as-root --bind-to none)
  string(REPLACE ";" " " FAMVR_MPIRUN_LINE "${FAMVR_MPIRUN}")
endif()

add_subdirectory(base)
add_subdirectory(core)
add_subdirectory(fitting)
add_subdirectory(studies)
if(FAMVR_PYTHON_FOUND)
  add_subdirectory(python)
endif()
add_subdirectory(schema)
add_subdirectory(layers)
if(NOT FAMVR_SANITIZE)  # packaging checks: a sanitized -g build holds its paths and needs -fsanitize to link
  add_subdirectory(install)
endif()
