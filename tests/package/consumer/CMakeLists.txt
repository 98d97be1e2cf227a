# A project outside this tree that uses the installed package (tests/package runs it).
cmake_minimum_required(VERSION 3.20)
project(ratslam_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ratslam 0.1 REQUIRED)
if(NOT ratslam_LICENSE STREQUAL "GPL-3.0-or-later")
  message(FATAL_ERROR "the ratslam package does not state its licence (ratslam_LICENSE)")
endif()
add_executable(ratslam_consumer main.cpp)
target_link_libraries(ratslam_consumer PRIVATE ratslam::ratslam)
