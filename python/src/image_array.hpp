// A NumPy image as the engine takes it: uint8, (H, W) grey or (H, W, 3) colour.
#pragma once

#include <pybind11/numpy.h>

#include <opencv2/core.hpp>

namespace ratslam::python {

//! A C-contiguous uint8 view of `image` (copied only if it is not contiguous already) and the
//! cv::Mat header over its pixels, valid while `keep_alive` lives. Throws TypeError for another
//! dtype and ValueError for another shape, naming what was given.
struct ImageView {
  pybind11::array_t<std::uint8_t, pybind11::array::c_style> keep_alive;
  cv::Mat mat;
};
ImageView image_view(const pybind11::array& image);

}  // namespace ratslam::python
