// Trimming, field splitting and number parsing shared by the host's text readers (INI, odometry
// CSV, TUC files, image lists, ground truth, perturbation specs), so that they all agree on what
// counts as blank: " \t\r\n\f\v", which also drops the CR of CRLF files.
#pragma once

#include <charconv>
#include <string>
#include <system_error>
#include <vector>

namespace ratslam {

//! s without leading and trailing " \t\r\n\f\v" (empty if s is all whitespace).
inline std::string trim_whitespace(const std::string& s) {
  const char* ws = " \t\r\n\f\v";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

//! The fields of `line` split at every `separator`, each trimmed; "a,,b," gives {a, "", b, ""}.
//! No quoting: the formats read with it have none.
inline std::vector<std::string> split_trimmed(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const auto end = line.find(separator, start);
    fields.push_back(trim_whitespace(line.substr(start, end - start)));
    if (end == std::string::npos) return fields;
    start = end + 1;
  }
}

//! Parses the whole of `text` as a double ("1.5x" and "" fail; a leading '+' is allowed, "+-1"
//! is not). True and `out` set on success.
inline bool parse_whole_double(const std::string& text, double& out) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && *first == '-') return false;
  }
  if (first == last) return false;
  const auto result = std::from_chars(first, last, out);
  return result.ec == std::errc() && result.ptr == last;
}

}  // namespace ratslam
