cmake_minimum_required(VERSION 3.20)
project(ratslam VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# compile_commands.json: the compile lines clang-tidy needs (tests/lint, tidy_check).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(RATSLAM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RATSLAM_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(RATSLAM_ENGINE_ONLY
       "Build only the engine's Vulkan backend and bench/vulkan_kernels_bench (bench/gpu.sh): \
needs CMake, a C++17 compiler, the Vulkan headers and loader, and glslc; nothing else" OFF)

if(RATSLAM_ENGINE_ONLY)
  add_compile_options(-Wall -Wextra)
  add_subdirectory(engine)
  add_executable(vulkan_kernels_bench bench/vulkan_kernels_bench.cpp)
  target_link_libraries(vulkan_kernels_bench PRIVATE ratslam_engine_vulkan)
  target_include_directories(vulkan_kernels_bench PRIVATE ${CMAKE_SOURCE_DIR}/engine)
  return()  # none of the host, test or benchmark dependencies below
endif()

# Where the third-party datasets live (tests that need them skip when absent).
set(RATSLAM_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding the shared evaluation datasets")

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio dnn objdetect)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
# FFTW makes the Gist descriptor's DFTs ~6x faster than cv::dft; optional because it is GPL-2+
# (docs/dependencies.md). Without it the Gist front end uses cv::dft.
option(RATSLAM_WITH_FFTW "Use FFTW (single precision) for the Gist descriptor's DFTs" ON)
if(RATSLAM_WITH_FFTW)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(FFTW3F fftw3f)
  endif()
  if(NOT FFTW3F_FOUND)
    message(WARNING "fftw3f not found (Debian: libfftw3-dev): Gist uses cv::dft")
  endif()
endif()
find_package(SQLite3 REQUIRED)
# ROS 2 bags (host/io/cdr_messages.cpp): Debian's libfastcdr-dev decodes their CDR messages.
find_package(fastcdr REQUIRED)
# The experience map's pose-graph back end (--map-solver ceres; host/slam/pose_graph_solver.hpp).
find_package(Ceres REQUIRED)
# Indexed sequence search's candidate index (host/sequence_matching/sequence_index.hpp): hnswlib,
# header-only (Debian: libhnswlib-dev).
find_path(HNSWLIB_INCLUDE_DIR hnswlib/hnswlib.h)
if(NOT HNSWLIB_INCLUDE_DIR)
  message(FATAL_ERROR "hnswlib not found (Debian: libhnswlib-dev); indexed sequence search needs it")
endif()

add_compile_options(-Wall -Wextra)
include(cmake/ratslam_build_speed.cmake)  # unity batches, lld
include(cmake/ratslam_sanitize.cmake)  # RATSLAM_SANITIZE: ASan + UBSan build, fuzzers

add_subdirectory(engine)

# The RatSLAM system, one library per layer of host/ (cmake/ratslam_layers.cmake; bottom first,
# each linked to the layers it includes): docs/architecture.md draws them.
include(cmake/ratslam_layers.cmake)
# Header-only helpers every layer may use (parameter checks, text fields), and the third-party
# libraries of the whole host.
ratslam_add_layer(common LINKS ratslam_engine ${OpenCV_LIBS} Eigen3::Eigen TBB::tbb
                               nlohmann_json::nlohmann_json spdlog::spdlog)
# The RatSLAM core: view cells, pose cells, experience map, visual odometry.
ratslam_add_layer(slam LINKS ratslam_common)
target_link_libraries(ratslam_slam PRIVATE Ceres::ceres)  # --map-solver ceres
ratslam_add_layer(detection LINKS ratslam_common)
# File formats and frame sources; ROS 1 bag input (host/io/rosbag_source.cpp): its headers and
# libraries (see the file).
include(cmake/rosbag_dependencies.cmake)
ratslam_rosbag_compile(${CMAKE_SOURCE_DIR}/host/io/rosbag_source.cpp)
# SQLite: the ROS 2 bag reader and (above) the map store; Fast CDR: ROS 2 messages.
ratslam_add_layer(io LINKS ratslam_slam SQLite::SQLite3)
target_link_libraries(ratslam_io PRIVATE ${RATSLAM_ROSBAG_LIBRARIES} fastcdr)
ratslam_add_layer(frontends LINKS ratslam_detection ratslam_io ratslam_slam)
if(FFTW3F_FOUND)
  # Full library paths, so the installed package needs no pkg-config lookup of its own.
  target_link_libraries(ratslam_frontends PRIVATE ${FFTW3F_LINK_LIBRARIES})
  target_include_directories(ratslam_frontends PRIVATE ${FFTW3F_INCLUDE_DIRS})
  target_compile_definitions(ratslam_frontends PRIVATE RATSLAM_HAVE_FFTW)
