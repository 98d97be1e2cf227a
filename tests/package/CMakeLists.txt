# The CMake package: install this build into a scratch prefix, then configure, build and run
# tests/package/consumer (find_package(ratslam), ratslam::ratslam) against it. Needs the whole
# project built first (it installs the program and the libraries), as ctest after a build has.
add_test(NAME package_consumer
         COMMAND "${CMAKE_COMMAND}"
                 "-DBUILD_DIR=${PROJECT_BINARY_DIR}"
                 "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
                 "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test"
                 "-DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer"
                 "-DGENERATOR=${CMAKE_GENERATOR}"
                 "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
                 "-DBUILD_TYPE=${CMAKE_BUILD_TYPE}"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake")
set_tests_properties(package_consumer PROPERTIES TIMEOUT 900 LABELS package)
