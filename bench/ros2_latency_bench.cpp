// The live path of `ratslam run --ros2` on loopback (docs/ros2.md, "Latency and load"): a
// publisher (Fast DDS, in this process) plays the demo route's images and odometry at a given
// rate to a `ratslam run --ros2` child process and receives its poses. Reports
//   - image published -> pose received, p50 / p90 (ms), against the run's mean processing time
//     per frame (summary.json's seconds / frames): the difference is what the live path adds;
//   - frames dropped (summary.json's live_input.dropped_frames) at that rate;
//   - the child's resident memory (VmRSS) after the first tenth and at the end of the frames.
// Not a Google Benchmark: one run per rate given on the command line.
//   ros2_latency_bench <ratslam> <rate Hz> <frames> [queue] [domain]
#include <sys/types.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/frame_source.hpp"
#include "io/odometry_csv.hpp"
#include "ros2/dds_node.hpp"
#include "ros2/ros2_messages.hpp"
#include "support/cdr_writer.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

#define RATSLAM_CLI_PATH g_cli
static const char* g_cli = nullptr;
#include "ros2/ratslam_child.hpp"

namespace {

using namespace ratslam;
using Clock = std::chrono::steady_clock;

long rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

// The stamp of a PoseStamped payload (little-endian CDR: header after the 4-byte encapsulation).
std::pair<std::int32_t, std::uint32_t> pose_stamp(const std::vector<std::uint8_t>& b) {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  if (b.size() >= 12) {
    std::memcpy(&sec, b.data() + 4, 4);
    std::memcpy(&nanosec, b.data() + 8, 4);
  }
  return {sec, nanosec};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s <ratslam> <rate Hz> <frames> [queue] [domain]\n", argv[0]);
    return 2;
  }
  g_cli = argv[1];
  const double rate = std::atof(argv[2]);
  const int frames = std::atoi(argv[3]);
  const std::string queue = argc > 4 ? argv[4] : "1";
  const int domain = argc > 5 ? std::atoi(argv[5]) : 41;
  setenv("ROS_LOCALHOST_ONLY", "1", 1);

  test::TempDir dir("ratslam_ros2_bench");
  DemoRouteParams params;
  params.laps = 2;
  const DemoRoute route = generate_demo_route(params, dir.str("route"));
  const std::vector<std::string> files = list_image_folder(route.image_dir);
  std::vector<cv::Mat> images;
  for (const std::string& f : files) images.push_back(read_image(f));
  const std::vector<OdometrySample> speeds = load_odometry_csv(route.odometry_csv);

  // The frame's own processing time: the same route as a recorded run (summary.json's frames/s).
  double recorded_ms = 0.0;
  {
    test::RatslamChild recorded(
        {"run", "--preset", "demo", "--images", route.image_dir, "--odometry", route.odometry_csv,
         "--out", dir.str("recorded"), "--no-plots", "--no-progress"},
        dir.str("recorded_stderr.txt"));
    if (recorded.wait(std::chrono::seconds(120)) != 0) return 1;
    std::ifstream in(dir.str("recorded/summary.json"));
    recorded_ms = 1000.0 / nlohmann::json::parse(in)["frames_per_second"].get<double>();
  }

  ros2::DdsNodeOptions options;
  options.domain = domain;
  options.localhost_only = true;
  options.name = "latency_bench";
  ros2::DdsNode node(options);
  ros2::DdsNode::Writer& image_writer =
      node.advertise("/camera/image", ros2::kImageDdsType, 64 * 1024);
  ros2::DdsNode::Writer& odom_writer = node.advertise("/odom", ros2::kOdometryDdsType, 1024);
  std::mutex mutex;
  std::map<std::pair<std::int32_t, std::uint32_t>, Clock::time_point> sent, received;
  node.subscribe("/ratslam/pose", ros2::kPoseStampedDdsType, false,
                 [&](const std::vector<std::uint8_t>& bytes) {
                   const auto now = Clock::now();
                   std::lock_guard<std::mutex> lock(mutex);
                   received.emplace(pose_stamp(bytes), now);
                 });

