#include "io/openratslam_export.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <system_error>

namespace ratslam {
namespace {

// rostopic's column names for the messages' headers.
constexpr const char* kHeaderFields =
    "%time,field.header.seq,field.header.stamp,field.header.frame_id";

// One CSV field, preceded by its comma.
struct Csv {
  std::ostream& out;
  Csv& operator<<(double v) {
    out << ',' << python_float(v);
    return *this;
  }
  Csv& operator<<(std::int64_t v) {
    out << ',' << v;
    return *this;
  }
  Csv& operator<<(std::uint64_t v) {
    out << ',' << v;
    return *this;
  }
  Csv& operator<<(const char* s) {
    out << ',' << s;
    return *this;
  }
};

// The start of a row: record time, header seq, header stamp, header frame_id.
Csv row(std::ostream& out, double time, std::uint64_t seq, const char* frame_id) {
  const std::int64_t ns = to_nanoseconds(time);
  out << ns;
  Csv csv{out};
  csv << seq << ns << frame_id;
  return csv;
}

// uint32 ids: OpenRatSLAM's pose cells start with current experience 0, so "none" (-1) is 0.
std::uint64_t id(int value) { return value < 0 ? 0u : static_cast<std::uint64_t>(value); }

// Pose as geometry_msgs/Pose (position, then a yaw-only quaternion).
void pose_fields(Csv& csv, double x, double y, double th) {
  csv << x << y << 0.0 << 0.0 << 0.0 << std::sin(th / 2.0) << std::cos(th / 2.0);
}

void pose_header(std::ostream& out, const std::string& prefix) {
  for (const char* f : {"position.x", "position.y", "position.z", "orientation.x", "orientation.y",
                        "orientation.z", "orientation.w"})
    out << ',' << prefix << f;
}

std::string path_in(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace

std::string python_float(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::scientific);
  std::string sci(buf, res.ptr);  // shortest round trip, e.g. "-1.2345e-05"
  const bool negative = sci[0] == '-';
  if (negative) sci.erase(0, 1);
  const std::size_t e_pos = sci.find('e');
  const int exponent = std::atoi(sci.c_str() + e_pos + 1);
  std::string digits = sci.substr(0, e_pos);
  if (digits.size() > 1) digits.erase(1, 1);  // drop the '.'
  std::string text;
  if (exponent < -4 || exponent >= 16) {  // Python's repr switches to exponent notation here
    text = sci;
  } else if (exponent < 0) {
    text = "0." + std::string(static_cast<std::size_t>(-exponent - 1), '0') + digits;
  } else {
    const std::size_t int_len = static_cast<std::size_t>(exponent) + 1;
    if (digits.size() <= int_len)
      text = digits + std::string(int_len - digits.size(), '0') + ".0";
    else
      text = digits.substr(0, int_len) + "." + digits.substr(int_len);
  }
  return negative ? "-" + text : text;
}

std::int64_t to_nanoseconds(double seconds) {
  return static_cast<std::int64_t>(std::llround(seconds * 1e9));
}

OpenRatSlamExporter::OpenRatSlamExporter(const std::string& out_dir, double map_period_s)
    : vt_(path_in(out_dir, "vt_id.dat")),
      em_(path_in(out_dir, "em_id.dat")),
      pose_(path_in(out_dir, "pose.dat")),
      map_(path_in(out_dir, "map.dat")),
      map_period_s_(map_period_s) {}

void OpenRatSlamExporter::add_frame(const FrameResult& r, const ExperienceMap& map) {
  last_time_ = r.time;
  if (vt_seq_ == 0) vt_.stream() << kHeaderFields << ",field.current_id,field.relative_rad\n";
  row(vt_.stream(), r.time, ++vt_seq_, "") << id(r.view.id) << r.view.relative_rad;
  vt_.stream() << '\n';

  // OpenRatSLAM publishes an action, and the robot pose after it, only when there is one.
  if (r.action.type == ExperienceActionType::kNone) return;
  map_changed_ = true;
  if (em_seq_ == 0) {
    em_.stream() << kHeaderFields
                 << ",field.action,field.src_id,field.dest_id,field.relative_rad\n";
    pose_.stream() << kHeaderFields;
    pose_header(pose_.stream(), "field.pose.");
    pose_.stream() << '\n';
  }
  ++em_seq_;
  row(em_.stream(), r.time, em_seq_, "")
      << static_cast<std::uint64_t>(r.action.type) << id(r.action.src_id) << id(r.action.dest_id)
      << r.action.relative_rad;
  em_.stream() << '\n';

  // RobotPose is the current experience's pose (not the dead-reckoned robot), as in
  // OpenRatSLAM's experience-map node.
  const int current = map.current_id();
  if (current >= 0) {
    const Experience& e = map.experiences()[static_cast<std::size_t>(current)];
    Csv csv = row(pose_.stream(), r.time, em_seq_, "map");
    pose_fields(csv, e.x, e.y, e.th);
    pose_.stream() << '\n';
  }

  if (map_period_s_ > 0 && (!last_snapshot_time_ || r.time - *last_snapshot_time_ > map_period_s_))
    write_snapshot(r.time, map);
}

void OpenRatSlamExporter::write_snapshot(double time, const ExperienceMap& map) {
  const auto& nodes = map.experiences();
  const auto& edges = map.links();
  std::ostream& out = map_.stream();
  if (map_seq_ == 0) {  // rostopic names the columns of the first snapshot only
    out << kHeaderFields << ",field.node_count";
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const std::string p = "field.node" + std::to_string(i) + ".";
      out << ',' << p << "id";
      pose_header(out, p + "pose.");
    }
    out << ",field.edge_count";
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const std::string p = "field.edge" + std::to_string(i) + ".";
      for (const char* f :
           {"id", "source_id", "destination_id", "duration", "transform.translation.x",
            "transform.translation.y", "transform.translation.z", "transform.rotation.x",
            "transform.rotation.y", "transform.rotation.z", "transform.rotation.w"})
        out << ',' << p << f;
    }
    out << '\n';
  }
  Csv csv = row(out, time, ++map_seq_, "");
  csv << static_cast<std::uint64_t>(nodes.size());
  for (const Experience& e : nodes) {
    csv << id(e.id);
    pose_fields(csv, e.x, e.y, e.th);
  }
  csv << static_cast<std::uint64_t>(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const ExperienceLink& l = edges[i];
    csv << static_cast<std::uint64_t>(i) << id(l.from) << id(l.to) << to_nanoseconds(l.dt)
        << l.d * std::cos(l.heading_rad) << l.d * std::sin(l.heading_rad) << 0.0 << 0.0 << 0.0
        << std::sin(l.facing_rad / 2.0) << std::cos(l.facing_rad / 2.0);
  }
  out << '\n';
  last_snapshot_time_ = time;
  map_changed_ = false;
}

void OpenRatSlamExporter::commit(const ExperienceMap& map) {
  if (map_changed_ || (map_seq_ == 0 && !map.experiences().empty()))
    write_snapshot(last_time_, map);
  vt_.commit();
  em_.commit();
  pose_.commit();
  map_.commit();
}

}  // namespace ratslam
