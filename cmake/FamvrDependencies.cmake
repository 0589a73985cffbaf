# Finds every dependency with find_package. A missing one stops configuration
# with the Debian package that provides it (`make deps` installs them all).

macro(famvr_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR
      "famvr: ${pkg} not found. Install the Debian package '${debian}' "
      "(sudo apt-get install ${debian}) or run 'make deps'.")
  endif()
endmacro()

famvr_require(Eigen3 libeigen3-dev NO_MODULE)
# Debian's libnlopt-cxx-dev installs its config under cmake/nlopt_cxx.
famvr_require(NLopt libnlopt-cxx-dev CONFIG
              HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
famvr_require(Ceres libceres-dev)
famvr_require(OpenMP libgomp1)
famvr_require(nlohmann_json nlohmann-json3-dev)
famvr_require(CLI11 libcli11-dev)
# Boost.Random (Sobol' sequence, portable distributions) and Boost.Math (normal quantile), header-only.
famvr_require(Boost libboost-dev)
# MAT-files (famvr export --mat): libmatio through pkg-config.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(MATIO QUIET IMPORTED_TARGET matio)
endif()
if(NOT MATIO_FOUND)
  message(FATAL_ERROR
    "famvr: libmatio not found. Install the Debian packages 'libmatio-dev pkg-config' "
    "(sudo apt-get install libmatio-dev pkg-config) or run 'make deps'.")
endif()
if(FAMVR_BUILD_TESTS)
  famvr_require(GTest libgtest-dev)
endif()
if(FAMVR_BUILD_BENCHMARKS)
  famvr_require(benchmark libbenchmark-dev)
endif()

# The C++ API (nlopt.hpp) lives in NLopt::nlopt_cxx on Debian.
if(TARGET NLopt::nlopt_cxx)
  set(FAMVR_NLOPT_TARGET NLopt::nlopt_cxx)
elseif(TARGET NLopt::nlopt)
  set(FAMVR_NLOPT_TARGET NLopt::nlopt)
else()
  message(FATAL_ERROR "famvr: NLopt found but without its C++ library; install libnlopt-cxx-dev.")
endif()

# MPI (issue 9): Debian's Open MPI. -DFAMVR_WITH_MPI=OFF builds without it.
if(FAMVR_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR
      "famvr: MPI not found. Install the Debian packages 'libopenmpi-dev openmpi-bin' "
      "(or run 'make deps'), or configure with -DFAMVR_WITH_MPI=OFF.")
  endif()
  find_program(FAMVR_MPIEXEC NAMES mpirun mpiexec HINTS ${MPI_CXX_COMPILER_DIR})
endif()

# The Python module (python/, issue 16): built when Debian's python3-dev, python3-numpy and
# pybind11-dev are present. Debian's /usr/bin/python3 is preferred: the python3 first on PATH
# may be a pyenv / virtualenv interpreter without numpy. -DFAMVR_WITH_PYTHON=OFF skips it.
option(FAMVR_WITH_PYTHON "Build the famvr Python module when pybind11 and numpy are found" ON)
set(FAMVR_PYTHON_FOUND OFF)
if(FAMVR_WITH_PYTHON)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development NumPy QUIET)
  if(Python3_FOUND AND Python3_NumPy_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    set(FAMVR_PYTHON_FOUND ON)
    message(STATUS "famvr: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")
  else()
    message(STATUS "famvr: no Python module (needs Debian's python3-dev python3-numpy pybind11-dev; 'make deps')")
  endif()
endif()
