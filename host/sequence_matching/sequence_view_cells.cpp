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
  if (params_.indexed()) make_indexed_search();
}

void SequenceViewCells::make_indexed_search() {
  indexed_ = std::make_unique<IndexedSequenceSearch>(encoder_->layout(), params_);
  // Where the backend keeps the descriptors on a device, the windows are searched there.
  if (engine::SadTemplateStore* sad = store_.sad_store())
    indexed_->search_on_device(
        backend_->create_window_sequence_search(*sad, params_.search_params()));
}

SequenceDecision SequenceViewCells::indexed_search(const FrameDescriptor& d,
                                                   std::size_t end_limit) {
  SequenceDecision decision;
  scores_.clear();
  const std::size_t n = store_.size();
  const IndexedSequenceSearch::Outcome found = indexed_->search(
      d, n, end_limit,
      [this](const std::uint8_t* query, const engine::StoreRange* ranges, std::size_t count,
             float* out) { store_.distances(query, ranges, count, out); },
      keep_scores_ ? &scores_ : nullptr);
  if (!found.searched) return decision;
  // Only the windows' distances are computed: the best end's is kept for the match error.
  if (found.result.end >= 0) indexed_distance_ = found.distance_at_end;
  return decide(found.result, params_.length);
}

SequenceDecision SequenceViewCells::decide(const engine::SequenceResult& r, int length) const {
  SequenceDecision decision;
  decision.searched = true;
  if (r.end < 0) return decision;
  decision.end = r.end;
  decision.score = r.score;
  const SequenceUniqueness u = sequence_uniqueness(r, length);  // the shared rule
  decision.has_second = u.has_second;
  decision.uniqueness = u.value;
  decision.recognised = decision.recognised_at(params_.uniqueness_threshold);
  return decision;
}

SequenceDecision SequenceViewCells::search(const FrameDescriptor& d, std::size_t end_limit) {
  if (indexed_) return indexed_search(d, end_limit);
  SequenceDecision decision;
  scores_.clear();
  const std::size_t n = store_.size();
  if (n == 0) return decision;      // the first frame has nothing to compare with
  store_.push_column(d, *search_);  // on the backend: the column stays where the frames are
  const std::size_t columns = search_->columns();  // this traversal's frames, at most L
  const std::size_t window = 2 * static_cast<std::size_t>(params_.enhancement_radius) + 1;
  if (n >= window && end_limit > 0) {
    if (columns == static_cast<std::size_t>(params_.length))
      decision =
          decide(search_->search(0, end_limit, keep_scores_ ? &scores_ : nullptr), params_.length);
    else if (params_.start_length > 0 && columns >= static_cast<std::size_t>(params_.start_length))
      decision = decide(search_start(d, columns, end_limit), static_cast<int>(columns));
  }
  remember_query(d, n);
  return decision;
}

void SequenceViewCells::remember_query(const FrameDescriptor& d, std::size_t against) {
  // Only a start search reads them, and only while the traversal has fewer than L columns: past
  // its first L - 2 frames nothing is kept (and nothing copied) until the columns are dropped.
  if (params_.start_length == 0 || params_.start_length >= params_.length ||
      search_->columns() + 1 >= static_cast<std::size_t>(params_.length))
    return;
  recent_queries_.emplace_back(d, against);
}

void SequenceViewCells::drop_columns() {
  search_->clear();
  recent_queries_.clear();
}

engine::SequenceResult SequenceViewCells::search_start(const FrameDescriptor& d, std::size_t c,
                                                       std::size_t end_limit) {
  // A search of c frames made for this frame alone: the traversal's (or session's) first c - 1
  // query frames' columns are made again as they were (each against the stored frames it was
  // compared with), then this one's. Only the first L - 1 frames of a traversal or session come
  // here, so the cost stays at its start.
  SequenceParams p = params_;
  p.length = static_cast<int>(c);
  p.start_length = 0;
  p.index_frames = 0;
  p.exclude_recent = std::max(p.exclude_recent, p.length);
  const std::unique_ptr<engine::SequenceSearch> start = make_search(*backend_, p);
  if (recent_queries_.size() < c - 1)
    throw std::logic_error("SequenceViewCells: the start search lacks its query frames");
  for (std::size_t k = recent_queries_.size() - (c - 1); k < recent_queries_.size(); ++k)
    store_.push_column(recent_queries_[k].first, *start, recent_queries_[k].second);
  store_.push_column(d, *start);
  return start->search(0, end_limit, keep_scores_ ? &scores_ : nullptr);
}

