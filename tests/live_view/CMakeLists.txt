# live_view_window_xvfb: the live view's window on a virtual X display (Xvfb, started by
# xvfb-run), its pixels read back from the X server. Not a *_test.cpp: the suite's other programs
# run without a display, this one only under xvfb-run. When xvfb-run is missing it is registered
# as a test that fails saying so, not left out (tools/install_deps.sh installs xvfb and xauth).
# The sanitized build leaves it out: a Qt window leaks inside libdbus-1 (docs/reliability.md).
if(RATSLAM_SANITIZE)
  return()
endif()
find_program(RATSLAM_XVFB_RUN xvfb-run DOC "xvfb-run (Debian: xvfb) for live_view_window_xvfb")
add_executable(live_view_window_xvfb live_view_window_xvfb.cpp)
target_link_libraries(live_view_window_xvfb PRIVATE ratslam_host ratslam_live_view X11::X11 GTest::gtest
                                                    GTest::gtest_main)
target_include_directories(live_view_window_xvfb PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# It also runs the program with --view (tests/support/cli_runner.hpp).
target_compile_definitions(live_view_window_xvfb PRIVATE RATSLAM_CLI_PATH="$<TARGET_FILE:ratslam>")
add_dependencies(live_view_window_xvfb ratslam)
if(RATSLAM_XVFB_RUN)
  # -a: the first free display number, so parallel tests do not collide; 24-bit colour.
  add_test(NAME live_view_window_xvfb
           COMMAND ${RATSLAM_XVFB_RUN} -a -s "-screen 0 1280x1024x24"
                   $<TARGET_FILE:live_view_window_xvfb>)
else()
  message(WARNING "xvfb-run not found (Debian: xvfb, xauth): the test live_view_window_xvfb "
                  "will fail until it is installed and CMake is run again")
  add_test(NAME live_view_window_xvfb
           COMMAND sh -c "echo 'needs xvfb-run (Debian: xvfb, xauth), not found by CMake'; exit 1")
endif()
set_tests_properties(live_view_window_xvfb PROPERTIES TIMEOUT 120 LABELS display)
