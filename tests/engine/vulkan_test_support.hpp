// Shared by vulkan_context_test.cpp and vulkan_chunking_test.cpp: creating the Vulkan backend
// (skip without a device, fail in CI), scoped environment overrides of its limits, and
// comparisons against the reference backend.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "ratslam/engine/vulkan_diagnostics.hpp"
#include "support/backend_fixture.hpp"

namespace ratslam::test {

//! Sets an environment variable for its lifetime (the Vulkan limit overrides are read when a
//! backend is created), restoring the previous value.
class ScopedEnv {
 public:
  ScopedEnv(std::string name, const std::string& value) : name_(std::move(name)) {
    if (const char* old = std::getenv(name_.c_str())) old_ = old;
    setenv(name_.c_str(), value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_.c_str(), old_->c_str(), 1);
    else
      unsetenv(name_.c_str());
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> old_;
};

//! The Vulkan backend with the validation layer on, or nullptr (with a skip message recorded,
//! or a failure when CI=true) if no device is usable. Use through RATSLAM_VULKAN_OR_SKIP.
inline std::unique_ptr<engine::ComputeBackend> vulkan_or_null(engine::BackendOptions options,
                                                              std::string* why) {
  options.vulkan_validation = true;
  try {
    return engine::create_backend(engine::BackendKind::kVulkan, options);
  } catch (const engine::BackendUnavailable& e) {
    *why = e.what();
    return nullptr;
  }
}

#define RATSLAM_VULKAN_OR_SKIP(var, options)                                  \
  std::string var##_why;                                                      \
  auto var = ::ratslam::test::vulkan_or_null((options), &var##_why);          \
  if (!var) {                                                                 \
    if (::ratslam::test::running_in_ci()) FAIL() << "CI=true: " << var##_why; \
    GTEST_SKIP() << "no Vulkan device: " << var##_why;                        \
  }

//! Validation must be active and have reported nothing.
inline void expect_validation_clean(const engine::ComputeBackend& backend) {
  const auto diagnostics = engine::vulkan_diagnostics(backend);
  ASSERT_TRUE(diagnostics.has_value());
  EXPECT_TRUE(diagnostics->validation_enabled);
  EXPECT_EQ(diagnostics->validation_errors, 0u);
}

inline bool same_match(const engine::SadMatch& a, const engine::SadMatch& b) {
  return a.template_index == b.template_index && a.offset == b.offset && a.sad == b.sad &&
         a.templates_read == b.templates_read;
}

//! The same query on two stores: best match, per-template results.
inline void expect_same_sad(engine::SadTemplateStore& want, engine::SadTemplateStore& got,
                            const std::vector<std::uint8_t>& query,
                            const engine::SadQuery& options = {}) {
  engine::SadPerTemplate want_all, got_all;
  const engine::SadMatch w = want.match(query.data(), options, &want_all);
  const engine::SadMatch g = got.match(query.data(), options, &got_all);
  EXPECT_PRED2(same_match, w, g);
  EXPECT_PRED2(same_match, w, got.match(query.data(), options));  // without per-template
  EXPECT_EQ(want_all.sad, got_all.sad);
  EXPECT_EQ(want_all.offset, got_all.offset);
}

}  // namespace ratslam::test
