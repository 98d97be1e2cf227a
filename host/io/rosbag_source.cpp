// Reads ROS 1 bags through rosbag_storage (the bag format library of ROS 1, without the ROS
// runtime). Frames stream one message at a time, so a 1 GB bag never sits in memory; the
// odometry (a few hundred bytes a message) is read whole up front so every frame can be paired.
#include "io/rosbag_source.hpp"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <cstdint>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include "io/odometry_track.hpp"

namespace ratslam {
namespace {

// ROS resolves names by joining with '/', and collapsing repeated slashes; names in the
// global namespace start with '/'.
std::string normalise_topic(const std::string& name) {
  std::string out = "/";
  for (char c : name) {
    if (c == '/' && out.back() == '/') continue;
    out += c;
  }
  if (out.size() > 1 && out.back() == '/') out.pop_back();
  return out;
}

std::string stamp_text(double seconds) {
  std::ostringstream os;
  os.precision(17);
  os << seconds;
  return os.str();
}

// Copies the rows of an 8-bit raw image (its step may pad each row) into an OpenCV image, and
// puts colour into the BGR order every frame source delivers.
cv::Mat decode_raw_image(const sensor_msgs::Image& msg, const std::string& what) {
  int channels = 0;
  if (msg.encoding == "mono8") {
    channels = 1;
  } else if (msg.encoding == "bgr8" || msg.encoding == "rgb8") {
    channels = 3;
  } else {
    throw InputError(what + ": raw image encoding '" + msg.encoding +
                     "' is not supported (supported: mono8, bgr8, rgb8)");
  }
  if (msg.width == 0 || msg.height == 0)
    throw InputError(what + ": raw image is " + std::to_string(msg.width) + "x" +
                     std::to_string(msg.height));
  const std::size_t row_bytes = static_cast<std::size_t>(msg.width) * channels;
  if (msg.step < row_bytes)
    throw InputError(what + ": raw image step " + std::to_string(msg.step) + " is less than " +
                     std::to_string(msg.width) + " pixels x " + std::to_string(channels) +
                     " bytes");
  const std::size_t expected = static_cast<std::size_t>(msg.step) * msg.height;
  if (msg.data.size() != expected)
    throw InputError(what + ": raw image holds " + std::to_string(msg.data.size()) +
                     " bytes, expected step " + std::to_string(msg.step) + " x height " +
                     std::to_string(msg.height) + " = " + std::to_string(expected));
  const cv::Mat view(static_cast<int>(msg.height), static_cast<int>(msg.width),
                     channels == 1 ? CV_8UC1 : CV_8UC3, const_cast<std::uint8_t*>(msg.data.data()),
                     msg.step);
  cv::Mat image;
  if (msg.encoding == "rgb8")
    cv::cvtColor(view, image, cv::COLOR_RGB2BGR);
  else
    image = view.clone();
  return image;
}

cv::Mat decode_compressed_image(const sensor_msgs::CompressedImage& msg, const std::string& what) {
  if (msg.data.empty()) throw InputError(what + ": compressed image holds no data");
  cv::Mat image;
  try {
    // As read_image: grey stays one channel, colour comes out BGR, always 8-bit.
    image = cv::imdecode(cv::Mat(1, static_cast<int>(msg.data.size()), CV_8UC1,
                                 const_cast<std::uint8_t*>(msg.data.data())),
                         cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    throw InputError(what + ": cannot decode compressed image (format '" + msg.format +
                     "'): " + e.what());
  }
  if (image.empty())
    throw InputError(what + ": cannot decode compressed image (format '" + msg.format + "')");
  return image;
}

}  // namespace

RosbagTopics rosbag_topics(const std::string& topic_root) {
  const std::string root = normalise_topic(topic_root);
  const std::string prefix = root == "/" ? "" : root;
  return {prefix + "/camera/image/compressed", prefix + "/camera/image", prefix + "/odom"};
}

struct RosbagSequence::State {
  std::string bag_path;
  rosbag::Bag bag;
  std::string image_topic;
  bool compressed = false;
  std::unique_ptr<rosbag::View> images;
  rosbag::View::iterator cursor;
  std::size_t message_index = 0;  // image messages read so far
  std::optional<OdometryTrack> odometry;
  std::optional<double> previous_stamp;  // last image read, skipped or not
  std::optional<double> previous_frame;  // last image returned
  std::size_t frames = 0;
  std::size_t skipped = 0;
  Motion motion;
  double stamp = 0.0;
};

RosbagSequence::RosbagSequence(const std::string& bag_path, const std::string& topic_root,
                               OdometryTopic odometry_topic_use)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.bag_path = bag_path;
  try {
    s.bag.open(bag_path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw InputError("cannot open ROS bag '" + bag_path + "': " + e.what());
  }

  // Every topic of the bag with its message types, by normalised name.
  struct TopicInfo {
    std::string name;  // as stored in the bag
    std::set<std::string> types;
  };
  std::map<std::string, TopicInfo> topics;
  {
    rosbag::View all(s.bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      TopicInfo& info = topics[normalise_topic(c->topic)];
      info.name = c->topic;
      info.types.insert(c->datatype);
    }
  }
  auto listing = [&] {
    std::string list;
    for (const auto& [name, info] : topics) {
      list += (list.empty() ? "" : ", ") + name + " (";
      std::string types;
      for (const std::string& t : info.types) types += (types.empty() ? "" : ", ") + t;
      list += types + ")";
    }
    return list.empty() ? std::string("none") : list;
  };
  auto require_type = [&](const std::string& topic, const std::string& type) {
    const TopicInfo& info = topics.at(topic);
    if (info.types.size() != 1 || *info.types.begin() != type) {
      std::string types;
      for (const std::string& t : info.types) types += (types.empty() ? "" : ", ") + t;
      throw InputError("ROS bag '" + bag_path + "': topic " + topic + " holds " + types +
                       ", expected " + type);
    }
    return info.name;
  };

  const RosbagTopics wanted = rosbag_topics(topic_root);
  if (topics.count(wanted.compressed_image)) {
    s.image_topic = require_type(wanted.compressed_image, "sensor_msgs/CompressedImage");
    s.compressed = true;
  } else if (topics.count(wanted.raw_image)) {
    s.image_topic = require_type(wanted.raw_image, "sensor_msgs/Image");
  } else {
    throw InputError("ROS bag '" + bag_path + "' has no image topic " + wanted.compressed_image +
                     " or " + wanted.raw_image + " (topic root '" + topic_root +
                     "'); its topics: " + listing());
  }
  if (odometry_topic_use == OdometryTopic::kIgnore) {
    s.images = std::make_unique<rosbag::View>(s.bag, rosbag::TopicQuery(s.image_topic));
    s.cursor = s.images->begin();
    return;
  }
  if (!topics.count(wanted.odometry))
    throw InputError("ROS bag '" + bag_path + "' has no odometry topic " + wanted.odometry +
                     " (topic root '" + topic_root +
                     "'; a camera-only bag needs visual odometry); its topics: " + listing());
  const std::string odometry_topic = require_type(wanted.odometry, "nav_msgs/Odometry");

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
    throw InputError("ROS bag '" + bag_path + "': cannot read " + odometry_topic + ": " + e.what());
  }
  s.odometry.emplace(std::move(samples), "ROS bag '" + bag_path + "' topic " + odometry_topic);

