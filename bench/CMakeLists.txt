# Google Benchmark programs (make bench). Timing is reported, never asserted.
add_executable(famvr_bench bench_actuator.cpp bench_simulator.cpp)
target_link_libraries(famvr_bench PRIVATE famvr_core benchmark::benchmark_main)
