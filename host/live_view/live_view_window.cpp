#include "live_view/live_view_window.hpp"

#include <X11/Xlib.h>

#include <algorithm>
#include <cstdlib>
#include <opencv2/highgui.hpp>
#include <utility>

namespace ratslam::live_view {

namespace {

// Qt aborts the whole process when its X display cannot be opened, so ask Xlib first.
void require_display() {
  const char* name = std::getenv("DISPLAY");
  if (name == nullptr || *name == '\0')
    throw LiveViewUnavailable("--view needs an X display, and DISPLAY is not set");
  Display* display = XOpenDisplay(name);
  if (display == nullptr)
    throw LiveViewUnavailable(std::string("--view: cannot open the X display DISPLAY=") + name);
  XCloseDisplay(display);
}

}  // namespace

LiveViewWindow::LiveViewWindow(std::string title) : title_(std::move(title)) {
  require_display();
  cv::namedWindow(title_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  cv::moveWindow(title_, 0, 0);
}

LiveViewWindow::~LiveViewWindow() {
  try {
    if (!closed_) cv::destroyWindow(title_);
    cv::waitKey(1);  // lets Qt take the window down
  } catch (const cv::Exception&) {
    // Nothing left to close.
  }
}

void LiveViewWindow::show(const cv::Mat& picture) {
  if (!is_open()) return;  // imshow would open it again
  cv::imshow(title_, picture);
  shown_ = true;
  cv::waitKey(1);
}

bool LiveViewWindow::is_open() const {
  // Before the first picture the window exists but may not be mapped yet.
  if (closed_ || !shown_) return !closed_;
  try {
    closed_ = cv::getWindowProperty(title_, cv::WND_PROP_VISIBLE) < 1.0;
  } catch (const cv::Exception&) {
    closed_ = true;  // Qt's highgui throws once its last window is gone
  }
  return !closed_;
}

void LiveViewWindow::pump(int ms) const { cv::waitKey(std::max(ms, 1)); }

}  // namespace ratslam::live_view
