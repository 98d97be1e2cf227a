// Reads ROS 1 bags through rosbag_storage (the bag format library of ROS 1, without the ROS
// runtime). Frames stream one message at a time, so a 1 GB bag never sits in memory; the
// odometry (a few hundred bytes a message) is read whole up front so every frame can be paired.
#include "io/rosbag_source.hpp"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <optional>
#include <vector>

#include "io/bag_frame_pairing.hpp"
#include "io/odometry_track.hpp"
#include "io/ros_image_decoding.hpp"

namespace ratslam {

struct RosbagSequence::State {
  std::string bag_path;
  rosbag::Bag bag;
  std::string image_topic;
  bool compressed = false;
  std::unique_ptr<rosbag::View> images;
  rosbag::View::iterator cursor;
  std::size_t message_index = 0;  // image messages read so far
  std::optional<BagFramePairing> pairing;
};

RosbagSequence::RosbagSequence(const std::string& bag_path, const std::string& topic_root,
                               OdometryTopic odometry_topic_use)
    : BagSequence(odometry_topic_use), state_(std::make_unique<State>()) {
  State& s = *state_;
  s.bag_path = bag_path;
  try {
    s.bag.open(bag_path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw InputError("cannot open ROS bag '" + bag_path + "': " + e.what());
  }

  BagTopics topics;
  {
    rosbag::View all(s.bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      BagTopic& topic = topics[normalise_ros_topic(c->topic)];
      topic.stored_name = c->topic;
      topic.types.insert(c->datatype);
    }
  }
  const ChosenBagTopics chosen =
      choose_bag_topics(topics, topic_root, odometry_topic_use == OdometryTopic::kRequired,
                        {"sensor_msgs/CompressedImage", "sensor_msgs/Image", "nav_msgs/Odometry"},
                        "ROS bag '" + bag_path + "'");
  s.image_topic = chosen.image;
  s.compressed = chosen.compressed;

  std::optional<OdometryTrack> track;
  if (chosen.odometry) {
    const std::string& odometry_topic = *chosen.odometry;
    std::vector<OdometrySample> samples;
    try {
      rosbag::View odometry(s.bag, rosbag::TopicQuery(odometry_topic));
      samples.reserve(odometry.size());
      for (const rosbag::MessageInstance& m : odometry) {
        const nav_msgs::Odometry::ConstPtr msg = m.instantiate<nav_msgs::Odometry>();
        if (!msg)
          throw InputError("ROS bag '" + bag_path + "': odometry message " +
                           std::to_string(samples.size()) + " on " + odometry_topic +
                           " is not a nav_msgs/Odometry of this definition");
        samples.push_back(
            {msg->header.stamp.toSec(), msg->twist.twist.linear.x, msg->twist.twist.angular.z});
      }
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError("ROS bag '" + bag_path + "': cannot read " + odometry_topic + ": " +
                       e.what());
    }
    track.emplace(std::move(samples), "ROS bag '" + bag_path + "' topic " + odometry_topic);
  }
  s.pairing.emplace(std::move(track));

  s.images = std::make_unique<rosbag::View>(s.bag, rosbag::TopicQuery(s.image_topic));
  s.cursor = s.images->begin();
}

RosbagSequence::~RosbagSequence() = default;

bool RosbagSequence::next(Frame& frame) {
  State& s = *state_;
  try {
    for (; s.cursor != s.images->end(); ++s.cursor) {
      const rosbag::MessageInstance& m = *s.cursor;
      const std::string what =
          s.bag_path + ":" + s.image_topic + "#" + std::to_string(s.message_index++);
      double stamp = 0.0;
      cv::Mat image;
      if (s.compressed) {
        const auto msg = m.instantiate<sensor_msgs::CompressedImage>();
        if (!msg) throw InputError(what + ": not a sensor_msgs/CompressedImage of this definition");
        stamp = msg->header.stamp.toSec();
        if (!s.pairing->admit(stamp, what)) continue;  // outside the odometry's span
        image = decode_compressed_image(msg->data.data(), msg->data.size(), msg->format, what);
      } else {
        const auto msg = m.instantiate<sensor_msgs::Image>();
        if (!msg) throw InputError(what + ": not a sensor_msgs/Image of this definition");
        stamp = msg->header.stamp.toSec();
        if (!s.pairing->admit(stamp, what)) continue;
        image = decode_raw_image({msg->height, msg->width, msg->encoding, msg->step},
                                 msg->data.data(), msg->data.size(), what);
      }
      frame.index = s.pairing->kept();
      s.pairing->keep(stamp);
      frame.image = image;
      frame.name = what;
      frame.segment = 0;
      ++s.cursor;
      return true;
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // rosbag's own errors (truncated or corrupt chunks)
    throw InputError("ROS bag '" + s.bag_path + "': cannot read " + s.image_topic + " message " +
                     std::to_string(s.message_index) + ": " + e.what());
  }
  return false;
}

const Motion& RosbagSequence::motion() const { return state_->pairing->motion(); }
double RosbagSequence::stamp() const { return state_->pairing->stamp(); }
const std::string& RosbagSequence::image_topic() const { return state_->image_topic; }
bool RosbagSequence::compressed() const { return state_->compressed; }
std::size_t RosbagSequence::skipped_frames() const { return state_->pairing->skipped(); }
std::size_t RosbagSequence::odometry_messages() const {
  return state_->pairing->odometry_messages();
}

}  // namespace ratslam
