// running_in_ci(): CI sets CI=true; there, what a test needs (lavapipe, the shared datasets) must
// be present, and its absence fails the test instead of skipping it.
#pragma once

#include <cstdlib>
#include <string>

namespace ratslam::test {

inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

}  // namespace ratslam::test
