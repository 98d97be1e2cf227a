// Whitespace trimming shared by the host text readers (INI, odometry CSV, image lists), so that
// they all agree on what counts as blank: " \t\r\n\f\v", which also drops the CR of CRLF files.
#pragma once

#include <string>

namespace ratslam {

//! s without leading and trailing " \t\r\n\f\v" (empty if s is all whitespace).
inline std::string trim_whitespace(const std::string& s) {
  const char* ws = " \t\r\n\f\v";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

}  // namespace ratslam
