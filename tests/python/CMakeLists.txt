# tests/python: the pytest suite of the famvr Python module (issue 16), one ctest per file,
# run with the interpreter the module was built for and PYTHONPATH on the build folder's module;
# and the notebooks of examples/notebooks/ (issue 27), each executed by nbconvert.

# One ctest per notebook: executed top to bottom by nbconvert (Debian's python3-nbconvert and
# python3-ipykernel) with the build folder's module and matplotlib's Agg backend; the executed copy
# and the files it writes go to BUILD/notebooks/NAME/ (FAMVR_NOTEBOOK_OUT).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import nbconvert, ipykernel, matplotlib"
                RESULT_VARIABLE FAMVR_NBCONVERT_MISSING OUTPUT_QUIET ERROR_QUIET)
if(FAMVR_NBCONVERT_MISSING)
  message(STATUS "famvr: no notebook tests (needs Debian's python3-nbconvert python3-ipykernel "
                 "python3-matplotlib; 'make deps')")
else()
  file(GLOB FAMVR_NOTEBOOKS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/notebooks/*.ipynb)
  foreach(notebook ${FAMVR_NOTEBOOKS})
    get_filename_component(name ${notebook} NAME_WE)
    set(notebook_out ${PROJECT_BINARY_DIR}/notebooks/${name})
    add_test(NAME notebook.${name}
             COMMAND ${Python3_EXECUTABLE} -m nbconvert --to notebook --execute
                     --ExecutePreprocessor.timeout=300 --output-dir ${notebook_out} ${notebook})
    set_tests_properties(notebook.${name} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg;FAMVR_NOTEBOOK_OUT=${notebook_out};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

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
