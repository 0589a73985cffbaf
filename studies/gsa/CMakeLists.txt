# studies/gsa: global sensitivity analysis (issue 14; docs/model.md X12-X17): the
# validation functions with closed-form indices, the Sobol' (Saltelli, Jansen) and
# Morris estimators with bootstrap intervals, the Wilson interval of the chatter
# probability, the gsa study and its run on the sweep engine, analyzed in three stages:
# estimates (gsa_estimates), typed tables (gsa_tables), writers (gsa_writers). May use
# sampling/, sweep/, io/, distributed/, common/ and core/.
add_library(famvr_gsa
  test_functions.cpp
  sobol_indices.cpp
  morris_indices.cpp
  gsa_study.cpp
  gsa_estimates.cpp
  gsa_tables.cpp
  gsa_writers.cpp
  gsa_run.cpp
  flat_tables.cpp
)
target_link_libraries(famvr_gsa PUBLIC famvr_sampling famvr_sweep OpenMP::OpenMP_CXX)
