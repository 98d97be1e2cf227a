// FirstFrameCheck: a frame source whose first frame is handed to a check before the frame loop
// sees it, so that an input which does not fit (`run --extend` with images of another size than
// the map's) is refused before the system or any output touches it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "io/frame_source.hpp"

namespace ratslam {

class FirstFrameCheck final : public FrameSource {
 public:
  //! `check` throws to refuse the input.
  FirstFrameCheck(std::unique_ptr<FrameSource> inner, std::function<void(const Frame&)> check)
      : inner_(std::move(inner)), check_(std::move(check)) {}
  bool next(Frame& frame) override {
    if (!inner_->next(frame)) return false;
    if (!checked_) {
      checked_ = true;
      check_(frame);
    }
    return true;
  }
  long long size() const override { return inner_->size(); }
  const FrameOdometry* odometry() const override { return inner_->odometry(); }
  std::string report() const override { return inner_->report(); }
  bool live() const override { return inner_->live(); }
  void number_from(std::size_t first_index) override { inner_->number_from(first_index); }
  std::map<std::string, std::size_t> live_counts() const override { return inner_->live_counts(); }

 private:
  std::unique_ptr<FrameSource> inner_;
  std::function<void(const Frame&)> check_;
  bool checked_ = false;
};

}  // namespace ratslam
