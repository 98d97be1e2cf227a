// LiveViewWindow: the live view's window, shown with OpenCV's highgui (Debian's is built with
// Qt 5, which draws on an X display).
#pragma once

#include <stdexcept>
#include <string>

#include "live_view/live_view_display.hpp"

namespace ratslam::live_view {

//! Thrown when no window can be opened (no X display); what() says why.
class LiveViewUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class LiveViewWindow final : public LiveViewDisplay {
 public:
  //! Opens the window `title` at the screen's top-left corner, sized to its pictures, without
  //! highgui's tool and status bars. Throws LiveViewUnavailable when the X display named by
  //! DISPLAY cannot be opened: Qt would otherwise abort the process.
  explicit LiveViewWindow(std::string title = "ratslam");
  ~LiveViewWindow() override;
  LiveViewWindow(const LiveViewWindow&) = delete;
  LiveViewWindow& operator=(const LiveViewWindow&) = delete;

  //! imshow, then waitKey(1), which lets Qt paint the window and handle its events.
  void show(const cv::Mat& picture) override;
  bool is_open() const override;
  //! Handles the window's pending events for about `ms` milliseconds (at least 1).
  void pump(int ms) const;
  const std::string& title() const { return title_; }

 private:
  std::string title_;
  bool shown_ = false;
  mutable bool closed_ = false;
};

}  // namespace ratslam::live_view
