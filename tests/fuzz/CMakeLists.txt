# libFuzzer targets, built only in the sanitized build (RATSLAM_SANITIZE=ON, clang): one executable
# per tests/fuzz/X_fuzzer.cpp (each defines LLVMFuzzerTestOneInput), linked with the host library
# like the tests. Each also runs as a CTest test for a bounded time, starting from the seed corpus
# tests/fuzz/corpus/X/ (if there is one); inputs it discovers go to <build>/tests/fuzz/X_corpus/,
# crashes to <build>/tests/fuzz/X-crash-*. docs/reliability.md says how to run them longer.
# 10 s each: the seed corpus replays first, then some mutation; CI's 25 minutes on two cores are
# the limit (nine fuzzers). Longer runs: -DRATSLAM_FUZZ_SECONDS=600 or docs/reliability.md.
set(RATSLAM_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzzer runs as a CTest test")

# Coverage feedback for libFuzzer inside the host's layer libraries (the code under test), not
# only in the small fuzzer sources.
get_property(RATSLAM_FUZZ_COVERED_LIBRARIES GLOBAL PROPERTY RATSLAM_LAYER_LIBRARIES)
foreach(library ${RATSLAM_FUZZ_COVERED_LIBRARIES})
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

file(GLOB RATSLAM_FUZZER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cpp)
foreach(fuzzer_source ${RATSLAM_FUZZER_SOURCES})
  get_filename_component(fuzzer ${fuzzer_source} NAME_WE)
  string(REGEX REPLACE "_fuzzer$" "" stem ${fuzzer})
  add_executable(${fuzzer} ${fuzzer_source})
  target_link_libraries(${fuzzer} PRIVATE ratslam_host)
  target_include_directories(${fuzzer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(stem STREQUAL "cdr_messages")  # serialises again with tests/support/cdr_writer.hpp
    target_include_directories(${fuzzer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
    target_link_libraries(${fuzzer} PRIVATE fastcdr ratslam_ros2)  # and the live path
  endif()
  target_compile_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)

  # The first folder is where libFuzzer writes new inputs; the seed corpus is only read.
  set(work_corpus ${CMAKE_CURRENT_BINARY_DIR}/${stem}_corpus)
  file(MAKE_DIRECTORY ${work_corpus})
  set(corpora ${work_corpus})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${stem})
    list(APPEND corpora ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${stem})
  endif()
  # -close_fd_mask=2: the code under test's own stderr (OpenCV prints a line for every image it
  # cannot decode) is closed; libFuzzer's and the sanitizers' reports still come through.
  add_test(NAME ${fuzzer}
           COMMAND ${fuzzer} -max_total_time=${RATSLAM_FUZZ_SECONDS} -rss_limit_mb=2048
                   -timeout=10 -print_final_stats=1 -close_fd_mask=2
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${stem}- ${corpora})
  set_tests_properties(${fuzzer} PROPERTIES LABELS fuzz
                                            TIMEOUT 300)
endforeach()
