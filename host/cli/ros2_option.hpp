// --ros2 and its options, shared by `run` and `localise`: the input live from ROS 2 topics and
// the results published as ROS 2 topics, over Fast DDS (host/ros2/, docs/ros2.md).
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "pipeline/sequence_runner.hpp"
#include "ros2/dds_node.hpp"
#include "ros2/ros2_frame_source.hpp"
#include "ros2/ros2_topic_sink.hpp"
#include "ros2/stop_signal.hpp"

namespace ratslam::cli {

struct Ros2Arguments {
  bool enabled = false;  //!< --ros2
  int domain = -1;       //!< --domain; -1: ROS_DOMAIN_ID, else 0
  ros2::Ros2InputOptions input;
};

//! Adds --ros2, --domain, --queue, --frames and --best-effort; returns --ros2.
inline CLI::Option* add_ros2_options(CLI::App* command, Ros2Arguments& args) {
  CLI::Option* ros2 = command->add_flag(
      "--ros2", args.enabled,
      "live input from ROS 2 topics (<topic root>/camera/image[/compressed], <topic root>/odom) "
      "and the results published under /<topic root>/ratslam/ (docs/ros2.md); runs until "
      "SIGINT/SIGTERM or --frames");
  command
      ->add_option("--domain", args.domain,
                   "with --ros2: DDS domain (default: ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232))
      ->needs(ros2);
  command
      ->add_option("--queue", args.input.queue,
                   "with --ros2: frames that may wait to be processed; when full the oldest "
                   "waiting one is dropped (the newest frame wins) and counted")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}))
      ->capture_default_str()
      ->needs(ros2);
  command
      ->add_option("--frames", args.input.frames,
                   "with --ros2: stop after this many frames (0: at SIGINT/SIGTERM)")
      ->capture_default_str()
      ->needs(ros2);
  command
      ->add_flag("--best-effort", args.input.best_effort,
                 "with --ros2: subscribe best effort (also matches publishers with ROS 2's "
                 "sensor-data QoS; default reliable, ROS 2's default QoS)")
      ->needs(ros2);
  return ros2;
}

//! The DDS node of one run, shared by its frame source and its topic sink.
struct Ros2Run {
  std::shared_ptr<ros2::DdsNode> node;
  ros2::Ros2FrameSource* source = nullptr;
};

//! Points `input` at the live topics under `topic_root` and returns the topic sink's factory.
inline std::function<std::unique_ptr<FrameSink>()> use_ros2(const Ros2Arguments& args,
                                                            const std::string& topic_root,
                                                            bool visual_odometry,
                                                            SequenceInput& input) {
  ros2::DdsNodeOptions node;
  node.domain = args.domain;
  if (node.domain < 0) {
    const char* env = std::getenv("ROS_DOMAIN_ID");
    node.domain = env && *env ? std::atoi(env) : 0;
    if (node.domain < 0 || node.domain > 232)
      throw std::invalid_argument("ROS_DOMAIN_ID " + std::string(env) + " is not in 0..232");
  }
  const char* localhost = std::getenv("ROS_LOCALHOST_ONLY");
  node.localhost_only = localhost && std::string(localhost) == "1";
  ros2::Ros2InputOptions options = args.input;
  options.topic_root = topic_root;
  options.visual_odometry = visual_odometry;
  auto run = std::make_shared<Ros2Run>();
  input.frame_source = [run, node, options]() -> std::unique_ptr<FrameSource> {
    ros2::install_stop_signals();
    if (!run->node) run->node = std::make_shared<ros2::DdsNode>(node);
    auto source = std::make_unique<ros2::Ros2FrameSource>(run->node, options);
    run->source = source.get();
    return source;
  };
  input.frame_source_name = "ROS 2 topics under '" + topic_root + "' (domain " +
                            std::to_string(node.domain) + "); " +
                            (visual_odometry ? "visual odometry" : "odometry topic");
  return [run, topic_root]() -> std::unique_ptr<FrameSink> {
    return std::make_unique<ros2::Ros2TopicSink>(run->node, topic_root,
                                                 [run] { return run->source->stamp(); });
  };
}

}  // namespace ratslam::cli
