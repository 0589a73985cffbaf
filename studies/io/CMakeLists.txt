# studies/io: file formats. Validated actuator, arm and study files, dotted field
# paths into JSON, atomic writes, number text. May use core/ only.
add_library(famvr_io
  json_fields.cpp
  input_file.cpp
  numeric_field.cpp
  actuator_file.cpp
  arm_file.cpp
  atomic_file.cpp
  json_path.cpp
  study_file.cpp
)
target_link_libraries(famvr_io PUBLIC famvr_core nlohmann_json::nlohmann_json)
# Study files default to the project's data/ files (data/latex_fam.json, data/arm.json).
set_source_files_properties(study_file.cpp PROPERTIES COMPILE_DEFINITIONS FAMVR_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
