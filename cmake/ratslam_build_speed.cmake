# Build time on small machines (CI has two cores): a fresh build compiles the host twice (the main
# build and the sanitized one, tests/sanitized/) and links ~60 test programs in each.
#
# RATSLAM_UNITY_BUILD: CMake unity build, .cpp files compiled in batches of 8, so OpenCV's, Eigen's
# and the standard headers are parsed once per batch instead of once per file; measured: the
# sanitized host + engine + CLI build took 212 s of CPU instead of 407 s. Off by default and on in
# the sanitized sub-build (tests/sanitized/run_sanitized_suite.cmake) only, because a batch links
# as one object: a program that uses one file of it pulls in the others' libraries too (the long
# run benchmark then loaded OpenCV's video and DNN and the ROS libraries it never calls, and its
# resident set started at 72 MiB instead of 8.6 MiB).
# Internal (anonymous-namespace) names must be unique within a batch: shared constants live in one
# header (e.g. slam/angle_constants.hpp); a clash shows as a redefinition error in that build.
option(RATSLAM_UNITY_BUILD "Compile the sources in unity batches (faster fresh builds)" OFF)
if(RATSLAM_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()

# RATSLAM_USE_LLD: link with LLVM's lld where the compiler accepts -fuse-ld=lld (Debian: lld):
# measured 1.0 s of CPU per test program against 2.7 s with GNU ld (debug info makes ld slow).
option(RATSLAM_USE_LLD "Link with lld when available (faster links)" ON)
if(RATSLAM_USE_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=lld" RATSLAM_LINKER_ACCEPTS_LLD)
  if(RATSLAM_LINKER_ACCEPTS_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()
