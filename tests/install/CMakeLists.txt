# Install to a temporary prefix and run from elsewhere; a C++ program against the installed
# CMake package (tests/install/test_install.sh).
add_test(NAME install_runs_from_prefix
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME install_cmake_package_consumer
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} consumer)
set_tests_properties(install_runs_from_prefix PROPERTIES TIMEOUT 120)
set_tests_properties(install_cmake_package_consumer PROPERTIES TIMEOUT 600)
