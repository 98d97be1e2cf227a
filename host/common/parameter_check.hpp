// Validation helpers shared by every parameter struct's validate(): each failure names the INI
// key, the value and the allowed range, so a user can fix the config file directly.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace ratslam {

//! Thrown by validate() of a parameter struct; what() names the key, the value and the range.
class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

//! Throws ParameterError unless lo <= value <= hi.
template <typename T>
void check_range(const char* key, T value, T lo, T hi) {
  if (!(value >= lo && value <= hi)) {  // written so NaN fails too
    std::ostringstream os;
    os << "parameter '" << key << "' = " << value << " is out of range [" << lo << ", " << hi
       << "]";
    throw ParameterError(os.str());
  }
}

//! Throws ParameterError unless condition holds; `rule` says what is required of the key.
inline void check_rule(bool condition, const char* key, const std::string& rule) {
  if (!condition) throw ParameterError("parameter '" + std::string(key) + "': " + rule);
}

}  // namespace ratslam
