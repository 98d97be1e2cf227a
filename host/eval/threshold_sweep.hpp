// The thresholds of a sweep: `a:b:n` (n evenly spaced values from a to b, both included) or an
// explicit comma-separated list.
#pragma once

#include <string>
#include <vector>

namespace ratslam::eval {

//! Parses "a:b:n" (n >= 1; n = 1 gives a) or "t1,t2,...". Throws std::invalid_argument naming
//! the spec for a malformed one, n < 1 or > 10000, a > b, or a negative or non-finite value.
std::vector<double> parse_thresholds(const std::string& spec);

//! n evenly spaced values from a to b inclusive (n = 1: {a}).
std::vector<double> linspace(double a, double b, int n);

}  // namespace ratslam::eval
