#include "pipeline/map_store_sink.hpp"

#include <spdlog/spdlog.h>

#include "store/retrieval_index_file.hpp"

namespace ratslam {

MapStoreSink::MapStoreSink(store::MapStore& store, const MotionSource& motion,
                           std::size_t save_interval, cv::Size last_size, std::size_t last_segment,
                           const std::optional<NewSession>& new_session)
    : store_(store),
      motion_(motion),
      save_interval_(save_interval),
      size_(last_size),
      segment_(last_segment) {
  // Nothing is written yet: the session's row comes with the first save.
  if (new_session) store_.begin_session(new_session->input, new_session->started);
}

void MapStoreSink::check_first_frame(const Frame& frame) const {
  store_.check_same_image_size(frame.image.cols, frame.image.rows);
}

void MapStoreSink::add(const FrameEvent& event) {
  size_ = event.frame.image.size();
  segment_ = event.frame.segment;
  unsaved_.push_back({*event.mapped, std::filesystem::path(event.frame.name).filename().string()});
  if (unsaved_.size() >= save_interval_) save(event.system);
}

void MapStoreSink::finish(const RatSlamSystem& system, const std::filesystem::path&) {
  if (!unsaved_.empty()) save(system);
  // Beside the complete store: the sequence index, so that a restore need not rebuild it. The
  // store does not depend on it, so a failure here loses nothing saved.
  try {
    store::save_retrieval_index(store_.path(), system);
  } catch (const std::exception& e) {
    spdlog::warn("{}; a restore of {} rebuilds the sequence index instead", e.what(),
                 store_.path());
  }
}

void MapStoreSink::save(const RatSlamSystem& system) {
  store_.save(system, unsaved_,
              {size_.width, size_.height, segment_, motion_.visual(), motion_.visual_state()});
  unsaved_.clear();
}

}  // namespace ratslam
