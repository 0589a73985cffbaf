# A C++ user's project against an installed famvr: find_package(famvr) gives famvr::core.
cmake_minimum_required(VERSION 3.22)
project(famvr_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(famvr 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE famvr::core)
