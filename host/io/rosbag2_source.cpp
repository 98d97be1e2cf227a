// Reads rosbag2's SQLite storage. As for ROS 1 bags, frames stream one row at a time (an open
// statement over the image topic's messages) and the odometry is read whole up front.
#include "io/rosbag2_source.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <vector>

#include "io/bag_frame_pairing.hpp"
#include "io/cdr_messages.hpp"
#include "io/odometry_track.hpp"
#include "io/ros_image_decoding.hpp"
#include "io/ros_topics.hpp"
#include "io/sqlite_database.hpp"

namespace ratslam {
namespace {

namespace fs = std::filesystem;

bool starts_with_sqlite_header(const std::string& path) {
  static constexpr char kHeader[] = "SQLite format 3";  // and its NUL: 16 bytes
  char head[sizeof kHeader] = {};
  std::ifstream in(path, std::ios::binary);
  return in.read(head, sizeof head) && std::equal(head, head + sizeof head, kHeader);
}

std::string extension_of(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The .db3 of a bag: the path itself, or the one .db3 of a bag folder.
std::string database_file(const std::string& bag_path) {
  std::error_code error;
  if (!fs::is_directory(bag_path, error)) {
    if (extension_of(bag_path) == ".mcap")
      throw InputError("ROS 2 bag '" + bag_path +
                       "' is in the MCAP storage, which is not supported: record with "
                       "--storage sqlite3 or convert it (ros2 bag convert) to a .db3");
    return bag_path;
  }
  std::vector<std::string> databases, mcaps;
  for (const fs::directory_entry& entry : fs::directory_iterator(bag_path, error)) {
    const std::string ext = extension_of(entry.path());
    if (ext == ".db3") databases.push_back(entry.path().string());
    if (ext == ".mcap") mcaps.push_back(entry.path().filename().string());
  }
  if (error)
    throw InputError("cannot list ROS 2 bag folder '" + bag_path + "': " + error.message());
  std::sort(databases.begin(), databases.end());
  if (databases.size() == 1) return databases.front();
  if (databases.empty() && !mcaps.empty())
    throw InputError("ROS 2 bag folder '" + bag_path + "' holds MCAP storage (" + mcaps.front() +
                     "), which is not supported: only rosbag2's sqlite3 storage (.db3) is read");
  if (databases.empty()) throw InputError("ROS 2 bag folder '" + bag_path + "' holds no .db3 file");
  throw InputError("ROS 2 bag folder '" + bag_path + "' holds " + std::to_string(databases.size()) +
                   " .db3 files (a split bag), which is not supported: merge them into one "
                   "(ros2 bag convert) or give one file");
}

// SQLite's message without the path SqliteError starts with (the bag's name says it already).
std::string sqlite_problem(const SqliteError& e, const std::string& db_path) {
  std::string message = e.what();
  const std::string prefix = db_path + ": ";
  if (message.compare(0, prefix.size(), prefix) == 0) message.erase(0, prefix.size());
  return message;
}

}  // namespace

bool is_rosbag2(const std::string& path) {
  std::error_code error;
  if (fs::is_directory(path, error)) return true;
  const std::string ext = extension_of(path);
  return ext == ".db3" || ext == ".mcap" || starts_with_sqlite_header(path);
}

struct Rosbag2Sequence::State {
  std::string db_path;
  std::string bag;  // "ROS 2 bag '<db3>'", the start of every message about the bag
  std::optional<SqliteDatabase> db;
  std::string image_topic;
  bool compressed = false;
  std::optional<SqliteStatement> images;
  std::size_t message_index = 0;  // image messages read so far
  std::optional<BagFramePairing> pairing;
};

Rosbag2Sequence::Rosbag2Sequence(const std::string& bag_path, const std::string& topic_root,
                                 OdometryTopic odometry_topic_use)
    : BagSequence(odometry_topic_use), state_(std::make_unique<State>()) {
  State& s = *state_;
  s.db_path = database_file(bag_path);
  s.bag = "ROS 2 bag '" + s.db_path + "'";
  std::error_code error;
  if (!fs::is_regular_file(s.db_path, error))
    throw InputError("cannot open " + s.bag + ": no such file");

  std::string doing = "open it";
  try {
    s.db.emplace(s.db_path, SqliteDatabase::Mode::kReadOnly);
    doing = "list its tables";
    std::vector<std::string> tables;
    SqliteStatement list = s.db->prepare("SELECT name FROM sqlite_master WHERE type = 'table'");
    while (list.step()) tables.push_back(list.column_text(0));
    for (const char* wanted : {"topics", "messages"}) {
      if (std::find(tables.begin(), tables.end(), wanted) != tables.end()) continue;
      std::string names;
      for (const std::string& t : tables) names += (names.empty() ? "" : ", ") + t;
      throw InputError(
          s.bag + " has no table '" + wanted +
          "': not rosbag2's SQLite storage (its tables: " + (names.empty() ? "none" : names) + ")");
    }

    // Topic ids by normalised name (a topic recorded twice has two rows).
    doing = "read its topics table";
    BagTopics topics;
    std::map<std::string, std::vector<std::int64_t>> ids;
    std::map<std::string, std::string> formats;
    SqliteStatement rows =
        s.db->prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id");
    while (rows.step()) {
      const std::string name = rows.column_text(1);
      BagTopic& topic = topics[normalise_ros_topic(name)];
      topic.stored_name = name;
      topic.types.insert(rows.column_text(2));
      ids[name].push_back(rows.column_int(0));
      const std::string format = rows.column_text(3);
      if (format != "cdr") formats[name] = format;
    }
    const ChosenBagTopics chosen =
        choose_bag_topics(topics, topic_root, odometry_topic_use == OdometryTopic::kRequired,
                          {kRos2CompressedImageType, kRos2ImageType, kRos2OdometryType}, s.bag);
    for (const std::optional<std::string>& topic : {std::optional(chosen.image), chosen.odometry})
      if (topic && formats.count(*topic))
        throw InputError(s.bag + ": topic " + *topic + " is serialised as '" + formats[*topic] +
                         "', expected cdr");
    s.image_topic = chosen.image;
    s.compressed = chosen.compressed;

    // Row order is play order: receive time, then insertion.
    auto messages_of = [&](const std::string& topic) {
      std::string list;
      for (std::int64_t id : ids.at(topic)) list += (list.empty() ? "" : ", ") + std::to_string(id);
      return s.db->prepare("SELECT data FROM messages WHERE topic_id IN (" + list +
                           ") ORDER BY timestamp, id");
    };

    std::optional<OdometryTrack> track;
    if (chosen.odometry) {
      doing = "read topic " + *chosen.odometry;
      std::vector<OdometrySample> samples;
      SqliteStatement odometry = messages_of(*chosen.odometry);
      while (odometry.step()) {
        const std::vector<std::uint8_t> data = odometry.column_blob(0);
        const RosOdometry msg = decode_cdr_odometry(
            data.data(), data.size(),
            s.db_path + ":" + *chosen.odometry + "#" + std::to_string(samples.size()));
        samples.push_back({msg.header.stamp.seconds(), msg.linear.x, msg.angular.z});
      }
      track.emplace(std::move(samples), s.bag + " topic " + *chosen.odometry);
    }
    s.pairing.emplace(std::move(track));
    doing = "read topic " + s.image_topic;
    s.images.emplace(messages_of(s.image_topic));
  } catch (const SqliteError& e) {
    if ((e.code() & 0xff) == SQLITE_NOTADB)
      throw InputError(s.bag + " is not an SQLite database, as rosbag2's sqlite3 storage is (" +
                       sqlite3_errstr(e.code()) + ")");
    throw InputError(s.bag + ": cannot " + doing + ": " + sqlite_problem(e, s.db_path));
  }
}

Rosbag2Sequence::~Rosbag2Sequence() = default;

bool Rosbag2Sequence::next(Frame& frame) {
  State& s = *state_;
  try {
    while (s.images->step()) {
      const std::string what =
          s.db_path + ":" + s.image_topic + "#" + std::to_string(s.message_index++);
      const std::vector<std::uint8_t> data = s.images->column_blob(0);
      cv::Mat image;
      double stamp = 0.0;
      if (s.compressed) {
        const RosCompressedImage msg = decode_cdr_compressed_image(data.data(), data.size(), what);
        stamp = msg.header.stamp.seconds();
        if (!s.pairing->admit(stamp, what)) continue;  // outside the odometry's span
        image = decode_compressed_image(msg.data.data(), msg.data.size(), msg.format, what);
      } else {
        const RosImage msg = decode_cdr_image(data.data(), data.size(), what);
        stamp = msg.header.stamp.seconds();
        if (!s.pairing->admit(stamp, what)) continue;
        image = decode_raw_image({msg.height, msg.width, msg.encoding, msg.step}, msg.data.data(),
                                 msg.data.size(), what);
      }
      frame.index = s.pairing->kept();
      s.pairing->keep(stamp);
      frame.image = image;
      frame.name = what;
      frame.segment = 0;
      return true;
    }
  } catch (const SqliteError& e) {  // a damaged database file
    throw InputError(s.bag + ": cannot read " + s.image_topic + " message " +
                     std::to_string(s.message_index) + ": " + sqlite_problem(e, s.db_path));
  }
  return false;
}

const Motion& Rosbag2Sequence::motion() const { return state_->pairing->motion(); }
double Rosbag2Sequence::stamp() const { return state_->pairing->stamp(); }
const std::string& Rosbag2Sequence::image_topic() const { return state_->image_topic; }
bool Rosbag2Sequence::compressed() const { return state_->compressed; }
std::size_t Rosbag2Sequence::skipped_frames() const { return state_->pairing->skipped(); }
std::size_t Rosbag2Sequence::odometry_messages() const {
  return state_->pairing->odometry_messages();
}
const std::string& Rosbag2Sequence::database_path() const { return state_->db_path; }

}  // namespace ratslam
