# fuzz/: libFuzzer targets of the file readers (issue 13), built with clang++ by
# `make fuzz` (-DFAMVR_FUZZ=ON); seed corpora in fuzz/corpus/<target>/, crash
# reproducers in fuzz/regressions/<target>/.
set(FAMVR_FUZZ_TARGETS
  fuzz_csv:famvr_base
  fuzz_characterization_csv:famvr_fitting
  fuzz_recording_csv:famvr_fitting
  fuzz_actuator_json:famvr_io
  fuzz_arm_json:famvr_io
  fuzz_study_json:famvr_io
  fuzz_sweep_space:famvr_sweep
  fuzz_sweep_partial:famvr_sweep
  fuzz_merge_input:famvr_sweep
)
foreach(entry ${FAMVR_FUZZ_TARGETS})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${lib} famvr_io)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE FAMVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