ViewMatch SequenceViewCells::process(const cv::Mat& image, ChannelOrder order) {
  const FrameDescriptor d = encoder_->encode(image, order);
  const std::size_t t = store_.size();
  if (!indexed_) check_resident_ring(params_.length, t);  // this frame's column has t entries
  const std::size_t exclude = static_cast<std::size_t>(params_.exclude_recent);
  last_ = search(d, t > exclude ? t - exclude : 0);
  candidates_.clear();
  ViewMatch match;
  if (hands_over(last_, traversal_start_)) {
    match = sequence_match(d);
  } else if (indexed_ && last_.searched && inner_->restricts_to_candidates()) {
    front_end_candidates(t, true);  // O(K * W + exclude_recent) templates, not every one
    match = hold_back_single_frame_loop(inner_->process_among(image, order, candidates_), t);
  } else {
    match = hold_back_single_frame_loop(inner_->process(image, order), t);
  }
  append_frame(d, match.id);
  return match;
}

void SequenceViewCells::front_end_candidates(std::size_t t, bool mapping) {
  candidates_.clear();
  for (const auto& [a, b] : indexed_->last_windows())
    candidates_.insert(candidates_.end(),
                       template_of_frame_.begin() + static_cast<std::ptrdiff_t>(a),
                       template_of_frame_.begin() + static_cast<std::ptrdiff_t>(b));
  const int cells = static_cast<int>(inner_->size());
  if (mapping) {
    const auto recent = static_cast<std::size_t>(params_.exclude_recent);
    candidates_.insert(
        candidates_.end(),
        template_of_frame_.begin() + static_cast<std::ptrdiff_t>(t > recent ? t - recent : 0),
        template_of_frame_.begin() + static_cast<std::ptrdiff_t>(t));
    for (int id = std::max(0, cells - params_.exclude_recent); id < cells; ++id)
      candidates_.push_back(id);
  } else if (last_recognised_ >= 0) {
    // No frame of a localising session is stored: the continuity is the cells around the last
    // one recognised.
    const int w = params_.index_window;
    for (int id = std::max(0, last_recognised_ - w);
         id <= std::min(cells - 1, last_recognised_ + w); ++id)
      candidates_.push_back(id);
  }
  std::sort(candidates_.begin(), candidates_.end());
  candidates_.erase(std::unique(candidates_.begin(), candidates_.end()), candidates_.end());
  // A frame that made no template (id -1) names no candidate.
  candidates_.erase(candidates_.begin(),
                    std::lower_bound(candidates_.begin(), candidates_.end(), 0));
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
  if (!indexed_) check_resident_ring(params_.length, store_.size());
  if (!localising_) {  // the resident columns were the mapping run's: a new session starts
    last_recognised_ = -1;
    drop_columns();
    if (indexed_) indexed_->start_session();
    localising_ = true;
  }
  last_ = search(d, store_.size());
  candidates_.clear();
  ViewMatch match;
  // Localising, every stored frame is the map's: another traversal than the query's.
  if (hands_over(last_, store_.size())) {
    match = sequence_match(d);
  } else if (indexed_ && last_.searched && inner_->restricts_to_candidates() &&
             params_.localises_among_candidates()) {
    front_end_candidates(store_.size(), false);
    match = inner_->recognise_among(image, order, candidates_);
  } else {
    match = inner_->recognise(image, order);
  }
  if (match.id >= 0) last_recognised_ = match.id;
  return match;
}

ViewMatch SequenceViewCells::sequence_match(const FrameDescriptor& d) {
  const auto j = static_cast<std::size_t>(last_.end);
  ViewMatch match;
  match.id = template_of_frame_[j];
  match.error = newest_distance(j);
  match.relative_rad = store_.relative_rad(d, j);
  match.frame = last_.end;
  match.sequence = true;
  match.sequence_uniqueness = last_.uniqueness;
  return match;
}

