# The folders' dependency rules (who may include whom) checked on every source file.
add_test(NAME layers_includes COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                                      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
set_tests_properties(layers_includes PROPERTIES TIMEOUT 60)
