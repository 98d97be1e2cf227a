// RATSLAM_SHARED_DATA_OR_SKIP(needed_path): a test on the shared datasets (RATSLAM_SHARED_DATA_DIR,
// ../shared/data) that finds `needed_path` missing skips, saying which dataset it skipped for
// (ctest counts it under "Skipped"); with CI=true it fails instead, so CI cannot pass without the
// data. Use at the top of a test body or a fixture's SetUp (it returns from the function).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>

#include "support/running_in_ci.hpp"

#define RATSLAM_SHARED_DATA_OR_SKIP(needed_path)                                                 \
  do {                                                                                           \
    const std::filesystem::path ratslam_needed_ = (needed_path);                                 \
    if (!std::filesystem::exists(ratslam_needed_)) {                                             \
      if (::ratslam::test::running_in_ci())                                                      \
        FAIL() << "CI=true: shared dataset " << ratslam_needed_ << " is missing";                \
      GTEST_SKIP() << "skipped: shared dataset " << ratslam_needed_                              \
                   << " is missing (RATSLAM_SHARED_DATA_DIR=" << RATSLAM_SHARED_DATA_DIR << ")"; \
    }                                                                                            \
  } while (0)
