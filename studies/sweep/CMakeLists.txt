# studies/sweep: parameter spaces, the parallel resumable sweep driver, partial and
# final result tables, and the evaluation of one point (a closed-loop simulation).
# May use sampling/, io/, distributed/, common/ and core/.
add_library(famvr_sweep
  sweep_space.cpp
  sweep_results.cpp
  sweep_partial.cpp
  sweep_driver.cpp
  point_evaluation.cpp
  point_setters.cpp
  simulation_metrics.cpp
  simulation_sweep.cpp
)
target_link_libraries(famvr_sweep PUBLIC famvr_sampling famvr_io famvr_distributed famvr_common OpenMP::OpenMP_CXX)
