// MapStoreSink: saves the run into its map store (host/store, docs/map-store.md) every
// `save_interval` frames, one transaction each, and the rest after the last frame, so that a
// crash loses at most one interval and `--resume` continues from the last save.
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/frame_sink.hpp"
#include "pipeline/motion_source.hpp"
#include "store/map_store.hpp"

namespace ratslam {

class MapStoreSink final : public FrameSink {
 public:
  //! A session this run adds to a saved map (`--extend`): what it runs on (pipeline/
  //! input_description.hpp) and when it started (store::utc_timestamp_now).
  struct NewSession {
    std::string input, started;
  };

  //! store and motion must outlive the sink; save_interval >= 1 (RunOptions checks it before
  //! the store is made). last_size / last_segment: the image size and
  //! traversal of the last frame already in the store (resume), recorded again if no frame
  //! follows. new_session: the frames saved from here on are a new session of the store (the
  //! caller has restored the system into it and called RatSlamSystem::begin_session).
  MapStoreSink(store::MapStore& store, const MotionSource& motion, std::size_t save_interval,
               cv::Size last_size = {}, std::size_t last_segment = 0,
               const std::optional<NewSession>& new_session = std::nullopt);
  //! A new session's first frame, before the system sees it: throws MapStoreError unless it has
  //! the size of the store's images (store::MapStore::check_same_image_size).
  void check_first_frame(const Frame& frame) const;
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
