// The frame-input options `ratslam run` and `ratslam localise` share: --images (repeatable),
// --video, --image-list, at most one of them.
#pragma once

#include <CLI/CLI.hpp>

#include "pipeline/sequence_runner.hpp"

namespace ratslam::cli {

struct SequenceInputOptions {
  CLI::Option* images;
  CLI::Option* video;
  CLI::Option* image_list;

  //! Makes `other` (e.g. --bag) exclusive with all three.
  void exclude(CLI::Option* other) const {
    images->excludes(other);
    video->excludes(other);
    image_list->excludes(other);
  }
};

inline SequenceInputOptions add_sequence_input_options(CLI::App* command, SequenceInput& input) {
  SequenceInputOptions options{
      command->add_option("--images", input.image_folders,
                          "image folder (repeat: several folders are one stream, in order)"),
      command->add_option("--video", input.video, "video file"),
      command->add_option("--image-list", input.image_list,
                          "text file with one image path per line")};
  options.images->excludes(options.video)->excludes(options.image_list);
  options.video->excludes(options.image_list);
  return options;
}

}  // namespace ratslam::cli
