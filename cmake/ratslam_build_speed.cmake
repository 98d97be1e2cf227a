# Build time on small machines (CI has two cores): a fresh build compiles the host twice (the main
# build and the sanitized one, tests/sanitized/) and links ~60 test programs in each.
#
# RATSLAM_UNITY_BUILD: CMake unity build, host and engine .cpp files compiled in batches of 8, so
# OpenCV's, Eigen's and the standard headers are parsed once per batch instead of once per file;
# measured: the sanitized host + engine + CLI build took 212 s of CPU instead of 407 s. A file's
# internal (anonymous-namespace) names must then be unique within its batch; shared constants live
# in one header (e.g. slam/angle_constants.hpp). Turn it off to rebuild single files while editing.
option(RATSLAM_UNITY_BUILD "Compile the host and engine sources in unity batches (faster fresh builds)"
       ON)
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
