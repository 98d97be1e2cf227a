// BagSequence: what the pipeline reads from a bag, ROS 1 (io/rosbag_source) or ROS 2
// (io/rosbag2_source): frames, and with each frame its Motion from the bag's odometry, so the run
// does not care which kind of bag it reads.
#pragma once

#include <cstddef>
#include <string>

#include "io/frame_source.hpp"
#include "slam/motion.hpp"

namespace ratslam {

enum class OdometryTopic {
  kRequired,  //!< <root>/odom must exist; frames are paired with it
  kIgnore,    //!< not read (visual odometry on the frames instead)
};

class BagSequence : public FrameSource, public FrameOdometry {
 public:
  //! -1: how many frames fall within the odometry is known only once their stamps are read.
  long long size() const override { return -1; }
  //! This bag, unless it was opened with OdometryTopic::kIgnore (then the run uses visual
  //! odometry, and motion() has zero speeds and dt from the stamps).
  const FrameOdometry* odometry() const override {
    return odometry_use_ == OdometryTopic::kRequired ? this : nullptr;
  }
  //! Frames read, from which topic, and how many were skipped outside the odometry's span.
  std::string report() const override;

  //! Header stamp of the frame last returned by next(), s.
  virtual double stamp() const = 0;
  virtual const std::string& image_topic() const = 0;
  virtual bool compressed() const = 0;
  //! Frames read so far that lay outside the odometry's span and were skipped.
  virtual std::size_t skipped_frames() const = 0;
  //! Number of odometry messages read (0 with OdometryTopic::kIgnore).
  virtual std::size_t odometry_messages() const = 0;

 protected:
  explicit BagSequence(OdometryTopic odometry_use) : odometry_use_(odometry_use) {}

 private:
  OdometryTopic odometry_use_;
};

}  // namespace ratslam
