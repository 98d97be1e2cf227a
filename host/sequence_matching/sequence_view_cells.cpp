// Sequence view cells: the frame store, the online search and the decision rule.
#include "sequence_matching/sequence_view_cells.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "sequence_matching/resident_ring.hpp"
#include "sequence_matching/sequence_state.hpp"
#include "sequence_matching/sequence_uniqueness.hpp"

namespace ratslam::sequence_matching {
namespace {

std::unique_ptr<engine::SequenceSearch> make_search(engine::ComputeBackend& backend,
                                                    const SequenceParams& params) {
  params.validate();
  if (!params.enabled())
    throw std::invalid_argument("SequenceViewCells: sequence.length must be > 0");
  return backend.create_sequence_search(params.search_params());
}

}  // namespace

SequenceViewCells::SequenceViewCells(std::unique_ptr<ViewCells> inner,
                                     std::unique_ptr<FrameDescriptorEncoder> encoder,
                                     const SequenceParams& params,
                                     std::shared_ptr<engine::ComputeBackend> backend)
    : inner_(std::move(inner)),
      encoder_(std::move(encoder)),
      params_(params),
      backend_(std::move(backend)),
      store_(encoder_->layout(), backend_),
      search_(make_search(*backend_, params_)) {
  if (!inner_) throw std::invalid_argument("SequenceViewCells: no front-end view cells");
}

SequenceDecision SequenceViewCells::search(const FrameDescriptor& d, std::size_t end_limit) {
  SequenceDecision decision;
  scores_.clear();
  const std::size_t n = store_.size();
  if (n == 0) return decision;  // the first frame has nothing to compare with
  column_.resize(n);
  store_.column(d, column_.data());
  search_->push_column(column_.data(), n);
  const std::size_t window = 2 * static_cast<std::size_t>(params_.enhancement_radius) + 1;
  if (search_->columns() < static_cast<std::size_t>(params_.length) || n < window || end_limit == 0)
    return decision;
  const engine::SequenceResult r = search_->search(0, end_limit, keep_scores_ ? &scores_ : nullptr);
  decision.searched = true;
  if (r.end < 0) return decision;
  decision.end = r.end;
  decision.score = r.score;
  const SequenceUniqueness u = sequence_uniqueness(r, params_.length);  // the shared rule
  decision.has_second = u.has_second;
  decision.uniqueness = u.value;
  decision.recognised = decision.recognised_at(params_.uniqueness_threshold);
  return decision;
}

ViewMatch SequenceViewCells::process(const cv::Mat& image, ChannelOrder order) {
  const FrameDescriptor d = encoder_->encode(image, order);
  const std::size_t t = store_.size();
  check_resident_ring(params_.length, t);  // this frame's column has t entries
  const std::size_t exclude = static_cast<std::size_t>(params_.exclude_recent);
  last_ = search(d, t > exclude ? t - exclude : 0);
  ViewMatch match;
  if (last_.recognised) {
    const auto j = static_cast<std::size_t>(last_.end);
    match.id = template_of_frame_[j];
    match.error = column_[j];
    match.relative_rad = store_.relative_rad(d, j);
    match.frame = last_.end;
    match.sequence = true;
    match.sequence_uniqueness = last_.uniqueness;
  } else {
    match = hold_back_single_frame_loop(inner_->process(image, order), t);
  }
  append_frame(d, match.id);
  return match;
}

ViewMatch SequenceViewCells::hold_back_single_frame_loop(const ViewMatch& match,
                                                         std::size_t t) const {
  if (params_.single_frame_loops || match.is_new || t == 0) return match;
  if (!closes_loop(last_active_, match.id, t, params_.exclude_recent)) return match;
  ViewMatch held = match;
  held.id = template_of_frame_[t - 1];
  held.frame = static_cast<long long>(t) - 1;
  return held;
}

ViewMatch SequenceViewCells::recognise(const cv::Mat& image, ChannelOrder order) {
  const FrameDescriptor d = encoder_->encode(image, order);
  check_resident_ring(params_.length, store_.size());
  if (!localising_) {  // the resident columns were the mapping run's: a new session starts
    search_->clear();
    localising_ = true;
  }
  last_ = search(d, store_.size());
  if (!last_.recognised) return inner_->recognise(image, order);
  const auto j = static_cast<std::size_t>(last_.end);
  ViewMatch match;
  match.id = template_of_frame_[j];
  match.error = column_[j];
  match.relative_rad = store_.relative_rad(d, j);
  match.frame = last_.end;
  match.sequence = true;
  match.sequence_uniqueness = last_.uniqueness;
  return match;
}

void SequenceViewCells::append_frame(const FrameDescriptor& d, int template_id) {
  store_.append(d);
  bytes_.insert(bytes_.end(), d.bytes.begin(), d.bytes.end());      // (one of the two is empty
  values_.insert(values_.end(), d.values.begin(), d.values.end());  // unless fused)
  if (template_id >= 0) {
    if (static_cast<std::size_t>(template_id) >= last_active_.size())
      last_active_.resize(static_cast<std::size_t>(template_id) + 1, -1);
    last_active_[static_cast<std::size_t>(template_id)] =
        static_cast<long long>(template_of_frame_.size());
  }
  template_of_frame_.push_back(template_id);
}

ViewCellsState SequenceViewCells::state(std::size_t first) const {
  ViewCellsState s = inner_->state(first);
  SequenceFrames frames;
  frames.bytes = bytes_;
  frames.values = values_;
  frames.template_of_frame = template_of_frame_;
  s.front_end = pack_sequence_state(s.front_end, frames, encoder_->layout());
  return s;
}

void SequenceViewCells::restore(const ViewCellsState& state) {
  SequenceFrames frames;
  ViewCellsState inner_state = state;
  inner_state.front_end = unpack_sequence_state(state.front_end, encoder_->layout(), &frames);
  inner_->restore(inner_state);
  // A fresh store and search: the descriptors go back to the backend, and the newest L - 1
  // columns are recomputed (a column of frame t holds its distances to frames 0 .. t-1, which do
  // not depend on frames stored later).
  store_ = DistanceColumnStore(encoder_->layout(), backend_);
  search_ = make_search(*backend_, params_);
  bytes_ = std::move(frames.bytes);
  values_ = std::move(frames.values);
  template_of_frame_ = std::move(frames.template_of_frame);
  const std::size_t n = template_of_frame_.size();
  last_active_.clear();
  for (std::size_t t = 0; t < n; ++t) {
    const auto id = static_cast<std::size_t>(template_of_frame_[t]);
    if (id >= last_active_.size()) last_active_.resize(id + 1, -1);
    last_active_[id] = static_cast<long long>(t);
  }
  if (n == 0) return;
  store_.append_frames(bytes_.data(), values_.data(), n);
  const std::size_t byte_size = encoder_->layout().byte_size();
  const std::size_t value_size = encoder_->layout().value_size();
  const std::size_t keep = static_cast<std::size_t>(params_.length) - 1;
  std::vector<float> full(n);
  for (std::size_t t = std::max<std::size_t>(1, n > keep ? n - keep : 0); t < n; ++t) {
    // A column of frame t is its distances to frames 0 .. t-1 only (the store holds all n).
    store_.columns(bytes_.data() + t * byte_size, values_.data() + t * value_size, 1, full.data(),
                   t);
    search_->push_column(full.data(), t);
  }
  last_ = SequenceDecision{};
  localising_ = false;
}

}  // namespace ratslam::sequence_matching
