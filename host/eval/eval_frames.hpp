// The frames of an evaluation: image folders in order, each folder's images in natural order
// (numbers in names compared as numbers, so RTAB-Map's 1.jpg, 2.jpg, ..., 10.jpg keep their
// capture order), optionally perturbed on the fly.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "eval/ground_truth.hpp"
#include "eval/perturbation.hpp"
#include "io/frame_source.hpp"

namespace ratslam::eval {

struct EvalFrame {
  std::string path;
  FrameOrigin origin;
};

//! The images of every folder, folder by folder, natural order within a folder. Throws
//! InputError for a missing folder or one without images (png jpg jpeg bmp tif tiff ppm pgm).
std::vector<EvalFrame> list_eval_frames(const std::vector<std::string>& folders);

//! A FrameSource over `frames` (decoded as `ratslam run` decodes them) that applies
//! `perturbation` to every frame whose segment is >= first_perturbed_segment.
std::unique_ptr<FrameSource> open_eval_frames(std::vector<EvalFrame> frames,
                                              Perturbation perturbation = Perturbation(),
                                              std::size_t first_perturbed_segment = 0);

}  // namespace ratslam::eval