  test::RatslamChild run(
      {"run", "--preset", "demo", "--ros2", "--domain", std::to_string(domain), "--topic-root", "/",
       "--frames", "0", "--queue", queue, "--out", dir.str("out"), "--no-plots", "--no-progress"},
      dir.str("stderr.txt"));
  while (node.matched_readers("/camera/image") == 0 || node.matched_readers("/odom") == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));

  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  long rss_early = 0;
  auto next = Clock::now();
  const double dt = rate > 0 ? 1.0 / rate : 0.001;  // stamps 1 ms apart when unpaced
  for (int k = 0; k < frames; ++k) {
    const std::size_t i = static_cast<std::size_t>(k) % images.size();
    const double t = 100.0 + k * dt;
    RosOdometry odom;
    odom.header = test::ros2_stamped(t, "odom");
    odom.linear.x = speeds[i].vtrans;
    odom.angular.z = speeds[i].vrot;
    odom_writer.write(test::cdr_odometry(odom));
    RosImage msg;
    msg.header = test::ros2_stamped(t);
    msg.width = static_cast<std::uint32_t>(images[i].cols);
    msg.height = static_cast<std::uint32_t>(images[i].rows);
    msg.encoding = images[i].channels() == 1 ? "mono8" : "bgr8";
    msg.step = static_cast<std::uint32_t>(images[i].cols * images[i].channels());
    msg.data.assign(images[i].data, images[i].data + images[i].total() * images[i].channels());
    const std::vector<std::uint8_t> bytes = test::cdr_image(msg);
    {
      std::lock_guard<std::mutex> lock(mutex);
      sent.emplace(std::make_pair(msg.header.stamp.sec, msg.header.stamp.nanosec), Clock::now());
    }
    image_writer.write(bytes);
    if (k == frames / 10) rss_early = rss_kib(run.pid());
    if (rate > 0) {
      next += period;
      std::this_thread::sleep_until(next);
    }
  }
  const long rss_end = rss_kib(run.pid());
  // One more odometry message so that the last image is covered, then let the run finish.
  RosOdometry last;
  last.header = test::ros2_stamped(100.0 + frames * dt, "odom");
  odom_writer.write(test::cdr_odometry(last));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  run.terminate();
  const int status = run.wait(std::chrono::seconds(60));
  if (status != 0) {
    std::fprintf(stderr, "ratslam exited with %d:\n%s\n", status, run.err().c_str());
    return 1;
  }
  std::ifstream summary_file(dir.str("out/summary.json"));
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  const double per_frame_ms = recorded_ms;
  std::vector<double> latencies;
  for (const auto& [stamp, when] : received)
    if (auto it = sent.find(stamp); it != sent.end())
      latencies.push_back(std::chrono::duration<double, std::milli>(when - it->second).count());
  std::sort(latencies.begin(), latencies.end());
  const auto pct = [&](double p) {
    return latencies.empty() ? 0.0
                             : latencies[static_cast<std::size_t>(p * (latencies.size() - 1))];
  };
  std::printf(
      "rate %.1f Hz, %d frames sent, queue %s: %zu poses received, processed %d, dropped %d; "
      "latency p50 %.2f ms p90 %.2f ms; processing %.2f ms/frame (recorded run; p50 - "
      "processing %.2f ms); received %d, processed + dropped %d; "
      "child VmRSS %ld KiB after %d frames, %ld KiB after %d\n",
      rate, frames, queue.c_str(), latencies.size(),
      summary["live_input"]["processed_frames"].get<int>(),
      summary["live_input"]["dropped_frames"].get<int>(), pct(0.5), pct(0.9), per_frame_ms,
      pct(0.5) - per_frame_ms, summary["live_input"]["received_images"].get<int>(),
      summary["live_input"]["processed_frames"].get<int>() +
          summary["live_input"]["dropped_frames"].get<int>(),
      rss_early, frames / 10, rss_end, frames);
  return 0;
}
