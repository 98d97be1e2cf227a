# ROS 1 bags: what host/io/rosbag_source.cpp (and the tests that write bags) need to read
# and write ROS 1 bags without a ROS install: Debian's librosbag-storage-dev, libsensor-msgs-dev,
# libnav-msgs-dev and libroscpp-core-dev.
#
# Found by hand because the packages' own rosbag_storageConfig.cmake (catkin-generated) goes on to
# find_package(pluginlib), which Debian ships as the ROS 2 (ament) package: configuring it runs
# ament's Python helpers and fails without a ROS 2 Python environment. rosbag/bag.h still includes
# <pluginlib/class_loader.hpp>, so the ROS 2 headers it reaches (pluginlib, class_loader,
# rcpputils, rcutils, ament_index_cpp; all dependencies of librosbag-storage-dev) are on the
# include path; none of their libraries is linked (the bag code never loads a plugin).
set(_ratslam_rosbag_headers
    "rosbag/bag.h:librosbag-storage-dev"
    "sensor_msgs/CompressedImage.h:libsensor-msgs-dev"
    "nav_msgs/Odometry.h:libnav-msgs-dev"
    "ros/serialization.h:libroscpp-core-dev"
    "pluginlib/class_loader.hpp:pluginlib-dev"
    "class_loader/class_loader.hpp:libclass-loader-dev"
    "rcpputils/shared_library.hpp:librcpputils-dev"
    "rcutils/types.h:librcutils-dev"
    "ament_index_cpp/get_package_prefix.hpp:libament-index-cpp-dev")
set(_ratslam_rosbag_include_dirs "")
foreach(entry ${_ratslam_rosbag_headers})
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 header)
  list(GET entry 1 package)
  string(MAKE_C_IDENTIFIER "RATSLAM_ROSBAG_INCLUDE_${header}" var)
  # The ROS 2 headers sit one folder down (/usr/include/pluginlib/pluginlib/...).
  string(REGEX REPLACE "/.*" "" first_folder "${header}")
  find_path(${var} "${header}" PATH_SUFFIXES "${first_folder}")
  if(NOT ${var})
    message(FATAL_ERROR "ROS bag input: header <${header}> not found (Debian package ${package}; "
                        "tools/install_deps.sh installs it)")
  endif()
  list(APPEND _ratslam_rosbag_include_dirs "${${var}}")
endforeach()
list(REMOVE_DUPLICATES _ratslam_rosbag_include_dirs)
# The compiler's own folders (/usr/include) must not come back as -isystem: that breaks
# #include_next in the C++ library headers.
if(CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
  list(REMOVE_ITEM _ratslam_rosbag_include_dirs ${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES})
endif()

set(_ratslam_rosbag_libraries "")
foreach(entry rosbag_storage:librosbag-storage-dev roscpp_serialization:libroscpp-core-dev
              rostime:libroscpp-core-dev cpp_common:libroscpp-core-dev
              console_bridge:libconsole-bridge-dev)
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 library)
  list(GET entry 1 package)
  find_library(RATSLAM_ROSBAG_LIB_${library} ${library})
  if(NOT RATSLAM_ROSBAG_LIB_${library})
    message(FATAL_ERROR "ROS bag input: library ${library} not found (Debian package ${package}; "
                        "tools/install_deps.sh installs it)")
  endif()
  list(APPEND _ratslam_rosbag_libraries "${RATSLAM_ROSBAG_LIB_${library}}")
endforeach()

# For the sources that include ROS headers only (the ROS 2 folders would otherwise sit on every
# file's include path): ratslam_rosbag_compile(<source>...) and, for test programs, the target.
set(RATSLAM_ROSBAG_LIBRARIES ${_ratslam_rosbag_libraries})
function(ratslam_rosbag_compile)
  set(options "")
  foreach(dir ${_ratslam_rosbag_include_dirs})
    list(APPEND options "-isystem${dir}")
  endforeach()
  set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_OPTIONS ${options})
endfunction()
add_library(ratslam_rosbag_deps INTERFACE)
target_include_directories(ratslam_rosbag_deps SYSTEM INTERFACE ${_ratslam_rosbag_include_dirs})
target_link_libraries(ratslam_rosbag_deps INTERFACE ${_ratslam_rosbag_libraries})
