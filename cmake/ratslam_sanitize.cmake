# RATSLAM_SANITIZE=ON: the whole project built with AddressSanitizer and UndefinedBehaviorSanitizer
# (clang), and the libFuzzer targets in tests/fuzz/. The top-level test `sanitized_suite`
# (tests/sanitized/) makes such a build in <build>/sanitized and runs its suite; see
# docs/reliability.md.
#
# Any report is fatal: -fno-sanitize-recover=all makes UBSan abort, and the test environment
# (tests/sanitized/sanitizer_env.cmake) sets halt_on_error for ASan/UBSan and LeakSanitizer's
# suppressions for third-party libraries.
option(RATSLAM_SANITIZE
       "Build with AddressSanitizer + UndefinedBehaviorSanitizer and the libFuzzer targets (clang)"
       OFF)

if(RATSLAM_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RATSLAM_SANITIZE needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ (tools/install_deps.sh installs it)")
  endif()
  # -O1: the speed ASan is documented for at a fraction of -O2's compile time; line tables only,
  # enough for symbolised reports and much smaller objects than full debug info.
  # C++ only: the C compiler may be GCC (the ROS 2 tests' Cyclone DDS types are generated C),
  # which has no -gline-tables-only; those few C objects are third-party type code.
  add_compile_options(
      "$<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined;-fno-sanitize-recover=all>"
      "$<$<COMPILE_LANGUAGE:CXX>:-fno-omit-frame-pointer;-O1;-gline-tables-only>")
  add_link_options(-fsanitize=address,undefined)
endif()