float SequenceViewCells::newest_distance(std::size_t j) const {
  if (indexed_) return indexed_distance_;  // j is the last search's best end
  float distance = 0.0f;
  search_->newest_distances(&j, 1, &distance);  // one entry back, not the column
  return distance;
}

void SequenceViewCells::append_frame(const FrameDescriptor& d, int template_id) {
  store_.append(d);
  if (indexed_) indexed_->store_last_query();
  if (template_id >= 0) {
    if (static_cast<std::size_t>(template_id) >= last_active_.size())
      last_active_.resize(static_cast<std::size_t>(template_id) + 1, -1);
    last_active_[static_cast<std::size_t>(template_id)] =
        static_cast<long long>(template_of_frame_.size());
  }
  template_of_frame_.push_back(template_id);
}

void SequenceViewCells::restore_index(const std::vector<std::uint8_t>& bytes,
                                      const std::vector<float>& values) {
  // The index vectors replayed from frame 0 (their running statistics only look back), then the
  // newest L - 1 frames as the queries they were: the graph and the windows come out as the
  // uninterrupted run had them.
  const std::size_t n = template_of_frame_.size();
  const std::size_t byte_size = encoder_->layout().byte_size();
  const std::size_t value_size = encoder_->layout().value_size();
  for (std::size_t t = 0; t < n; ++t)
    indexed_->replay_stored(bytes.data() + t * byte_size, values.data() + t * value_size);
  for (std::size_t t = first_resident_frame(n); t < n; ++t)
    indexed_->replay_query(bytes.data() + t * byte_size, values.data() + t * value_size, t);
}

ViewCellsState SequenceViewCells::state_since(std::size_t first, std::size_t first_frame) const {
  const std::size_t n = template_of_frame_.size();
  if (first_frame > n)
    throw std::invalid_argument("SequenceViewCells::state_since: frame " +
                                std::to_string(first_frame) + " of " + std::to_string(n));
  ViewCellsState s = inner_->state(first);
  SequenceFrames none;  // from format 4 the frames travel as rows (frames below)
  none.traversal_start = traversal_start_;
  s.front_end = pack_sequence_state(s.front_end, none, encoder_->layout());
  ViewCellsFrames& frames = s.frames;
  frames.first = first_frame;
  frames.descriptor_bytes = store_.descriptor_bytes();
  frames.descriptors.resize((n - first_frame) * frames.descriptor_bytes);
  store_.read(first_frame, n - first_frame, frames.descriptors.data());
  frames.templates.assign(template_of_frame_.begin() + static_cast<std::ptrdiff_t>(first_frame),
                          template_of_frame_.end());
  return s;
}

