// Builds a RatSlamSystem from the "demo" preset and steps two synthetic frames, through the
// installed headers and libraries only.
#include <cstdio>
#include <opencv2/core.hpp>

#include "config/ini_config.hpp"
#include "slam/system.hpp"

int main() {
  ratslam::RatSlamSystem system(ratslam::preset_config("demo"));
  cv::Mat image(120, 320, CV_8UC3);
  cv::RNG rng(1);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  ratslam::Motion motion;  // first frame: dt = 0, no odometry step
  const ratslam::FrameResult first = system.step(image, ratslam::ChannelOrder::kBGR, motion);
  motion.vtrans = 1.0;
  motion.dt = 0.1;
  const ratslam::FrameResult second = system.step(image, ratslam::ChannelOrder::kBGR, motion);
  if (first.view.id != 0 || !first.view.is_new || second.frame != 1 ||
      system.experience_map().experiences().empty()) {
    std::printf("unexpected result: view %d, %zu experiences\n", first.view.id,
                system.experience_map().experiences().size());
    return 1;
  }
  std::printf("ratslam consumer ok: %zu templates, %zu experiences\n", system.view_cells().size(),
              system.experience_map().experiences().size());
  return 0;
}
