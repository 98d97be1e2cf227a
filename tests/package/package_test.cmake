# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCONSUMER_DIR=... -DGENERATOR=...
#       -DCXX_COMPILER=... -DBUILD_TYPE=... -P package_test.cmake
# Installs BUILD_DIR into WORK_DIR/prefix, checks the layout, builds and runs the consumer.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run("cmake --install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")

file(GLOB config "${prefix}/lib*/cmake/ratslam/ratslamConfig.cmake"
     "${prefix}/lib/*/cmake/ratslam/ratslamConfig.cmake")
if(NOT config)
  message(FATAL_ERROR "no ratslamConfig.cmake under ${prefix}")
endif()
get_filename_component(config_dir "${config}" DIRECTORY)
foreach(file "${prefix}/bin/ratslam" "${prefix}/include/ratslam/host/slam/system.hpp"
             "${prefix}/include/ratslam/host/config/ini_config.hpp"
             "${prefix}/include/ratslam/engine/backend.hpp"
             "${config_dir}/ratslamConfigVersion.cmake" "${config_dir}/ratslamTargets.cmake")
  if(NOT EXISTS "${file}")
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
foreach(program_only cli live_view)  # headers of the program only, whose code is not installed
  if(EXISTS "${prefix}/include/ratslam/host/${program_only}")
    message(FATAL_ERROR "the program's ${program_only}/ headers are installed")
  endif()
endforeach()
# The installed package must not point back into the source or build tree.
file(GLOB target_files "${config_dir}/ratslamTargets*.cmake")
foreach(file ${target_files})
  file(READ "${file}" text)
  foreach(tree "${SOURCE_DIR}" "${BUILD_DIR}")
    string(FIND "${text}" "${tree}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} refers to ${tree}")
    endif()
  endforeach()
endforeach()

run("installed ratslam --help" "${prefix}/bin/ratslam" --help)

set(consumer_build "${WORK_DIR}/consumer")
run("configuring the consumer" "${CMAKE_COMMAND}" -S "${CONSUMER_DIR}" -B "${consumer_build}"
    -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run("building the consumer" "${CMAKE_COMMAND}" --build "${consumer_build}")
run("running the consumer" "${consumer_build}/ratslam_consumer")
if(NOT last_output MATCHES "ratslam consumer ok")
  message(FATAL_ERROR "unexpected consumer output:\n${last_output}")
endif()
message(STATUS "${last_output}")
file(REMOVE_RECURSE "${WORK_DIR}")
