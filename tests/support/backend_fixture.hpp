// BackendTest: the fixture of the backend-agnostic engine suites (tests/engine/). Each suite is
// instantiated over {reference, cpu, vulkan} and compares the backend under test with the
// reference backend on the same input. With no usable Vulkan device the vulkan cases skip with
// the reason, except in CI (CI=true), where lavapipe must be present and they fail instead.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "ratslam/engine/backend.hpp"
#include "support/running_in_ci.hpp"

namespace ratslam::test {

inline std::string backend_label(engine::BackendKind kind) {
  switch (kind) {
    case engine::BackendKind::kReference:
      return "reference";
    case engine::BackendKind::kCpu:
      return "cpu";
    case engine::BackendKind::kVulkan:
      return "vulkan";
    case engine::BackendKind::kAuto:
      return "auto";
  }
  return "unknown";
}

//! Test-name suffix for INSTANTIATE_TEST_SUITE_P: Backends/SadMatchTest.Name/cpu.
struct BackendName {
  std::string operator()(const testing::TestParamInfo<engine::BackendKind>& info) const {
    return backend_label(info.param);
  }
};

class BackendTest : public testing::TestWithParam<engine::BackendKind> {
 protected:
  void SetUp() override {
    reference_ = engine::create_backend(engine::BackendKind::kReference);
    engine::BackendOptions options;
    options.vulkan_validation = true;
    try {
      backend_ = engine::create_backend(GetParam(), options);
    } catch (const engine::BackendUnavailable& e) {
      if (running_in_ci()) FAIL() << "CI=true but the backend is unavailable: " << e.what();
      GTEST_SKIP() << backend_label(GetParam()) << " backend unavailable: " << e.what();
    }
  }

  bool is_vulkan() const { return GetParam() == engine::BackendKind::kVulkan; }

  std::unique_ptr<engine::ComputeBackend> reference_;
  std::unique_ptr<engine::ComputeBackend> backend_;  //!< the backend under test
};

}  // namespace ratslam::test

//! Instantiates a BackendTest-derived suite once per backend.
#define RATSLAM_INSTANTIATE_BACKEND_SUITE(suite)                                                  \
  INSTANTIATE_TEST_SUITE_P(                                                                       \
      Backends, suite,                                                                            \
      testing::Values(ratslam::engine::BackendKind::kReference,                                   \
                      ratslam::engine::BackendKind::kCpu, ratslam::engine::BackendKind::kVulkan), \
      ratslam::test::BackendName())
