# base/: below every other folder: the error type for bad input (InputError), which
# fitting/ and every room of studies/ throw. May use the standard library only.
add_library(famvr_base INTERFACE)
target_include_directories(famvr_base INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
