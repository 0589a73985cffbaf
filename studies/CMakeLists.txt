# libfamvr_io: validated files (actuator, arm, study), atomic writes, number text.
add_library(famvr_io
  io/json_fields.cpp
  io/actuator_file.cpp
  io/arm_file.cpp
  io/atomic_file.cpp
)
target_link_libraries(famvr_io PUBLIC famvr_core nlohmann_json::nlohmann_json)

# libfamvr_studies: sensitivity, transition maps, sweeps, tuning (added by their issues).

# The command-line program.
add_library(famvr_cli_common cli/cli_common.cpp)
target_link_libraries(famvr_cli_common PUBLIC famvr_io CLI11::CLI11)
target_compile_definitions(famvr_cli_common PRIVATE FAMVR_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(famvr
  cli/main.cpp
  cli/cmd_actuator.cpp
)
target_link_libraries(famvr PRIVATE famvr_cli_common)
target_compile_definitions(famvr PRIVATE FAMVR_VERSION="${PROJECT_VERSION}")
set_target_properties(famvr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# libfamvr_tuning: NLopt minimization for famvr tune / tune-csf.
add_library(famvr_tuning nlopt_minimizer.cpp)
target_include_directories(famvr_tuning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(famvr_tuning PUBLIC ${FAMVR_NLOPT_TARGET})
