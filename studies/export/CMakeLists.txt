# studies/export: famvr output folders for other tools: CSV tables read back and
# every table and summary of a folder written into one MAT-file (libmatio).
# May use io/ and core/.
add_library(famvr_export csv_table.cpp matlab_names.cpp mat_export.cpp)
target_link_libraries(famvr_export PUBLIC famvr_io PRIVATE PkgConfig::MATIO)
