# studies/io: file formats. Validated actuator, arm and study files, dotted field
# paths into JSON, atomic writes, number text. May use base/ and core/ only.
add_library(famvr_io
  json_fields.cpp
  input_file.cpp
  numeric_field.cpp
  actuator_file.cpp
  arm_file.cpp
  atomic_file.cpp
  json_path.cpp
  study_file.cpp
  adaptation_config.cpp
  install_paths.cpp
  provenance.cpp
)
target_link_libraries(famvr_io PUBLIC famvr_base famvr_core nlohmann_json::nlohmann_json PRIVATE ${CMAKE_DL_LIBS})
# provenance.cpp: the generated famvr_build_info.h (version, git commit of the build).
add_dependencies(famvr_io famvr_build_info)
set_source_files_properties(provenance.cpp PROPERTIES INCLUDE_DIRECTORIES ${PROJECT_BINARY_DIR}/generated
                            OBJECT_DEPENDS ${FAMVR_BUILD_INFO_HEADER})
# Study files default to the shipped data/ files, found at run time (install_paths.h).
