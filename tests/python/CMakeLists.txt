# tests/python: the pytest suite of the famvr Python module (issue 16), one ctest per file,
# run with the interpreter the module was built for and PYTHONPATH on the build folder's module.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, scipy.io"
                RESULT_VARIABLE FAMVR_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
if(FAMVR_PYTEST_MISSING)
  message(STATUS "famvr: no Python tests (needs Debian's python3-pytest and python3-scipy; 'make deps')")
  return()
endif()

file(GLOB FAMVR_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${FAMVR_PYTHON_TESTS})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;FAMVR_BINARY=$<TARGET_FILE:famvr>;FAMVR_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
endforeach()
