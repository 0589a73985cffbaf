# studies/tuning: NLopt minimization, trajectory sets, famvr tune (gains, c_SF) and
# the c_SF design curve of tune-csf. May use sweep/, io/, distributed/, common/ and core/.
add_library(famvr_tuning
  nlopt_minimizer.cpp
  trajectory_set.cpp
  tuning.cpp
  csf_curve.cpp
  anti_chatter.cpp
)
target_include_directories(famvr_tuning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(famvr_tuning PUBLIC famvr_sweep ${FAMVR_NLOPT_TARGET})