  s.images = std::make_unique<rosbag::View>(s.bag, rosbag::TopicQuery(s.image_topic));
  s.cursor = s.images->begin();
}

RosbagSequence::~RosbagSequence() = default;

bool RosbagSequence::next(Frame& frame) {
  State& s = *state_;
  auto in_span = [&s](double stamp) { return !s.odometry || s.odometry->covers(stamp); };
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
        if (in_span(stamp)) image = decode_compressed_image(*msg, what);
      } else {
        const auto msg = m.instantiate<sensor_msgs::Image>();
        if (!msg) throw InputError(what + ": not a sensor_msgs/Image of this definition");
        stamp = msg->header.stamp.toSec();
        if (in_span(stamp)) image = decode_raw_image(*msg, what);
      }
      if (s.previous_stamp && !(stamp > *s.previous_stamp))
        throw InputError(what + ": stamped " + stamp_text(stamp) +
                         " s, not after the previous image's " + stamp_text(*s.previous_stamp) +
                         " s (image stamps must strictly increase)");
      s.previous_stamp = stamp;
      if (image.empty()) {  // outside the odometry's span
        ++s.skipped;
        continue;
      }
      if (s.odometry) {
        s.motion = s.previous_frame ? s.odometry->motion_between(*s.previous_frame, stamp)
                                    : s.odometry->first_motion(stamp);
      } else {
        s.motion = Motion{};
        s.motion.dt = s.previous_frame ? stamp - *s.previous_frame : 0.0;
      }
      s.previous_frame = stamp;
      s.stamp = stamp;
      frame.image = image;
      frame.index = s.frames++;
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

const Motion& RosbagSequence::motion() const { return state_->motion; }
double RosbagSequence::stamp() const { return state_->stamp; }
const std::string& RosbagSequence::image_topic() const { return state_->image_topic; }
bool RosbagSequence::compressed() const { return state_->compressed; }
std::size_t RosbagSequence::skipped_frames() const { return state_->skipped; }
std::size_t RosbagSequence::odometry_messages() const {
  return state_->odometry ? state_->odometry->samples().size() : 0;
}

}  // namespace ratslam
