#include "eval/threshold_sweep.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ratslam::eval {
namespace {

double number(const std::string& spec, const std::string& text) {
  std::size_t b = text.find_first_not_of(' '), e = text.find_last_not_of(' ');
  const std::string t = b == std::string::npos ? "" : text.substr(b, e - b + 1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || ptr != t.data() + t.size() || !std::isfinite(v) || v < 0)
    throw std::invalid_argument("thresholds '" + spec + "': '" + text +
                                "' is not a non-negative number");
  return v;
}

}  // namespace

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v;
  if (n < 1) return v;
  if (n == 1) return {a};
  for (int i = 0; i < n; ++i) v.push_back(a + (b - a) * i / (n - 1));
  return v;
}

std::vector<double> parse_thresholds(const std::string& spec) {
  std::vector<std::string> parts;
  const char sep = spec.find(':') != std::string::npos ? ':' : ',';
  std::string part;
  std::istringstream in(spec);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!spec.empty() && spec.back() == sep) parts.emplace_back();
  if (sep == ':') {
    if (parts.size() != 3) throw std::invalid_argument("thresholds '" + spec + "': expected a:b:n");
    const double a = number(spec, parts[0]), b = number(spec, parts[1]);
    const double n = number(spec, parts[2]);
    if (n < 1 || n > 10000 || n != std::floor(n))
      throw std::invalid_argument("thresholds '" + spec + "': n must be an integer in [1, 10000]");
    if (a > b) throw std::invalid_argument("thresholds '" + spec + "': a must not exceed b");
    return linspace(a, b, static_cast<int>(n));
  }
  std::vector<double> values;
  for (const std::string& p : parts) values.push_back(number(spec, p));
  if (values.empty()) throw std::invalid_argument("thresholds '" + spec + "': no values");
  return values;
}

}  // namespace ratslam::eval
