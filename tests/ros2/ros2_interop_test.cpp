// `ratslam run --ros2` (Fast DDS) against a ROS 2 node on the other middleware (Cyclone DDS,
// tests/ros2/cyclone_peer.hpp): the node plays a short synthetic route (host/synth) as
// sensor_msgs/Image and nav_msgs/Odometry; the run's outputs must equal `ratslam run` on the same
// images and odometry, and the node must receive every frame's pose and view template and the
// experience map's markers, with the values of the run's own files. Loopback only, domain 21.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cyclone_peer.hpp"
#include "io/frame_source.hpp"
#include "io/odometry_csv.hpp"
#include "ratslam_child.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

namespace ratslam {
namespace {

constexpr int kDomain = 21;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ls(line);
    for (std::string f; std::getline(ls, f, ',');) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

struct Stamp {
  std::int32_t sec;
  std::uint32_t nanosec;
  double seconds() const { return sec + 1e-9 * nanosec; }
};

// Frame k at 100 s + the route's time, split as rclcpp's Time does.
Stamp stamp_at(double seconds) {
  Stamp s{static_cast<std::int32_t>(seconds), 0};
  s.nanosec = static_cast<std::uint32_t>(std::llround((seconds - s.sec) * 1e9));
  if (s.nanosec >= 1000000000u) {
    ++s.sec;
    s.nanosec -= 1000000000u;
  }
  return s;
}

class Ros2InteropTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("ROS_LOCALHOST_ONLY", "1", 1);
    DemoRouteParams params;
    params.laps = 2;
    params.frames_per_lap = 20;
    route_ = generate_demo_route(params, dir_.str("route"));
    images_ = list_image_folder(route_.image_dir);
    // The odometry CSV again, its times the stamps' own doubles, so that both runs see the
    // same dt to the last bit.
    const std::vector<OdometrySample> rows = load_odometry_csv(route_.odometry_csv);
    std::ofstream csv(dir_.str("odometry.csv"));
    csv << "time,vtrans,vrot\n";
    for (const OdometrySample& row : rows) {
      stamps_.push_back(stamp_at(100.0 + row.time));
      char line[128];
      std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g\n", stamps_.back().seconds(), row.vtrans,
                    row.vrot);
      csv << line;
      speeds_.push_back(row);
    }
  }

  test::TempDir dir_{"ratslam_ros2_interop"};
  DemoRoute route_;
  std::vector<std::string> images_;
  std::vector<Stamp> stamps_;
  std::vector<OdometrySample> speeds_;
};

