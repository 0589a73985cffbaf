# studies/: everything built on the core that reads or writes files, runs many
# simulations or talks to the user. One CMake library per folder; dependencies
# point one way: cli -> {maps, sweep, tuning} -> {io, distributed, common} -> core.
add_subdirectory(common)
add_subdirectory(io)
add_subdirectory(distributed)
add_subdirectory(maps)
add_subdirectory(sweep)
add_subdirectory(tuning)
add_subdirectory(uncertainty)
add_subdirectory(cli)
