# studies/sampling: the one sampling layer (issue 14; docs/model.md sections 14, 15):
# distributions of uncertain inputs, factor sets, unit-cube designs (Sobol' with a
# random shift, random, Latin hypercube), Saltelli and Morris designs, design CSV
# files. Used by sweeps (studies/sweep), `famvr gsa` (studies/gsa) and the
# uncertainty commands. May use io/ and Boost (Random, Math; header-only).
add_library(famvr_sampling
  distribution.cpp
  factor_set.cpp
  unit_design.cpp
  saltelli_design.cpp
  morris_design.cpp
  design_csv.cpp
)
target_link_libraries(famvr_sampling PUBLIC famvr_io Boost::headers)
