// BagFramePairing: the per-image bookkeeping both bag readers share. Image stamps must strictly
// increase; images stamped outside the odometry's span are skipped (counted); every image kept
// gets the Motion since the previous kept one (io/odometry_track.hpp), or, without odometry,
// zero speeds and dt from the stamps.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "io/odometry_track.hpp"
#include "slam/motion.hpp"

namespace ratslam {

class BagFramePairing {
 public:
  //! `odometry`: the bag's odometry; nullopt when it is ignored (visual odometry).
  explicit BagFramePairing(std::optional<OdometryTrack> odometry);

  //! Records the next image, stamped `stamp` (s), whether it is kept or not, and says whether
  //! to keep it (inside the odometry's span; always without odometry). Throws InputError
  //! starting with `what` unless the stamp is after the previous image's.
  bool admit(double stamp, const std::string& what);
  //! Keeps the image admit() just accepted: sets motion() and stamp().
  void keep(double stamp);

  const Motion& motion() const { return motion_; }
  double stamp() const { return stamp_; }
  std::size_t kept() const { return kept_; }
  std::size_t skipped() const { return skipped_; }
  std::size_t odometry_messages() const { return odometry_ ? odometry_->samples().size() : 0; }

 private:
  std::optional<OdometryTrack> odometry_;
  std::optional<double> previous_image_;  // last image admitted, kept or not
  std::optional<double> previous_kept_;
  std::size_t kept_ = 0;
  std::size_t skipped_ = 0;
  Motion motion_;
  double stamp_ = 0.0;
};

}  // namespace ratslam
