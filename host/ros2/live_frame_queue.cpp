#include "ros2/live_frame_queue.hpp"

#include <cmath>
#include <vector>

#include "io/odometry_track.hpp"

namespace ratslam::ros2 {
namespace {

std::string stamp_text(const RosTime& t) {
  char text[40];
  std::snprintf(text, sizeof text, "%d.%09u s", t.sec, t.nanosec);
  return text;
}

}  // namespace

LiveFrameQueue::LiveFrameQueue(std::size_t depth, bool with_odometry, InputProblems& problems)
    : depth_(depth < 1 ? 1 : depth), with_odometry_(with_odometry), problems_(problems) {}

void LiveFrameQueue::push_image(LiveImage image) {
  const double stamp = image.stamp.seconds();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++received_;
    if (size_ && (image.image.size() != *size_ || image.image.type() != *type_)) {
      problems_.report(
          InputProblem::kImageSize,
          "image stamped " + stamp_text(image.stamp) + " is " + std::to_string(image.image.cols) +
              "x" + std::to_string(image.image.rows) + " with " +
              std::to_string(image.image.channels()) + " channel(s) but the run's images are " +
              std::to_string(size_->width) + "x" + std::to_string(size_->height) + " with " +
              std::to_string(CV_MAT_CN(*type_)));
      return;
    }
    if (last_image_ && !(stamp > *last_image_)) {
      problems_.report(InputProblem::kImageStamp,
                       "image stamped " + stamp_text(image.stamp) +
                           ", not after the previous image (image stamps must increase)");
      return;
    }
    size_ = image.image.size();
    type_ = image.image.type();
    last_image_ = stamp;
    if (images_.size() >= depth_) {
      images_.pop_front();
      ++dropped_;
    }
    images_.push_back(std::move(image));
  }
  arrived_.notify_one();
}

void LiveFrameQueue::push_odometry(const RosTime& stamp, double vtrans, double vrot) {
  if (!with_odometry_) return;
  const double t = stamp.seconds();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!std::isfinite(vtrans) || !std::isfinite(vrot)) {
      problems_.report(InputProblem::kOdometryValue,
                       "odometry stamped " + stamp_text(stamp) +
                           " has a speed that is not finite (twist.linear.x " +
                           std::to_string(vtrans) + ", twist.angular.z " + std::to_string(vrot) +
                           ")");
      return;
    }
    if (!odometry_.empty() && !(t > odometry_.back().time)) {
      problems_.report(InputProblem::kOdometryBackwards,
                       "odometry stamped " + stamp_text(stamp) +
                           ", not after the previous odometry message (time going backwards)");
      return;
    }
    odometry_.push_back({t, vtrans, vrot});
  }
  arrived_.notify_one();
}

bool LiveFrameQueue::front_ready() {
  while (!images_.empty()) {
    if (!with_odometry_) return true;
    // Odometry from at or before the image to at or after it (one message exactly at the first
    // image's stamp is enough: its motion has dt 0).
    if (odometry_.empty() || odometry_.back().time < images_.front().stamp.seconds()) return false;
    if (images_.front().stamp.seconds() >= odometry_.front().time) return true;
    problems_.report(InputProblem::kBeforeOdometry,
                     "image stamped " + stamp_text(images_.front().stamp) +
                         " comes before the first odometry message (skipped, as a bag's would "
                         "be)");
    images_.pop_front();
  }
  return false;
}

Motion LiveFrameQueue::motion_to(double stamp) {
  if (!with_odometry_) {
    Motion m;
    m.dt = previous_frame_ ? stamp - *previous_frame_ : 0.0;
    return m;
  }
  if (odometry_.size() == 1) {  // the first frame, stamped exactly at the first message
    Motion m;
    m.vtrans = odometry_.front().vtrans;
    m.vrot = odometry_.front().vrot;
    return m;
  }
  // The messages from the last one at or before the previous frame to the first at or after
  // this one: all that motion_between reads.
  std::vector<OdometrySample> window;
  for (const OdometrySample& s : odometry_) {
    window.push_back(s);
    if (s.time >= stamp && window.size() >= 2) break;
  }
  const OdometryTrack track(std::move(window), "odometry topic");
  const Motion m =
      previous_frame_ ? track.motion_between(*previous_frame_, stamp) : track.first_motion(stamp);
  while (odometry_.size() >= 2 && odometry_[1].time <= stamp) odometry_.pop_front();
  return m;
}

bool LiveFrameQueue::pop(LiveFrame& out, std::chrono::milliseconds wait) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!arrived_.wait_for(lock, wait, [this] { return front_ready(); })) return false;
  out.image = std::move(images_.front());
  images_.pop_front();
  const double stamp = out.image.stamp.seconds();
  out.motion = motion_to(stamp);
  previous_frame_ = stamp;
  return true;
}

std::size_t LiveFrameQueue::received_images() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

std::size_t LiveFrameQueue::dropped_images() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

}  // namespace ratslam::ros2
