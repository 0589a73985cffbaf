# studies/: everything built on the core that reads or writes files, runs many
# simulations or talks to the user. One CMake library per folder; dependencies
# point one way: {cli, python} -> commands -> {maps, tuning, gsa, export} -> sweep -> sampling -> {io, distributed, common} -> {core, base};
# fitting/ -> {core, base}; base/ (InputError) is below every folder but core/, which uses none.
set(CMAKE_UNITY_BUILD ${FAMVR_UNITY_BUILD})  # batches of sources (top-level CMakeLists.txt)
add_subdirectory(common)
add_subdirectory(io)
add_subdirectory(distributed)
add_subdirectory(sampling)
add_subdirectory(sweep)
if(NOT FAMVR_FUZZ)  # the fuzz build needs only the readers (io, sampling, sweep)
  add_subdirectory(maps)
  add_subdirectory(tuning)
  add_subdirectory(gsa)
  add_subdirectory(export)
  add_subdirectory(uncertainty)
  add_subdirectory(commands)
  add_subdirectory(cli)
endif()