TEST_F(Ros2InteropTest, CycloneNodePlaysTheRouteAndReceivesPoseViewTemplatesAndMarkers) {
  ASSERT_EQ(images_.size(), 40u);
  const test::CommandResult ref = test::run_cli(
      "run --preset demo --images " + route_.image_dir + " --odometry " + dir_.str("odometry.csv") +
          " --out " + dir_.str("ref") + " --no-plots --no-progress",
      dir_);
  ASSERT_EQ(ref.status, 0) << ref.err;

  test::CyclonePeer node(kDomain);
  const dds_entity_t image_writer =
      node.writer("/robot/camera/image", &sensor_msgs_msg_dds__Image__desc);
  const dds_entity_t odom_writer = node.writer("/robot/odom", &nav_msgs_msg_dds__Odometry__desc);
  const dds_entity_t pose_reader =
      node.reader("/robot/ratslam/pose", &geometry_msgs_msg_dds__PoseStamped__desc);
  const dds_entity_t vt_reader =
      node.reader("/robot/ratslam/view_template", &ratslam_msgs_msg_dds__ViewTemplate__desc);
  const dds_entity_t marker_reader =
      node.reader("/robot/ratslam/map_markers", &visualization_msgs_msg_dds__MarkerArray__desc);

  test::RatslamChild run({"run", "--preset", "demo", "--ros2", "--domain", std::to_string(kDomain),
                          "--topic-root", "robot", "--frames", "40", "--queue", "100", "--out",
                          dir_.str("live"), "--no-plots", "--no-progress"},
                         dir_.str("live_stderr.txt"));
  ASSERT_TRUE(test::CyclonePeer::wait_for_reader(image_writer, std::chrono::seconds(20)))
      << run.err();
  ASSERT_TRUE(test::CyclonePeer::wait_for_reader(odom_writer, std::chrono::seconds(20)));
  // Our readers must have matched the run's writers before the first pose is sent (volatile).
  for (int i = 0; i < 1000; ++i) {
    dds_subscription_matched_status_t a, b, c;
    dds_get_subscription_matched_status(pose_reader, &a);
    dds_get_subscription_matched_status(vt_reader, &b);
    dds_get_subscription_matched_status(marker_reader, &c);
    if (a.current_count > 0 && b.current_count > 0 && c.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Discovery is two-sided: the run's writers learn of our readers in the same exchange but not
  // at the same instant, and a volatile writer sends nothing to a reader it has not matched yet.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  std::vector<geometry_msgs_msg_dds__PoseStamped_> poses;
  std::vector<ratslam_msgs_msg_dds__ViewTemplate_> templates;
  std::size_t last_markers[3] = {0, 0, 0};
  std::string marker_ns[3];
  int marker_types[3] = {0, 0, 0};
  std::size_t marker_arrays = 0;
  auto take_all = [&] {
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    int n;
    while ((n = dds_take(pose_reader, samples, infos, 16, 16)) > 0) {
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data) {
          poses.push_back(*static_cast<geometry_msgs_msg_dds__PoseStamped_*>(samples[i]));
          poses.back().header.frame_id = nullptr;  // the loan's string goes with the loan
        }
      dds_return_loan(pose_reader, samples, n);
    }
    while ((n = dds_take(vt_reader, samples, infos, 16, 16)) > 0) {
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data) {
          auto vt = *static_cast<ratslam_msgs_msg_dds__ViewTemplate_*>(samples[i]);
          vt.header.frame_id = nullptr;  // the loan's string goes with the loan
          templates.push_back(vt);
        }
      dds_return_loan(vt_reader, samples, n);
    }
    while ((n = dds_take(marker_reader, samples, infos, 16, 16)) > 0) {
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto* array = static_cast<visualization_msgs_msg_dds__MarkerArray_*>(samples[i]);
        ++marker_arrays;
        ASSERT_EQ(array->markers._length, 3u);
        for (int m = 0; m < 3; ++m) {
          last_markers[m] = array->markers._buffer[m].points._length;
          marker_ns[m] = array->markers._buffer[m].ns;
          marker_types[m] = array->markers._buffer[m].type;
        }
      }
      dds_return_loan(marker_reader, samples, n);
    }
  };

  for (std::size_t k = 0; k < images_.size(); ++k) {
    nav_msgs_msg_dds__Odometry_ odom{};
    odom.header.stamp.sec = stamps_[k].sec;
    odom.header.stamp.nanosec = stamps_[k].nanosec;
    odom.header.frame_id = const_cast<char*>("odom");
    odom.child_frame_id = const_cast<char*>("base_link");
    odom.pose.pose.orientation.w = 1.0;
    odom.twist.twist.linear.x = speeds_[k].vtrans;
    odom.twist.twist.angular.z = speeds_[k].vrot;
    ASSERT_EQ(dds_write(odom_writer, &odom), DDS_RETCODE_OK);

    const cv::Mat image = read_image(images_[k]);
    sensor_msgs_msg_dds__Image_ msg{};
    msg.header.stamp.sec = stamps_[k].sec;
    msg.header.stamp.nanosec = stamps_[k].nanosec;
    msg.header.frame_id = const_cast<char*>("camera");
    msg.height = static_cast<std::uint32_t>(image.rows);
    msg.width = static_cast<std::uint32_t>(image.cols);
    msg.encoding = const_cast<char*>(image.channels() == 1 ? "mono8" : "bgr8");
    msg.step = static_cast<std::uint32_t>(image.cols * image.channels());
    msg.data._length = msg.data._maximum =
        static_cast<std::uint32_t>(image.total() * image.channels());
    msg.data._buffer = const_cast<std::uint8_t*>(image.ptr<std::uint8_t>());
    msg.data._release = false;
    ASSERT_EQ(dds_write(image_writer, &msg), DDS_RETCODE_OK);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    take_all();
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!run.exited() && std::chrono::steady_clock::now() < end) {
    take_all();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(run.wait(std::chrono::seconds(1)), 0) << run.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  take_all();

  // The run's files equal the run from the images, byte for byte.
  for (const char* file : {"frames.csv", "experiences.csv", "links.csv", "experience_map.json"})
    EXPECT_EQ(read_text(dir_.str("live/") + file), read_text(dir_.str("ref/") + file)) << file;
  const nlohmann::json summary = nlohmann::json::parse(read_text(dir_.str("live/summary.json")));
  EXPECT_EQ(summary["frames"], 40);
  EXPECT_EQ(summary["live_input"]["received_images"], 40);
  EXPECT_EQ(summary["live_input"]["dropped_frames"], 0);

  // Every frame's pose and view template, stamped with its image's stamp, with frames.csv's
  // values (columns: frame,time,template_id,template_new,...,map_x,map_y,map_th,action).
  const auto rows = csv_rows(dir_.str("ref/frames.csv"));
  auto missing = [&](const auto& received) {
    std::string list;
    for (std::size_t k = 0; k < stamps_.size(); ++k) {
      bool found = false;
      for (const auto& m : received)
        found = found || (m.header.stamp.sec == stamps_[k].sec &&
                          m.header.stamp.nanosec == stamps_[k].nanosec);
      if (!found) list += " " + std::to_string(k);
    }
    return "frames not received:" + list;
  };
  ASSERT_EQ(poses.size(), 40u) << missing(poses);
  ASSERT_EQ(templates.size(), 40u) << missing(templates);
  for (std::size_t k = 0; k < 40; ++k) {
    const auto& row = rows[k];
    const std::size_t n = row.size();
    EXPECT_EQ(poses[k].header.stamp.sec, stamps_[k].sec);
    EXPECT_EQ(poses[k].header.stamp.nanosec, stamps_[k].nanosec);
    EXPECT_DOUBLE_EQ(poses[k].pose.position.x, std::stod(row[n - 4])) << k;
    EXPECT_DOUBLE_EQ(poses[k].pose.position.y, std::stod(row[n - 3])) << k;
    const double th = std::stod(row[n - 2]);
    EXPECT_NEAR(poses[k].pose.orientation.z, std::sin(th / 2), 1e-12);
    EXPECT_NEAR(poses[k].pose.orientation.w, std::cos(th / 2), 1e-12);
    EXPECT_EQ(templates[k].current_id, std::stoul(row[2])) << k;
    EXPECT_EQ(templates[k].is_new, row[3] == "1") << k;
    EXPECT_EQ(templates[k].frame, k);
    EXPECT_TRUE(templates[k].matched);
  }
  // The last marker array is the final map: one point per experience, two per link.
  ASSERT_GT(marker_arrays, 0u);
  EXPECT_EQ(marker_ns[0], "experiences");
  EXPECT_EQ(marker_ns[1], "links");
  EXPECT_EQ(marker_ns[2], "loop_closures");
  EXPECT_EQ(marker_types[0], 7);  // SPHERE_LIST
  EXPECT_EQ(marker_types[1], 5);  // LINE_LIST
  EXPECT_EQ(last_markers[0], summary["experiences"].get<std::size_t>());
  EXPECT_EQ(last_markers[1] + last_markers[2], 2 * summary["links"].get<std::size_t>());
  EXPECT_EQ(last_markers[2], 2 * summary["loop_closures"].get<std::size_t>());
}

}  // namespace
}  // namespace ratslam
