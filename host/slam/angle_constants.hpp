#pragma once
// π and 2π in double, one definition for the whole host (headings, wrap-around, filters).
namespace ratslam {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

}  // namespace ratslam
