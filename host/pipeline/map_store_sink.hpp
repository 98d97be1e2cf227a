// MapStoreSink: saves the run into its map store (host/store, docs/map-store.md) every
// `save_interval` frames, one transaction each, and the rest after the last frame, so that a
// crash loses at most one interval and `--resume` continues from the last save.
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <vector>

#include "pipeline/frame_sink.hpp"
#include "pipeline/motion_source.hpp"
#include "store/map_store.hpp"

namespace ratslam {

class MapStoreSink final : public FrameSink {
 public:
  //! store and motion must outlive the sink; save_interval >= 1 (RunOptions checks it before
  //! the store is made). last_size / last_segment: the image size and
  //! traversal of the last frame already in the store (resume), recorded again if no frame
  //! follows.
  MapStoreSink(store::MapStore& store, const MotionSource& motion, std::size_t save_interval,
               cv::Size last_size = {}, std::size_t last_segment = 0);
  void add(const FrameEvent& event) override;
  void finish(const RatSlamSystem& system, const std::filesystem::path& out) override;

 private:
  void save(const RatSlamSystem& system);

  store::MapStore& store_;
  const MotionSource& motion_;
  std::size_t save_interval_;
  cv::Size size_;
  std::size_t segment_;
  std::vector<store::StoredFrame> unsaved_;
};

}  // namespace ratslam
