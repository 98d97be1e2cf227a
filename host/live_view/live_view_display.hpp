// LiveViewDisplay: where the live view's pictures go. The window (live_view_window.hpp) is the
// real one; tests give the sink one that keeps the pictures.
#pragma once

#include <opencv2/core.hpp>

namespace ratslam::live_view {

class LiveViewDisplay {
 public:
  virtual ~LiveViewDisplay() = default;
  //! Shows one picture (8-bit BGR) in place of the last.
  virtual void show(const cv::Mat& picture) = 0;
  //! False once the user has closed it: the sink then stops drawing (the run goes on).
  virtual bool is_open() const = 0;
};

}  // namespace ratslam::live_view
