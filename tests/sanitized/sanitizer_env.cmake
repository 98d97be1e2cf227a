# The sanitizer runtime options for every process of the sanitized build (its build-time test
# discovery, the tests, the fuzzers). Include()d by run_sanitized_suite.cmake; use the same
# values to run a sanitized binary by hand (docs/reliability.md).
#
# halt_on_error: the first report ends the process with a failure (with
# -fno-sanitize-recover=all in the build, UBSan cannot continue either). detect_leaks: leaks
# fail too; lsan_suppressions.txt names the only ones ignored, all inside third-party libraries.
set(_suppressions "${CMAKE_CURRENT_LIST_DIR}/lsan_suppressions.txt")
# new_delete_type_mismatch=0: Debian's Fast DDS 2.9.1 deletes its StatisticsReaderImpl through
# RTPSReader's destructor with the base's size (inside libfastrtps, whenever a DataReader is
# deleted: every `--ros2` run and test); the check stays on for everything else ASan checks.
set(ENV{ASAN_OPTIONS}
    "halt_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:detect_stack_use_after_return=1:new_delete_type_mismatch=0")
set(ENV{UBSAN_OPTIONS} "halt_on_error=1:print_stacktrace=1")
set(ENV{LSAN_OPTIONS} "suppressions=${_suppressions}:print_suppressions=0")

# OpenCV's gPhoto2 capture backend (USB still cameras) probes for cameras whenever a file that is
# not a readable video is opened with CAP_ANY (frame_source_test opens junk.avi), and libgphoto2's
# camera autodetection leaks libusb's device list (libusb_get_device_list in
# gp_port_usb_find_device, never freed). The stack passes through libgphoto2's dlopen()ed and
# later unloaded port driver, so a LeakSanitizer suppression cannot name it reliably; instead the
# backend, which never reads files, is switched off (OpenCV's documented
# OPENCV_VIDEOIO_PRIORITY_<backend>=0). docs/reliability.md, "Third-party leaks".
set(ENV{OPENCV_VIDEOIO_PRIORITY_GPHOTO2} 0)
