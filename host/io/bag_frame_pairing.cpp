#include "io/bag_frame_pairing.hpp"

#include <sstream>

#include "io/frame_source.hpp"

namespace ratslam {
namespace {

std::string stamp_text(double seconds) {
  std::ostringstream os;
  os.precision(17);
  os << seconds;
  return os.str();
}

}  // namespace

BagFramePairing::BagFramePairing(std::optional<OdometryTrack> odometry)
    : odometry_(std::move(odometry)) {}

bool BagFramePairing::admit(double stamp, const std::string& what) {
  if (previous_image_ && !(stamp > *previous_image_))
    throw InputError(what + ": stamped " + stamp_text(stamp) +
                     " s, not after the previous image's " + stamp_text(*previous_image_) +
                     " s (image stamps must strictly increase)");
  previous_image_ = stamp;
  if (odometry_ && !odometry_->covers(stamp)) {
    ++skipped_;
    return false;
  }
  return true;
}

void BagFramePairing::keep(double stamp) {
  if (odometry_) {
    motion_ = previous_kept_ ? odometry_->motion_between(*previous_kept_, stamp)
                             : odometry_->first_motion(stamp);
  } else {
    motion_ = Motion{};
    motion_.dt = previous_kept_ ? stamp - *previous_kept_ : 0.0;
  }
  previous_kept_ = stamp;
  stamp_ = stamp;
  ++kept_;
}

}  // namespace ratslam