void SequenceViewCells::restore(const ViewCellsState& state) {
  // A version-3 store packed every frame into front_end; from version 4 they come in `frames`.
  SequenceFrames packed;
  ViewCellsState inner_state;  // field by field: not a copy of the frames
  inner_state.kind = state.kind;
  inner_state.first = state.first;
  inner_state.records = state.records;
  inner_state.annotations = state.annotations;
  inner_state.front_end = unpack_sequence_state(state.front_end, encoder_->layout(), &packed);
  const ViewCellsFrames& frames = state.frames;
  const std::size_t per_bytes = store_.descriptor_bytes();
  const std::size_t from_packed = packed.template_of_frame.size();
  if (frames.size() > 0 && (frames.first != from_packed || frames.descriptor_bytes != per_bytes ||
                            frames.descriptors.size() != frames.size() * per_bytes))
    throw std::invalid_argument(
        "sequence view cells state: frames from " + std::to_string(frames.first) + " of " +
        std::to_string(frames.descriptor_bytes) + "-byte descriptors (" +
        std::to_string(frames.descriptors.size()) + " bytes for " + std::to_string(frames.size()) +
        " frames) after " + std::to_string(from_packed) +
        " packed ones; this front end's descriptors have " + std::to_string(per_bytes) + " bytes");
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames.templates[i] < 0)
      throw std::invalid_argument("sequence view cells state: frame " +
                                  std::to_string(frames.first + i) + " has template " +
                                  std::to_string(frames.templates[i]));
  inner_->restore(inner_state);
  // A fresh store and search: the descriptors go to the backend (their only copy), and the
  // newest L - 1 columns are recomputed (a column of frame t holds its distances to frames
  // 0 .. t-1, which do not depend on frames stored later).
  store_ = DistanceColumnStore(encoder_->layout(), backend_);
  search_ = make_search(*backend_, params_);
  recent_queries_.clear();
  if (indexed_) make_indexed_search();
  template_of_frame_ = std::move(packed.template_of_frame);
  template_of_frame_.insert(template_of_frame_.end(), frames.templates.begin(),
                            frames.templates.end());
  const std::size_t n = template_of_frame_.size();
  last_active_.clear();
  for (std::size_t t = 0; t < n; ++t) {
    const auto id = static_cast<std::size_t>(template_of_frame_[t]);
    if (id >= last_active_.size()) last_active_.resize(id + 1, -1);
    last_active_[id] = static_cast<long long>(t);
  }
  last_ = SequenceDecision{};
  localising_ = false;
  if (packed.traversal_start > n)
    throw std::invalid_argument("sequence view cells state: traversal from frame " +
                                std::to_string(packed.traversal_start) + " of " +
                                std::to_string(n));
  traversal_start_ = static_cast<std::size_t>(packed.traversal_start);
  if (n == 0) return;
  // Every frame's descriptor, bytes and floats apart (a fused layout has both): the packed
  // record's frames, then the rows', each row its bytes followed by its floats in host order.
  const std::size_t byte_size = encoder_->layout().byte_size();
  const std::size_t value_size = encoder_->layout().value_size();
  std::vector<std::uint8_t> bytes = std::move(packed.bytes);
  std::vector<float> values = std::move(packed.values);
  bytes.reserve(n * byte_size);
  values.reserve(n * value_size);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::uint8_t* row = frames.descriptors.data() + i * per_bytes;
    bytes.insert(bytes.end(), row, row + byte_size);
    const std::size_t at = values.size();
    values.resize(at + value_size);
    if (value_size > 0)
      std::memcpy(values.data() + at, row + byte_size, value_size * sizeof(float));
  }
  if (bytes.size() != n * byte_size || values.size() != n * value_size)
    throw std::invalid_argument(
        "sequence view cells state: the packed frames' descriptors do not "
        "fit this front end's layout");
  store_.append_frames(bytes.data(), values.data(), n);
  if (indexed_) {
    restore_index(bytes, values);
    return;
  }
  FrameDescriptor frame;
  for (std::size_t t = first_resident_frame(n); t < n; ++t) {
    // A column of frame t is its distances to frames 0 .. t-1 only (the store holds all n).
    frame.bytes.assign(bytes.begin() + static_cast<std::ptrdiff_t>(t * byte_size),
                       bytes.begin() + static_cast<std::ptrdiff_t>((t + 1) * byte_size));
    frame.values.assign(values.begin() + static_cast<std::ptrdiff_t>(t * value_size),
                        values.begin() + static_cast<std::ptrdiff_t>((t + 1) * value_size));
    store_.push_column(frame, *search_, t);
    remember_query(frame, t);
  }
}

std::size_t SequenceViewCells::first_resident_frame(std::size_t n) const {
  // The newest L - 1 frames (frame 0 brings no column), of the current traversal only: no
  // sequence spans a begin_traversal().
  const std::size_t keep = static_cast<std::size_t>(params_.length) - 1;
  return std::max({std::size_t{1}, n > keep ? n - keep : 0, traversal_start_});
}

void SequenceViewCells::begin_traversal() {
  drop_columns();
  if (indexed_) indexed_->begin_traversal();
  traversal_start_ = store_.size();
  last_ = SequenceDecision{};
  last_recognised_ = -1;  // a localised frame before the seam says nothing of the next
}

}  // namespace ratslam::sequence_matching
