# libfamvr_io: validated files (actuator, arm, study), atomic writes, number text.
add_library(famvr_io
  io/json_fields.cpp
  io/actuator_file.cpp
  io/arm_file.cpp
  io/atomic_file.cpp
  json_path.cpp
  study_file.cpp
)
target_link_libraries(famvr_io PUBLIC famvr_core nlohmann_json::nlohmann_json)
# Study files default to the project's data/ files (data/latex_fam.json, data/arm.json).
set_source_files_properties(study_file.cpp PROPERTIES COMPILE_DEFINITIONS FAMVR_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# libfamvr_studies: sensitivity, transition maps, sweeps, tuning (added by their issues).
add_library(famvr_studies
  sensitivity.cpp
  transition_map.cpp
  control_map.cpp
  force_strain.cpp
)
target_link_libraries(famvr_studies PUBLIC famvr_core)

# libfamvr_sweep: parameter spaces, the parallel resumable sweep driver, result tables (issue 6).
add_library(famvr_sweep
  sweep_space.cpp
  sweep_results.cpp
  sweep_partial.cpp
  sweep_driver.cpp
  point_evaluation.cpp
  simulation_sweep.cpp
)
target_link_libraries(famvr_sweep PUBLIC famvr_io famvr_distributed OpenMP::OpenMP_CXX)

# libfamvr_distributed: MPI session and the dynamic work queue over ranks (issue 9).
add_library(famvr_distributed
  distributed/mpi_session.cpp
  distributed/work_queue.cpp
)
target_include_directories(famvr_distributed PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(famvr_distributed PUBLIC OpenMP::OpenMP_CXX)
if(FAMVR_WITH_MPI)
  target_link_libraries(famvr_distributed PUBLIC MPI::MPI_CXX)
  target_compile_definitions(famvr_distributed PRIVATE FAMVR_HAVE_MPI=1)
endif()

# The command-line program.
add_library(famvr_cli_common cli/cli_common.cpp)
target_link_libraries(famvr_cli_common PUBLIC famvr_io CLI11::CLI11)
target_compile_definitions(famvr_cli_common PRIVATE FAMVR_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(famvr
  cli/main.cpp
  cli/cmd_actuator.cpp
  cli/study_output.cpp
  cli/transition_output.cpp
  cli/cmd_sensitivity.cpp
  cli/cmd_control_map.cpp
  cli/cmd_transition_map.cpp
  cli/cmd_force_strain.cpp
  cli/cmd_simulate.cpp
  cli/cmd_fit.cpp
  cli/cmd_synthesize_characterization.cpp
  cli/cmd_sweep.cpp
  cli/cmd_merge.cpp
  cli/cmd_tune.cpp
  cli/cmd_tune_csf.cpp
  cli/cmd_reproduce.cpp
)
target_link_libraries(famvr PRIVATE famvr_cli_common famvr_studies famvr_fitting famvr_sweep famvr_tuning famvr_distributed)
target_compile_definitions(famvr PRIVATE FAMVR_VERSION="${PROJECT_VERSION}")
# famvr reproduce: the commit for its manifest and the study files it runs (studies/fig10.json, ...).
set_source_files_properties(cli/cmd_reproduce.cpp PROPERTIES COMPILE_DEFINITIONS
  "FAMVR_GIT_COMMIT=\"${FAMVR_GIT_COMMIT}\";FAMVR_STUDIES_DIR=\"${PROJECT_SOURCE_DIR}/studies\"")
set_target_properties(famvr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# libfamvr_tuning: NLopt minimization, trajectory sets, famvr tune (gains, c_SF) and tune-csf (issue 7).
add_library(famvr_tuning
  nlopt_minimizer.cpp
  trajectory_set.cpp
  tuning.cpp
  csf_curve.cpp
)
target_include_directories(famvr_tuning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(famvr_tuning PUBLIC famvr_sweep ${FAMVR_NLOPT_TARGET})
