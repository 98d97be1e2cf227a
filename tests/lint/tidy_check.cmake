# `tidy_check`: clang-tidy with the repository's .clang-tidy (bugprone-* and performance-*, less
# the checks it disables with their reasons) over the translation units of compile_commands.json
# under the directories in TIDY_DIRS, one at a time; any warning fails the test (.clang-tidy
# makes every warning an error). Run as cmake -DRUN_CLANG_TIDY=... -DCLANG_TIDY=...
# -DBUILD_DIR=... -DSOURCE_DIR=... -DTIDY_DIRS=a|b -P tidy_check.cmake.
string(REPLACE "|" ";" dirs "${TIDY_DIRS}")
set(patterns)
foreach(dir ${dirs})
  list(APPEND patterns "${SOURCE_DIR}/${dir}/")
endforeach()
string(REPLACE ";" "|" regex "${patterns}")
execute_process(COMMAND "${RUN_CLANG_TIDY}" -clang-tidy-binary "${CLANG_TIDY}" -p "${BUILD_DIR}"
                        -j 1 -quiet "(${regex})"
                WORKING_DIRECTORY "${SOURCE_DIR}" RESULT_VARIABLE status
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message("${out}")
  message(FATAL_ERROR "tidy_check: clang-tidy found the warnings above (in ${TIDY_DIRS})")
endif()
message(STATUS "tidy_check: clean (${TIDY_DIRS})")
