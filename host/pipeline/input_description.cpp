#include "pipeline/input_description.hpp"

namespace ratslam {

std::string describe_input(const SequenceInput& input) {
  std::string text;
  if (!input.image_folders.empty()) {
    text = "images ";
    for (std::size_t i = 0; i < input.image_folders.size(); ++i)
      text += (i ? ", " : "") + input.image_folders[i];
  } else if (!input.video.empty()) {
    text = "video " + input.video;
  } else if (!input.image_list.empty()) {
    text = "image list " + input.image_list;
  } else if (!input.bag.empty()) {
    text = "bag " + input.bag;
  } else {
    if (!input.frame_source_name.empty()) return input.frame_source_name;  // motion included
    text = "frames from the caller";
  }
  if (!input.odometry_samples.empty())
    text += "; odometry " + input.odometry_samples_source;
  else if (!input.odometry_csv.empty())
    text += "; odometry " + input.odometry_csv;
  else if (!input.bag.empty() && !input.bag_visual_odometry)
    text += "; bag odometry";
  else
    text += "; visual odometry";
  return text;
}

}  // namespace ratslam
