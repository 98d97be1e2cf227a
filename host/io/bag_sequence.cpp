#include "io/bag_sequence.hpp"

#include <string>

namespace ratslam {

std::string BagSequence::report() const {
  return "bag: frames from " + image_topic() + " (" + std::to_string(odometry_messages()) +
         " odometry messages); " + std::to_string(skipped_frames()) +
         " frames outside the odometry's time span skipped";
}

}  // namespace ratslam
