# studies/commands: the command layer shared by the front ends (issue 27). Each command is one
# cmd_<name>.cpp: its option table (option_table.h: flag, Python keyword, unit, range, default,
# help), its run function and its entry in the registry (command_registry.h). Neither CLI11 nor
# pybind11: the CLI (studies/cli/) and the Python module (python/) are thin adapters of this
# library and do not depend on each other. May use every other room.
add_library(famvr_commands
  command_common.cpp
  command_registry.cpp
  study_output.cpp
  transition_output.cpp
  uncertainty_parts.cpp
  cmd_actuator.cpp
  cmd_sensitivity.cpp
  cmd_control_map.cpp
  cmd_transition_map.cpp
  cmd_force_strain.cpp
  cmd_simulate.cpp
  cmd_fit.cpp
  cmd_identify.cpp
  cmd_synthesize_characterization.cpp
  cmd_sweep.cpp
  cmd_merge.cpp
  cmd_tune.cpp
  cmd_tune_csf.cpp
  cmd_robust_csf.cpp
  cmd_transition_risk.cpp
  cmd_plan_characterization.cpp
  cmd_gsa.cpp
  cmd_anti_chatter.cpp
  cmd_reproduce.cpp
  cmd_export.cpp
  cmd_rerun.cpp
  cmd_plot.cpp
)
target_link_libraries(famvr_commands PUBLIC famvr_io famvr_maps famvr_fitting famvr_sweep famvr_tuning famvr_gsa
                                            famvr_uncertainty famvr_export famvr_distributed famvr_common)
target_compile_definitions(famvr_commands PRIVATE FAMVR_VERSION="${PROJECT_VERSION}")
# famvr reproduce: the commit for its manifest (the study files are found at run time, studies/io/install_paths.h).
set_source_files_properties(cmd_reproduce.cpp PROPERTIES COMPILE_DEFINITIONS "FAMVR_GIT_COMMIT=\"${FAMVR_GIT_COMMIT}\"")

# The generated section of docs/input_ranges.md (make docs; a test fails when it is stale).
add_executable(famvr_option_docs option_docs_main.cpp)
target_link_libraries(famvr_option_docs PRIVATE famvr_commands)
