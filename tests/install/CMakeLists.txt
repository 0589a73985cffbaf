# Install to a temporary prefix and run from elsewhere; a C++ program against the installed
# CMake package (tests/install/test_install.sh).
add_test(NAME install_runs_from_prefix
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME install_cmake_package_consumer
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} consumer)
set_tests_properties(install_runs_from_prefix PROPERTIES TIMEOUT 120)
set_tests_properties(install_cmake_package_consumer PROPERTIES TIMEOUT 600)

# pip install . into a fresh venv (Debian's python3-venv, python3-pip, python3-setuptools,
# python3-wheel; offline), reusing this build folder for the module (tests/install/test_pip_install.sh).
if(TARGET famvr_python)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
                    "import setuptools, wheel, ensurepip, venv, matplotlib, importlib.util as u; assert u.find_spec('pip')"
                  RESULT_VARIABLE FAMVR_PIP_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(FAMVR_PIP_MISSING)
    message(STATUS "famvr: no pip install test (needs Debian's python3-pip python3-venv python3-setuptools "
                   "python3-wheel python3-matplotlib; 'make deps')")
  else()
    add_test(NAME install_pip_venv
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_pip_install.sh ${Python3_EXECUTABLE} ${PROJECT_BINARY_DIR}
                     ${PROJECT_SOURCE_DIR})
    set_tests_properties(install_pip_venv PROPERTIES TIMEOUT 600)
  endif()
endif()