endif()
ratslam_add_layer(sequence_matching LINKS ratslam_frontends)
target_include_directories(ratslam_sequence_matching SYSTEM PRIVATE ${HNSWLIB_INCLUDE_DIR})
# The indexed search's inner loops (the host SAD over every window's frames, the windows'
# enhancement, the index's int8 dot products): -O3 lets the compiler vectorise them whatever the
# build type (bench/indexed_sequence_bench.cpp measures it).
set_source_files_properties(${CMAKE_SOURCE_DIR}/host/sequence_matching/descriptor_distance.cpp
                            ${CMAKE_SOURCE_DIR}/host/sequence_matching/sequence_index.cpp
                            ${CMAKE_SOURCE_DIR}/host/sequence_matching/column_enhancement.cpp
                            PROPERTIES COMPILE_OPTIONS -O3)
# A whole run's configuration (core + front-end + sequence parameters) and its INI form.
ratslam_add_layer(config LINKS ratslam_sequence_matching ratslam_frontends ratslam_io)
ratslam_add_layer(eval LINKS ratslam_config ratslam_sequence_matching ratslam_frontends)
# The front ends, one entry each (name, help, view cells, eval front end, map-store kind).
ratslam_add_layer(registry LINKS ratslam_eval)
ratslam_add_layer(store LINKS ratslam_registry ratslam_config ratslam_io SQLite::SQLite3)
ratslam_add_layer(pipeline LINKS ratslam_registry ratslam_store)
ratslam_add_layer(synth LINKS ratslam_io)
# `ratslam tune`: trials of a search space on a calibration set (host/tune/).
ratslam_add_layer(tune LINKS ratslam_pipeline)
# The live view (`--view`): a window drawn with OpenCV's highgui (Qt) on an X display. Only the
# program and the live-view tests link it, not ratslam_host, so nothing else loads Qt.
if(NOT TARGET opencv_highgui)
  message(FATAL_ERROR "OpenCV's highgui module is missing (Debian: libopencv-highgui-dev, part of "
                      "libopencv-dev); the live view (host/live_view/) needs it")
endif()
find_package(X11 REQUIRED)  # live_view_window.cpp asks Xlib whether the display opens
ratslam_add_layer(live_view LINKS ratslam_pipeline opencv_highgui X11::X11)
# ROS 2 topics in and out (`--ros2`) over Fast DDS, ROS 2's default middleware, without a ROS
# installation (docs/ros2.md). Only the program and the ROS 2 tests link it, like the live view.
find_package(fastrtps REQUIRED)  # Debian: libfastrtps-dev
ratslam_add_layer(ros2 LINKS ratslam_pipeline fastrtps fastcdr)
# Every layer: what the programs, tests, benchmarks, fuzzers, the Python module and the installed
# package (ratslam::ratslam) link.
add_library(ratslam_host INTERFACE)
target_link_libraries(ratslam_host INTERFACE ratslam_pipeline ratslam_synth ratslam_tune)

# The command-line program: one file per subcommand.
file(GLOB RATSLAM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/cli/*.cpp)
add_executable(ratslam ${RATSLAM_CLI_SOURCES})
ratslam_layer_include_root(cli RATSLAM_CLI_INCLUDE_ROOT)
target_include_directories(ratslam PRIVATE ${RATSLAM_CLI_INCLUDE_ROOT})
target_link_libraries(ratslam PRIVATE ratslam_host ratslam_live_view ratslam_ros2 CLI11::CLI11)
# One unity batch for the subcommands: each file otherwise compiles the header-only CLI11 again
# (about 12 s of CPU per file); the program links the whole host anyway, so batching costs it
# nothing (cmake/ratslam_build_speed.cmake says why the library itself is not batched).
set_target_properties(ratslam PROPERTIES UNITY_BUILD ON)

# `cmake --install` and find_package(ratslam) -> ratslam::ratslam (see the file).
include(cmake/ratslam_package.cmake)

if(RATSLAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The Python module `ratslam` (pybind11) and its pytest suite (see the file).
option(RATSLAM_BUILD_PYTHON "Build the Python module (python/)" ON)
if(RATSLAM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(RATSLAM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
