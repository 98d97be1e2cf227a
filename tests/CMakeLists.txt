find_package(GTest REQUIRED)
include(GoogleTest)

# The ROS 2 tests (tests/ros2/) talk to `ratslam --ros2` through Cyclone DDS, the other ROS 2
# middleware, with message types its idlc makes from ROS 2's layouts (tests/ros2/idl/).
enable_language(C)  # idlc generates C
find_package(CycloneDDS REQUIRED)  # Debian: cyclonedds-dev, cyclonedds-tools (idlc)
idlc_generate(TARGET ratslam_ros2_idl
              FILES ${CMAKE_CURRENT_SOURCE_DIR}/ros2/idl/ros2_test_messages.idl
              DEFAULT_EXTENSIBILITY final WARNINGS no-implicit-extensibility)
# A library of the generated C, so that the test programs (C++, one shared precompiled header)
# compile no C source of their own.
add_library(ratslam_ros2_test_types STATIC)
target_link_libraries(ratslam_ros2_test_types PRIVATE ratslam_ros2_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(ratslam_ros2_test_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# One executable per X_test.cpp, mirroring the source tree (tests/slam/view_cells_test.cpp, ...).
file(GLOB_RECURSE RATSLAM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# GoogleTest, OpenCV's core and the common standard headers, precompiled once and reused by every
# test program: parsing them was about half of a small test's compile time. (The first test
# program builds the header; the others reuse it, so all share the same compile flags.)
option(RATSLAM_TEST_PCH "Precompile the headers the test programs share" ON)
set(RATSLAM_TEST_PCH_OWNER "")
foreach(test_source ${RATSLAM_TEST_SOURCES})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  if(RATSLAM_TEST_PCH)
    if(RATSLAM_TEST_PCH_OWNER STREQUAL "")
      set(RATSLAM_TEST_PCH_OWNER ${test_name})
      target_precompile_headers(${test_name} PRIVATE
          <gtest/gtest.h> <opencv2/core.hpp> <cmath> <filesystem> <fstream> <random> <string>
          <vector>)
    else()
      target_precompile_headers(${test_name} REUSE_FROM ${RATSLAM_TEST_PCH_OWNER})
    endif()
  endif()
  target_link_libraries(${test_name} PRIVATE ratslam_host GTest::gtest GTest::gtest_main)
  target_include_directories(${test_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${test_name} PRIVATE
      RATSLAM_SHARED_DATA_DIR="${RATSLAM_SHARED_DATA_DIR}"
      RATSLAM_CLI_PATH="$<TARGET_FILE:ratslam>")
  if(test_source MATCHES "bag|cdr")
    # These tests write bags: ROS 1 ones with rosbag_storage, ROS 2 ones with Fast CDR.
    target_link_libraries(${test_name} PRIVATE ratslam_rosbag_deps fastcdr)
  endif()
  if(test_source MATCHES "/live_view/")
    target_link_libraries(${test_name} PRIVATE ratslam_live_view)  # not part of ratslam_host
  endif()
  if(test_source MATCHES "/ros2/")
    # ratslam_ros2 is not part of ratslam_host; the tests run the program too.
    target_link_libraries(${test_name} PRIVATE ratslam_ros2 ratslam_ros2_test_types
                                               CycloneDDS::ddsc fastcdr)
    add_dependencies(${test_name} ratslam)
  endif()
  if(test_source MATCHES "/cli/")
    add_dependencies(${test_name} ratslam)  # these tests run the program itself
  endif()
  if(RATSLAM_SANITIZE)
    # One CTest test per executable: each sanitized process start costs ~0.5 s of CPU (ASan
    # setting up ~250 shared libraries), too much to pay per test case and per discovery.
    add_test(NAME ${test_name} COMMAND ${test_name})
  else()
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# Every shipped configs/*.ini loads and validates: `ratslam config` reads it as a run would and
# exits non-zero naming the key on a bad one.
if(NOT RATSLAM_SANITIZE)
  file(GLOB RATSLAM_SHIPPED_CONFIGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/*.ini)
  foreach(config ${RATSLAM_SHIPPED_CONFIGS})
    get_filename_component(config_name ${config} NAME_WE)
    add_test(NAME shipped_config.${config_name} COMMAND ratslam config --config ${config})
  endforeach()
endif()

# The CMake package: install the project, build a consumer against it.
add_subdirectory(package)
add_subdirectory(layering)  # an upward include between the host's layers fails to compile
add_subdirectory(live_view)  # the live view's window, under xvfb-run
if(NOT RATSLAM_SANITIZE)
  add_subdirectory(lint)  # format_check, source_lint, tidy_check: once, not again sanitized
endif()

if(RATSLAM_SANITIZE)
  add_subdirectory(fuzz)  # the libFuzzer targets and their bounded runs
else()
  add_subdirectory(sanitized)  # sanitized_suite: this suite again under ASan + UBSan
endif()
