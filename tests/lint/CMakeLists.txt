# Source checks as CTest tests, so `.ci/run` (the README's test command) runs them:
#   format_check  clang-format --dry-run -Werror over host/, engine/, tests/, bench/ (~1 s)
#   source_lint   tools/source_lint.py: long lines, empty or reopened namespaces, vector extensions
#   tidy_check    clang-tidy, .clang-tidy's checks, over RATSLAM_TIDY_DIRS (docs/reliability.md
#                 gives its CPU time and why it covers what it covers)
# A check whose tool is missing fails in CI (CI=true) and is skipped elsewhere, saying why.
find_program(RATSLAM_CLANG_FORMAT NAMES clang-format clang-format-14)
find_program(RATSLAM_CLANG_TIDY NAMES clang-tidy clang-tidy-14)
find_program(RATSLAM_RUN_CLANG_TIDY NAMES run-clang-tidy run-clang-tidy-14)
find_package(Python3 COMPONENTS Interpreter)
set(RATSLAM_TIDY_DIRS "engine|host/sequence_matching"
    CACHE STRING "Directories (|-separated) whose translation units tidy_check runs clang-tidy on")

# A test that reports the missing tool: fails under CI=true (where tools/install_deps.sh
# installs it), else exits 77, which CTest counts as skipped.
function(ratslam_missing_tool_test name tool)
  set(why "${tool} not found when CMake configured (tools/install_deps.sh installs it)")
  add_test(NAME ${name}
           COMMAND sh -c "if [ \"$CI\" = true ]; then echo 'CI=true: ${why}'; exit 1; fi; \
echo 'skipped: ${why}'; exit 77")
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS lint)
endfunction()

if(RATSLAM_CLANG_FORMAT)
  add_test(NAME format_check
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${RATSLAM_CLANG_FORMAT}
                   -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/format_check.cmake)
  set_tests_properties(format_check PROPERTIES LABELS lint)
else()
  ratslam_missing_tool_test(format_check clang-format)
endif()

if(Python3_Interpreter_FOUND)
  add_test(NAME source_lint
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/source_lint.py ${CMAKE_SOURCE_DIR})
  set_tests_properties(source_lint PROPERTIES LABELS lint)
else()
  ratslam_missing_tool_test(source_lint python3)
endif()

if(RATSLAM_CLANG_TIDY AND RATSLAM_RUN_CLANG_TIDY)
  add_test(NAME tidy_check
           COMMAND ${CMAKE_COMMAND} -DRUN_CLANG_TIDY=${RATSLAM_RUN_CLANG_TIDY}
                   -DCLANG_TIDY=${RATSLAM_CLANG_TIDY} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                   -DSOURCE_DIR=${CMAKE_SOURCE_DIR} "-DTIDY_DIRS=${RATSLAM_TIDY_DIRS}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tidy_check.cmake)
  # One clang-tidy at a time, in one of ctest's two slots: started early (COST) so that it runs
  # beside the long sanitized suite rather than after everything else.
  set_tests_properties(tidy_check PROPERTIES LABELS lint COST 50000 TIMEOUT 3000)
else()
  ratslam_missing_tool_test(tidy_check clang-tidy)
endif()
