# sanitized_suite: configures this project again in <build>/sanitized with clang,
# -DRATSLAM_SANITIZE=ON (AddressSanitizer + UndefinedBehaviorSanitizer, libFuzzer targets), builds
# it and runs its whole CTest suite (the unit, end-to-end and CLI tests, then each fuzzer for a
# bounded time). Any sanitizer report fails it. See docs/reliability.md.
find_program(RATSLAM_CLANGXX NAMES clang++ clang++-14
             DOC "clang++ for the sanitized sub-build (tools/install_deps.sh installs it)")

add_test(NAME sanitized_suite
         COMMAND "${CMAKE_COMMAND}"
                 "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
                 "-DBUILD_DIR=${PROJECT_BINARY_DIR}/sanitized"
                 "-DGENERATOR=${CMAKE_GENERATOR}"
                 "-DCLANGXX=${RATSLAM_CLANGXX}"
                 "-DSHARED_DATA_DIR=${RATSLAM_SHARED_DATA_DIR}"
                 "-DENV_SCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/sanitizer_env.cmake"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/run_sanitized_suite.cmake")
# The longest test by far: a high COST starts it first under `ctest -j`, so the rest of the suite
# runs beside it instead of after it.
set_tests_properties(sanitized_suite PROPERTIES COST 100000 TIMEOUT 1500 LABELS sanitized)
