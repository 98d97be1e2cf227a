# `format_check`: clang-format --dry-run -Werror over the C++ sources of host/, engine/, tests/
# and bench/, with the repository's .clang-format. Any file clang-format would change fails the
# test, named with the lines. Fix: clang-format -i on the files you changed (docs/reliability.md).
# Run as cmake -DCLANG_FORMAT=... -DSOURCE_DIR=... -P format_check.cmake.
set(sources)
foreach(top host engine tests bench)
  file(GLOB_RECURSE found "${SOURCE_DIR}/${top}/*.cpp" "${SOURCE_DIR}/${top}/*.hpp")
  list(APPEND sources ${found})
endforeach()
list(LENGTH sources count)
execute_process(COMMAND "${CLANG_FORMAT}" --dry-run -Werror ${sources}
                WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE status
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message("${out}${err}")
  message(FATAL_ERROR "format_check: clang-format would change the files above (of ${count}); "
                      "run clang-format -i on them")
endif()
message(STATUS "format_check: ${count} files formatted")
