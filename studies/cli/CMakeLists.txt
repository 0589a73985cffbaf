# studies/cli: the `famvr` program, a thin front end of the command layer (studies/commands/):
# main.cpp and the CLI11 adapter that makes every command's flags from its option table.
add_library(famvr_cli_adapter cli_adapter.cpp)
target_link_libraries(famvr_cli_adapter PUBLIC famvr_commands CLI11::CLI11)

add_executable(famvr main.cpp)
target_link_libraries(famvr PRIVATE famvr_cli_adapter)
target_compile_definitions(famvr PRIVATE FAMVR_VERSION="${PROJECT_VERSION}")
set_target_properties(famvr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
