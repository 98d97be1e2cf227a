#include "ros2/ros2_messages.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cmath>

namespace ratslam::ros2 {
namespace {

namespace fcdr = eprosima::fastcdr;

// A growing buffer (Fast CDR's FastBuffer without a fixed size reallocates itself).
class CdrOut {
 public:
  CdrOut() : cdr_(buffer_, fcdr::Cdr::LITTLE_ENDIANNESS, fcdr::Cdr::DDS_CDR) {
    cdr_.serialize_encapsulation();
  }
  fcdr::Cdr& cdr() { return cdr_; }
  void header(const RosHeader& h) { cdr_ << h.stamp.sec << h.stamp.nanosec << h.frame_id; }
  void point(const RosVector3& p) { cdr_ << p.x << p.y << p.z; }
  void pose(const PlanarPose& p) {
    cdr_ << p.x << p.y << 0.0;
    cdr_ << 0.0 << 0.0 << std::sin(p.th / 2) << std::cos(p.th / 2);  // yaw as x, y, z, w
  }
  std::vector<std::uint8_t> bytes() {
    const auto* begin = reinterpret_cast<const std::uint8_t*>(buffer_.getBuffer());
    return {begin, begin + cdr_.getSerializedDataLength()};
  }

 private:
  fcdr::FastBuffer buffer_;
  fcdr::Cdr cdr_;
};

}  // namespace

std::vector<std::uint8_t> encode_pose_stamped(const RosHeader& header, const PlanarPose& pose) {
  CdrOut out;
  out.header(header);
  out.pose(pose);
  return out.bytes();
}

std::vector<std::uint8_t> encode_path(const RosHeader& header, const std::vector<RosHeader>& stamps,
                                      const std::vector<PlanarPose>& poses) {
  CdrOut out;
  out.header(header);
  out.cdr() << static_cast<std::uint32_t>(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    out.header(stamps[i]);
    out.pose(poses[i]);
  }
  return out.bytes();
}

std::vector<std::uint8_t> encode_marker_array(const std::vector<Marker>& markers) {
  CdrOut out;
  fcdr::Cdr& cdr = out.cdr();
  cdr << static_cast<std::uint32_t>(markers.size());
  for (const Marker& m : markers) {
    out.header(m.header);
    cdr << m.ns << m.id << m.type << m.action;
    out.pose(m.pose);
    out.point(m.scale);
    cdr << m.color.r << m.color.g << m.color.b << m.color.a;
    cdr << std::int32_t{0} << std::uint32_t{0};  // lifetime 0: forever
    cdr << false;                                // frame_locked
    cdr << static_cast<std::uint32_t>(m.points.size());
    for (const RosVector3& p : m.points) out.point(p);
    cdr << std::uint32_t{0};  // colors: none (all in color)
    cdr << std::string();     // texture_resource
    out.header(RosHeader{});  // texture: sensor_msgs/CompressedImage, empty
    cdr << std::string() << std::uint32_t{0};
    cdr << std::uint32_t{0};                   // uv_coordinates
    cdr << std::string() << std::string();     // text, mesh_resource
    cdr << std::string() << std::uint32_t{0};  // mesh_file: filename, data
    cdr << false;                              // mesh_use_embedded_materials
  }
  return out.bytes();
}

std::vector<std::uint8_t> encode_view_template(const ViewTemplateMessage& m) {
  CdrOut out;
  out.header(m.header);
  out.cdr() << m.current_id << m.relative_rad << m.matched << m.is_new << m.error << m.matched_frame
            << m.frame;
  return out.bytes();
}

}  // namespace ratslam::ros2
