// The messages `ratslam run --ros2` publishes, as ROS 2 (Humble, Jazzy) lays them out, encoded
// as CDR (little endian, plain CDR encapsulation 00 01) with Fast CDR: geometry_msgs/PoseStamped,
// nav_msgs/Path, visualization_msgs/MarkerArray and ratslam_msgs/ViewTemplate, this project's
// own (docs/ros2.md gives its definition). The messages it receives are decoded by
// io/cdr_messages.hpp, shared with the ROS 2 bag reader.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/cdr_messages.hpp"

namespace ratslam::ros2 {

//! DDS type names, as ROS 2's type support names the messages ("pkg::msg::dds_::Name_").
inline constexpr const char* kImageDdsType = "sensor_msgs::msg::dds_::Image_";
inline constexpr const char* kCompressedImageDdsType = "sensor_msgs::msg::dds_::CompressedImage_";
inline constexpr const char* kOdometryDdsType = "nav_msgs::msg::dds_::Odometry_";
inline constexpr const char* kPoseStampedDdsType = "geometry_msgs::msg::dds_::PoseStamped_";
inline constexpr const char* kPathDdsType = "nav_msgs::msg::dds_::Path_";
inline constexpr const char* kMarkerArrayDdsType = "visualization_msgs::msg::dds_::MarkerArray_";
inline constexpr const char* kViewTemplateDdsType = "ratslam_msgs::msg::dds_::ViewTemplate_";

//! geometry_msgs/Pose on the plane: position (x, y, 0), a yaw th (rad) as a quaternion.
struct PlanarPose {
  double x = 0.0, y = 0.0, th = 0.0;
};

//! std_msgs/ColorRGBA
struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
};

//! visualization_msgs/Marker with the fields this program sets; the others are sent empty
//! (texture, uv_coordinates, mesh_file: Humble's and Jazzy's layout).
struct Marker {
  RosHeader header;
  std::string ns;
  std::int32_t id = 0;
  std::int32_t type = 0;    //!< kLineList, kSphereList, ...
  std::int32_t action = 0;  //!< 0: ADD
  PlanarPose pose;
  RosVector3 scale;
  Rgba color;
  std::vector<RosVector3> points;
  static constexpr std::int32_t kLineList = 5;
  static constexpr std::int32_t kSphereList = 7;
};

//! ratslam_msgs/ViewTemplate: OpenRatSLAM's ViewTemplate (header, current_id, relative_rad) and
//! what this program adds about the frame's decision.
struct ViewTemplateMessage {
  RosHeader header;
  std::uint32_t current_id = 0;     //!< the active view template (0 when matched is false)
  double relative_rad = 0.0;        //!< heading relative to the stored view (panoramic only)
  bool matched = true;              //!< false: localise found no stored template close enough
  bool is_new = false;              //!< this frame made the template
  double error = 0.0;               //!< best match error (mean |diff|); +inf: nothing compared
  std::int64_t matched_frame = -1;  //!< the frame whose place was recognised; -1: unknown
  std::uint64_t frame = 0;          //!< this frame's index in the run
};

std::vector<std::uint8_t> encode_pose_stamped(const RosHeader& header, const PlanarPose& pose);
std::vector<std::uint8_t> encode_path(const RosHeader& header, const std::vector<RosHeader>& stamps,
                                      const std::vector<PlanarPose>& poses);
std::vector<std::uint8_t> encode_marker_array(const std::vector<Marker>& markers);
std::vector<std::uint8_t> encode_view_template(const ViewTemplateMessage& message);

}  // namespace ratslam::ros2
