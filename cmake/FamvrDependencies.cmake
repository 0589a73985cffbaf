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
# Boost.Random (header-only) for the portable normal draws of the fit distribution (X11).
famvr_require(Boost libboost-dev)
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
