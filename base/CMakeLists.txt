# base/: below every other folder: the error type for bad input (InputError), which
# fitting/ and every room of studies/ throw, and the one CSV reader and cell writer
# (csv.h) of the lab data fitting/ reads and of every table studies/ writes.
# May use the standard library only.
add_library(famvr_base csv.cpp input_files.cpp)
target_include_directories(famvr_base PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
