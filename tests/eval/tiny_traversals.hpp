// A tiny generated two-traversal dataset with known ground truth: `places` random block
// textures, saved once as traversal "lap_a" and again, with small noise, as "lap_b", plus the
// Gardens Point style correspondence CSV. Different places differ by a mean |diff| of about 0.3,
// a place and its repeat by under 0.02, so any threshold between gives precision = recall = 1.
#pragma once

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "config/system_config.hpp"

namespace ratslam::test {

struct TinyTraversals {
  std::string lap_a, lap_b, ground_truth;
};

inline TinyTraversals make_tiny_traversals(const std::filesystem::path& root, int places = 12) {
  namespace fs = std::filesystem;
  TinyTraversals t{(root / "lap_a").string(), (root / "lap_b").string(),
                   (root / "ground_truth.csv").string()};
  fs::create_directories(t.lap_a);
  fs::create_directories(t.lap_b);
  std::ofstream gt(t.ground_truth);
  gt << "index,lap_a,lap_b\n";
  cv::RNG rng(12345);
  for (int p = 0; p < places; ++p) {
    cv::Mat blocks(4, 8, CV_8UC1);
    rng.fill(blocks, cv::RNG::UNIFORM, 0, 256);
    cv::Mat image;
    cv::resize(blocks, image, cv::Size(64, 32), 0, 0, cv::INTER_NEAREST);
    cv::Mat noise(image.size(), CV_16SC1), repeat;
    rng.fill(noise, cv::RNG::UNIFORM, -3, 4);
    image.convertTo(repeat, CV_16SC1);
    repeat += noise;
    repeat.convertTo(repeat, CV_8UC1);
    const std::string name = "img" + std::to_string(p) + ".png";  // natural order matters
    cv::imwrite((fs::path(t.lap_a) / name).string(), image);
    cv::imwrite((fs::path(t.lap_b) / name).string(), repeat);
    gt << p << ",lap_a/" << name << ",lap_b/" << name << "\n";
  }
  return t;
}

//! Raw front end settings for the tiny images: 16x8 templates, no crop, no normalisation.
inline SystemConfig tiny_config() {
  SystemConfig c;
  c.view.template_x_size = 16;
  c.view.template_y_size = 8;
  c.view.vt_shift_match = 1;
  c.view.vt_step_match = 1;
  c.view.vt_match_threshold = 0.1;
  return c;
}

}  // namespace ratslam::test
