#include "io/odometry_track.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "io/frame_source.hpp"

namespace ratslam {

OdometryTrack::OdometryTrack(std::vector<OdometrySample> samples, std::string source_name)
    : samples_(std::move(samples)), source_name_(std::move(source_name)) {
  if (samples_.size() < 2)
    throw InputError(source_name_ + ": " + std::to_string(samples_.size()) +
                     " odometry messages; at least 2 are needed (the first only starts the clock)");
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    const OdometrySample& s = samples_[k];
    if (!std::isfinite(s.time) || !std::isfinite(s.vtrans) || !std::isfinite(s.vrot))
      throw InputError(source_name_ + ": odometry message " + std::to_string(k) +
                       " holds a value that is not finite");
    if (k > 0 && !(s.time > samples_[k - 1].time)) {
      std::ostringstream os;
      os.precision(17);
      os << source_name_ << ": odometry message " << k << " is stamped " << s.time
         << " s, not after message " << k - 1 << "'s " << samples_[k - 1].time
         << " s (stamps must strictly increase)";
      throw InputError(os.str());
    }
  }
}

std::size_t OdometryTrack::segment_at(double t) const {
  // First k with t_k >= t: then t_{k-1} < t <= t_k.
  const auto it = std::lower_bound(samples_.begin(), samples_.end(), t,
                                   [](const OdometrySample& s, double v) { return s.time < v; });
  const std::size_t k = static_cast<std::size_t>(it - samples_.begin());
  return std::max<std::size_t>(k, 1);
}

Motion OdometryTrack::motion_between(double t0, double t1) const {
  if (!(start_time() <= t0 && t0 < t1 && t1 <= end_time())) {
    std::ostringstream os;
    os.precision(17);
    os << source_name_ << ": no odometry interval (" << t0 << ", " << t1 << "] within ["
       << start_time() << ", " << end_time() << "]";
    throw std::invalid_argument(os.str());
  }
  Motion m;
  m.dt = t1 - t0;
  // Weights overlap/dt: a message covering the whole interval has weight exactly 1, so its
  // speeds pass through bit for bit.
  // From the first message stamped after t0 to the one whose interval holds t1.
  const auto first = std::upper_bound(samples_.begin(), samples_.end(), t0,
                                      [](double v, const OdometrySample& s) { return v < s.time; });
  for (std::size_t k = static_cast<std::size_t>(first - samples_.begin());
       k < samples_.size() && samples_[k - 1].time < t1; ++k) {
    const double overlap = std::min(samples_[k].time, t1) - std::max(samples_[k - 1].time, t0);
    if (overlap <= 0) continue;
    const double weight = overlap / m.dt;
    m.vtrans += samples_[k].vtrans * weight;
    m.vrot += samples_[k].vrot * weight;
  }
  return m;
}

Motion OdometryTrack::first_motion(double t) const {
  if (!covers(t)) {
    std::ostringstream os;
    os.precision(17);
    os << source_name_ << ": time " << t << " s is outside the odometry's [" << start_time() << ", "
       << end_time() << "]";
    throw std::invalid_argument(os.str());
  }
  const OdometrySample& s = samples_[segment_at(t)];
  Motion m;
  m.vtrans = s.vtrans;
  m.vrot = s.vrot;
  m.dt = 0.0;
  return m;
}

}  // namespace ratslam
