// Reading odometry from a CSV file (`time,vtrans,vrot`: seconds, m/s, rad/s), one row per frame.
#pragma once

#include <string>
#include <vector>

#include "slam/motion.hpp"

namespace ratslam {

struct OdometrySample {
  double time = 0.0;  //!< s
  double vtrans = 0.0;
  double vrot = 0.0;
};

//! Parses CSV text; a header row `time,vtrans,vrot` is optional. Throws InputError (see
//! frame_source.hpp) naming the source and line for a wrong column count, a non-number, NaN or
//! infinity, or a time that does not increase.
std::vector<OdometrySample> parse_odometry_csv(const std::string& text,
                                               const std::string& source_name);
std::vector<OdometrySample> load_odometry_csv(const std::string& path);

}  // namespace ratslam
