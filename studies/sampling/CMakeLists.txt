# studies/sampling: the one sampling layer (issue 14; docs/model.md sections 14, 15):
# distributions of uncertain inputs, factor sets, unit-cube designs (Sobol' with a
# random shift, random, Latin hypercube), Saltelli and Morris designs, design CSV
# files, and the fit's coefficient distribution (X11, fit_distribution). Used by sweeps (studies/sweep), `famvr gsa` (studies/gsa) and the
# uncertainty commands. May use io/ and Boost (Random, Math; header-only).
add_library(famvr_sampling
  distribution.cpp
  factor_set.cpp
  unit_design.cpp
  saltelli_design.cpp
  morris_design.cpp
  design_csv.cpp
  fit_distribution.cpp
)
target_link_libraries(famvr_sampling PUBLIC famvr_io Boost::headers Eigen3::Eigen OpenMP::OpenMP_CXX)
