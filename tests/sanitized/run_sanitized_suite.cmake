# cmake -P driver of the sanitized_suite test (see CMakeLists.txt here): configure, build, test.
# Reruns are incremental: the sub-build stays in BUILD_DIR.
foreach(var SOURCE_DIR BUILD_DIR GENERATOR SHARED_DATA_DIR ENV_SCRIPT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_sanitized_suite.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT CLANGXX)
  message(FATAL_ERROR "sanitized_suite: clang++ not found; run tools/install_deps.sh "
                      "(packages clang, libclang-rt-14-dev)")
endif()
include("${ENV_SCRIPT}")

function(run_step what)
  message(STATUS "sanitized_suite: ${what}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "sanitized_suite: ${what} failed (${rc})")
  endif()
endfunction()

# Build type "Sanitize" has no flags of its own: cmake/ratslam_sanitize.cmake sets -O1 and line
# tables; assertions stay on (no NDEBUG).
run_step("configure ${BUILD_DIR}"
         "${CMAKE_COMMAND}" -S "${SOURCE_DIR}" -B "${BUILD_DIR}" -G "${GENERATOR}"
         "-DCMAKE_CXX_COMPILER=${CLANGXX}" -DCMAKE_BUILD_TYPE=Sanitize -DRATSLAM_SANITIZE=ON
         -DRATSLAM_BUILD_BENCHMARKS=OFF -DRATSLAM_BUILD_PYTHON=OFF
         -DRATSLAM_UNITY_BUILD=ON  # half the compile time (cmake/ratslam_build_speed.cmake)
         "-DRATSLAM_SHARED_DATA_DIR=${SHARED_DATA_DIR}")
run_step("build" "${CMAKE_COMMAND}" --build "${BUILD_DIR}")
# Excluded: the package test (label `package`): it installs the build and compiles a consumer,
# which exercises CMake packaging, not our code's memory safety; it runs in the main suite.
run_step("ctest" "${CMAKE_CTEST_COMMAND}" --test-dir "${BUILD_DIR}" --output-on-failure -j2
         -LE package)
