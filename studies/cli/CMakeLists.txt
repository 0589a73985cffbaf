# studies/cli: the `famvr` program. famvr_commands holds every command (one cmd_*.cpp per
# command), the run functions they share (command_runs.h) and the output writers; the
# executable is main.cpp alone, and the Python module (python/) links the same library.
# May use every other room.
add_library(famvr_cli_common cli_common.cpp)
target_link_libraries(famvr_cli_common PUBLIC famvr_io CLI11::CLI11)

# A new command: add its cmd_<name>.cpp to this list.
add_library(famvr_commands
  cmd_actuator.cpp
  study_output.cpp
  transition_output.cpp
  cmd_sensitivity.cpp
  cmd_control_map.cpp
  cmd_transition_map.cpp
  cmd_force_strain.cpp
  cmd_simulate.cpp
  cmd_fit.cpp
  cmd_synthesize_characterization.cpp
  cmd_sweep.cpp
  cmd_merge.cpp
  cmd_tune.cpp
  cmd_tune_csf.cpp
  cmd_robust_csf.cpp
  cmd_transition_risk.cpp
  cmd_plan_characterization.cpp
  uncertainty_parts.cpp
  cmd_gsa.cpp
  cmd_anti_chatter.cpp
  cmd_reproduce.cpp
  cmd_export.cpp
  cmd_rerun.cpp
  cmd_plot.cpp
)
target_link_libraries(famvr_commands PUBLIC famvr_cli_common famvr_maps famvr_fitting famvr_sweep famvr_tuning
                                            famvr_gsa famvr_uncertainty famvr_export famvr_distributed famvr_common)
target_compile_definitions(famvr_commands PRIVATE FAMVR_VERSION="${PROJECT_VERSION}")
# famvr reproduce: the commit for its manifest. The study files it runs (fig10.json, ...) are found
# at run time as the data are (StudiesDirectory, studies/io/install_paths.h), not compiled in.
set_source_files_properties(cmd_reproduce.cpp PROPERTIES COMPILE_DEFINITIONS "FAMVR_GIT_COMMIT=\"${FAMVR_GIT_COMMIT}\"")

add_executable(famvr main.cpp)
target_link_libraries(famvr PRIVATE famvr_commands)
target_compile_definitions(famvr PRIVATE FAMVR_VERSION="${PROJECT_VERSION}")
set_target_properties(famvr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
