# Google Benchmark programs (make bench). Timing is reported, never asserted.
add_executable(famvr_bench bench_actuator.cpp bench_simulator.cpp)
target_link_libraries(famvr_bench PRIVATE famvr_core benchmark::benchmark_main)

# Sweep throughput on a Figure 11 subset, 1 thread and all threads, and the speed-up (issue 6).
add_executable(famvr_sweep_bench bench_sweep.cpp)
target_link_libraries(famvr_sweep_bench PRIVATE famvr_sweep benchmark::benchmark)
target_compile_definitions(famvr_sweep_bench PRIVATE FAMVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The converged reference of the valve path (issue 33): the previous RK4 with its step halved
# until converged, beside the stiff integrator (docs/decisions.md; tests/data/valve_reference.csv).
add_executable(valve_reference valve_reference.cpp)
target_link_libraries(valve_reference PRIVATE famvr_io)
