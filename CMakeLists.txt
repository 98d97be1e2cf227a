cmake_minimum_required(VERSION 3.20)
project(ratslam VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(RATSLAM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RATSLAM_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)

# Where the third-party datasets live (tests that need them skip when absent).
set(RATSLAM_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding the shared evaluation datasets")

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)

add_compile_options(-Wall -Wextra)

# The RatSLAM system: view cells, pose cells, experience map, odometry, I/O, demo route.
file(GLOB RATSLAM_HOST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/host/slam/*.cpp
     ${CMAKE_SOURCE_DIR}/host/io/*.cpp
     ${CMAKE_SOURCE_DIR}/host/synth/*.cpp
     ${CMAKE_SOURCE_DIR}/host/pipeline/*.cpp)
add_library(ratslam_host STATIC ${RATSLAM_HOST_SOURCES})
target_include_directories(ratslam_host PUBLIC ${CMAKE_SOURCE_DIR}/host)
target_link_libraries(ratslam_host PUBLIC ${OpenCV_LIBS} Eigen3::Eigen TBB::tbb
                                          nlohmann_json::nlohmann_json spdlog::spdlog)
set_target_properties(ratslam_host PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The command-line program: one file per subcommand.
file(GLOB RATSLAM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/cli/*.cpp)
add_executable(ratslam ${RATSLAM_CLI_SOURCES})
target_link_libraries(ratslam PRIVATE ratslam_host CLI11::CLI11)

if(RATSLAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RATSLAM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
