// RosbagSequence: camera frames and their odometry read straight from an OpenRatSLAM ROS 1 bag
// (stlucia_2007.bag, irat_aus_28112011.bag, oxford_newcollege.bag), no ROS install needed: the
// bag is read with Debian's rosbag_storage library and the sensor_msgs / nav_msgs message types.
//
// Topics, under a topic root (`[general] topic_root`), as OpenRatSLAM subscribes to them:
//   <root>/camera/image/compressed  sensor_msgs/CompressedImage (JPEG, PNG, ...), preferred
//   <root>/camera/image             sensor_msgs/Image, encodings mono8, bgr8, rgb8
//   <root>/odom                     nav_msgs/Odometry: twist.twist.linear.x (m/s) and
//                                   twist.twist.angular.z (rad/s), at its header stamp
// Frames and odometry are paired by header stamp (io/odometry_track.hpp): each frame's Motion
// covers the time since the previous frame. Frames stamped before the first or after the last
// odometry message have no odometry and are skipped (counted in skipped_frames()). Camera-only
// bags (St Lucia, run with visual odometry in OpenRatSLAM) are read with OdometryTopic::kIgnore:
// every frame, no pairing.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "io/bag_sequence.hpp"
#include "io/ros_topics.hpp"  // rosbag_topics(): the topics read under a root

namespace ratslam {

class RosbagSequence : public BagSequence {
 public:
  //! Opens the bag and reads all its odometry. Throws InputError naming the bag if it cannot be
  //! opened, if it has no image topic or no odometry topic under the root (listing the topics
  //! it does have), if a topic holds another message type, or if the odometry's stamps do not
  //! strictly increase.
  RosbagSequence(const std::string& bag_path, const std::string& topic_root,
                 OdometryTopic odometry = OdometryTopic::kRequired);
  ~RosbagSequence() override;
  RosbagSequence(const RosbagSequence&) = delete;
  RosbagSequence& operator=(const RosbagSequence&) = delete;

  //! Next frame in bag order (8-bit, grey or BGR); frame.name is "<bag>:<topic>#<message>".
  //! Throws InputError naming the message for an image that cannot be decoded, an unsupported
  //! raw encoding, or a stamp not after the previous frame's.
  bool next(Frame& frame) override;

  const Motion& motion() const override;
  double stamp() const override;
  const std::string& image_topic() const override;
  bool compressed() const override;
  std::size_t skipped_frames() const override;
  std::size_t odometry_messages() const override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ratslam
