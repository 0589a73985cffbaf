# studies/: everything built on the core that reads or writes files, runs many
# simulations or talks to the user. One CMake library per folder; dependencies
# point one way: cli -> {maps, sweep, tuning, export} -> {io, distributed, common} -> core.
add_subdirectory(common)
add_subdirectory(io)
add_subdirectory(distributed)
add_subdirectory(sweep)
if(NOT FAMVR_FUZZ)  # the fuzz build needs only the readers (io, sweep)
  add_subdirectory(maps)
  add_subdirectory(tuning)
  add_subdirectory(export)
  add_subdirectory(cli)
endif()
