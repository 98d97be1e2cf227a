// Rosbag2Sequence: camera frames and their odometry read straight from a ROS 2 bag in rosbag2's
// SQLite storage (a .db3 file), no ROS install needed: the tables are read with SQLite and the
// CDR messages decoded with Fast CDR (io/cdr_messages.hpp).
//
// Topics and pairing are those of ROS 1 bags (io/rosbag_source.hpp), with the ROS 2 type names:
//   <root>/camera/image/compressed  sensor_msgs/msg/CompressedImage, preferred
//   <root>/camera/image             sensor_msgs/msg/Image, encodings mono8, bgr8, rgb8
//   <root>/odom                     nav_msgs/msg/Odometry (twist.twist.linear.x, angular.z)
// Messages are read in the order rosbag2 plays them (the `messages` table's receive timestamp),
// frames paired with odometry by header stamp.
//
// rosbag2's schema, as read here (the columns every rosbag2 version since Foxy has):
//   topics(id, name, type, serialization_format, ...)   serialization_format must be "cdr"
//   messages(id, topic_id, timestamp, data)
// A bare .db3 is enough; metadata.yaml is not read. A bag folder (metadata.yaml beside the
// .db3) is read through its one .db3 file. Not supported, with a message saying so: split bags
// (several .db3 files) and the MCAP storage (.mcap; no Debian package reads it).
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "io/bag_sequence.hpp"

namespace ratslam {

//! Whether `path` is read as a ROS 2 bag rather than a ROS 1 one: a folder, a .db3 or .mcap
//! file, or a file that starts with SQLite's header.
bool is_rosbag2(const std::string& path);

class Rosbag2Sequence : public BagSequence {
 public:
  //! Opens the bag and reads all its odometry. Throws InputError naming the bag if it cannot be
  //! opened or is not rosbag2's SQLite storage (a table or column missing), if it has no image
  //! topic or no odometry topic under the root (listing the topics it does have), if a topic
  //! holds another message type or serialisation format, if an odometry message cannot be
  //! decoded, or if the odometry's stamps do not strictly increase.
  Rosbag2Sequence(const std::string& bag_path, const std::string& topic_root,
                  OdometryTopic odometry = OdometryTopic::kRequired);
  ~Rosbag2Sequence() override;
  Rosbag2Sequence(const Rosbag2Sequence&) = delete;
  Rosbag2Sequence& operator=(const Rosbag2Sequence&) = delete;

  //! Next frame in bag order (8-bit, grey or BGR); frame.name is "<db3>:<topic>#<message>".
  //! Throws InputError naming the message for a payload that cannot be decoded, an image that
  //! cannot, an unsupported raw encoding, or a stamp not after the previous image's.
  bool next(Frame& frame) override;

  const Motion& motion() const override;
  double stamp() const override;
  const std::string& image_topic() const override;
  bool compressed() const override;
  std::size_t skipped_frames() const override;
  std::size_t odometry_messages() const override;
  //! The .db3 file read (the bag path itself, or the one in the bag folder).
  const std::string& database_path() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ratslam
