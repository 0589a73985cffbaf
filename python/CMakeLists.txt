# python/: the `famvr` Python module (issue 16): a package famvr/ (the Python front end,
# __init__.py) around the pybind11 extension famvr._famvr, which calls the same run
# functions as the famvr program (famvr_commands, studies/commands/), never the CLI (studies/cli/). Built as build/python/famvr/, so
# PYTHONPATH=build/python makes `import famvr` work from the build tree.
set(FAMVR_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/famvr)

# NO_EXTRAS: no link-time optimization (the libraries it links are not LTO objects, so it
# gained nothing and cost ~30 s of CPU per build) and no stripping.
pybind11_add_module(famvr_python NO_EXTRAS famvr_module.cpp)
target_link_libraries(famvr_python PRIVATE famvr_commands Python3::NumPy)
set_target_properties(famvr_python PROPERTIES OUTPUT_NAME _famvr LIBRARY_OUTPUT_DIRECTORY ${FAMVR_PYTHON_PACKAGE_DIR})
target_compile_definitions(famvr_python PRIVATE FAMVR_VERSION="${PROJECT_VERSION}")

# The pure-Python part, copied next to the extension (re-copied when it changes).
set(FAMVR_PYTHON_SOURCES famvr/__init__.py)
foreach(file ${FAMVR_PYTHON_SOURCES})
  configure_file(${file} ${PROJECT_BINARY_DIR}/python/${file} COPYONLY)
endforeach()

# make install (or cmake --install): PREFIX/lib/python3.X/site-packages/famvr; then
# PYTHONPATH=PREFIX/lib/python3.X/site-packages (or a prefix already on sys.path, e.g. /usr/local).
set(FAMVR_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `make install` puts the famvr Python package, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS famvr_python LIBRARY DESTINATION ${FAMVR_PYTHON_INSTALL_DIR}/famvr)
install(FILES ${FAMVR_PYTHON_SOURCES} DESTINATION ${FAMVR_PYTHON_INSTALL_DIR}/famvr)
