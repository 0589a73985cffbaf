include(GoogleTest)

# One suite per module. famvr_add_test(name sources... LIBS libs...)
function(famvr_add_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE FAMVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             FAMVR_BINARY="$<TARGET_FILE:famvr>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

famvr_add_test(test_actuator test_actuator.cpp LIBS famvr_core)
famvr_add_test(test_recruitment test_recruitment.cpp LIBS famvr_core)
famvr_add_test(test_io test_io.cpp LIBS famvr_io)
famvr_add_test(test_cli_actuator test_cli_actuator.cpp LIBS famvr_io)
add_dependencies(test_cli_actuator famvr)
famvr_add_test(test_nlopt_minimizer test_nlopt_minimizer.cpp LIBS famvr_tuning)
