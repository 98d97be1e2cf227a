// Rosbag2Writer: a ROS 2 bag in rosbag2's SQLite storage, written table by table as rosbag2
// (Humble) creates it: topics, messages (with its timestamp index) and schema. For the tests of
// io/rosbag2_source; messages come from support/cdr_writer.hpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/sqlite_database.hpp"

namespace ratslam::test {

class Rosbag2Writer {
 public:
  explicit Rosbag2Writer(const std::string& path) : db_(path, SqliteDatabase::Mode::kCreate) {
    // rosbag2's default write pragmas (no journal file, no fsync per message).
    db_.exec("PRAGMA journal_mode = MEMORY; PRAGMA synchronous = OFF;");
    db_.exec(
        "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
        "INSERT INTO schema VALUES (3, 'humble');"
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
        " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
        " timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
        "CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
  }

  //! Adds a topic; returns its id for write().
  std::int64_t topic(const std::string& name, const std::string& type,
                     const std::string& serialization_format = "cdr") {
    SqliteStatement insert = db_.prepare(
        "INSERT INTO topics(name, type, serialization_format, offered_qos_profiles) "
        "VALUES (?, ?, ?, '')");
    insert.bind(1, name).bind(2, type).bind(3, serialization_format).run();
    return db_.query_int("SELECT last_insert_rowid()");
  }

  //! A message received at `timestamp_ns` (rosbag2 plays messages in this order).
  void write(std::int64_t topic_id, std::int64_t timestamp_ns,
             const std::vector<std::uint8_t>& data) {
    SqliteStatement insert =
        db_.prepare("INSERT INTO messages(topic_id, timestamp, data) VALUES (?, ?, ?)");
    insert.bind(1, topic_id).bind(2, timestamp_ns).bind_blob(3, data.data(), data.size()).run();
  }

  SqliteDatabase& database() { return db_; }

 private:
  SqliteDatabase db_;
};

//! Receive time in ns for a message stamped `seconds`.
inline std::int64_t nanoseconds(double seconds) {
  return static_cast<std::int64_t>(seconds * 1e9 + 0.5);
}

}  // namespace ratslam::test
