# studies/common: what every room of studies/ uses (progress on stderr).
# May use the standard library only; nothing here includes another folder of studies/.
add_library(famvr_common INTERFACE)
target_include_directories(famvr_common INTERFACE ${PROJECT_SOURCE_DIR})
