// Indexed sequence search (indexed_sequence_search.hpp): retrieval, windows, their distances,
// the reference's enhancement over each window's reach, the line scores, best and second.
#include "sequence_matching/indexed_sequence_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "sequence_matching/column_enhancement.hpp"
#include "sequence_matching/descriptor_distance.hpp"

namespace ratslam::sequence_matching {
namespace {

IndexVectorParams vector_params(const SequenceParams& params) {
  IndexVectorParams v;
  v.cell = params.index_cell;
  v.zscore_frames = params.index_zscore_frames;
  v.unit = true;  // compared by cosine distance (sequence_index.hpp)
  return v;
}

const DescriptorLayout& not_fused(const DescriptorLayout& layout) {
  if (layout.fused())
    throw std::invalid_argument(
        "sequence.search = indexed: not for a fused front end (raw+gist: its column is z-scored "
        "over every stored frame, which a windowed search does not see)");
  return layout;
}

}  // namespace

engine::SequenceResult best_and_second(const std::vector<std::pair<std::size_t, float>>& scores,
                                       int radius) {
  engine::SequenceResult r;
  for (const auto& [j, score] : scores)  // ends ascending: ties go to the lowest end
    if (score < r.score) {
      r.score = score;
      r.end = static_cast<std::int64_t>(j);
    }
  if (r.end < 0) return r;
  for (const auto& [j, score] : scores) {
    const long long gap = static_cast<long long>(j) - r.end;
    if (std::abs(gap) > radius && score < r.second_score) {
      r.second_score = score;
      r.second_end = static_cast<std::int64_t>(j);
    }
  }
  return r;
}

IndexedSequenceSearch::IndexedSequenceSearch(const DescriptorLayout& layout,
                                             const SequenceParams& params)
    : layout_(not_fused(layout)),
      params_(params),
      descriptor_bytes_(layout.size() * (layout.bytes ? 1 : sizeof(float))),
      offsets_(params.search_params().line_offsets()),
      stored_maker_(layout, vector_params(params)),
      session_maker_(layout, vector_params(params)),
      index_(stored_maker_.dimension(), params.frames_per_index_vector()),
      enhanced_(static_cast<std::size_t>(params.length)),
      enhanced_first_(static_cast<std::size_t>(params.length)) {
  const auto length = static_cast<std::size_t>(params.length);
  const std::size_t speeds = offsets_.size() / length;
  column_min_offset_.assign(length, std::numeric_limits<long long>::max());
  column_max_offset_.assign(length, std::numeric_limits<long long>::min());
  for (std::size_t k = 0; k < length; ++k)
    for (std::size_t s = 0; s < speeds; ++s) {
      column_min_offset_[k] = std::min<long long>(column_min_offset_[k], offsets_[s * length + k]);
      column_max_offset_[k] = std::max<long long>(column_max_offset_[k], offsets_[s * length + k]);
    }
}

void IndexedSequenceSearch::search_on_device(std::unique_ptr<engine::WindowSequenceSearch> device) {
  if (!queries_.empty())
    throw std::logic_error("IndexedSequenceSearch::search_on_device: after queries were pushed");
  if (device && !layout_.bytes)
    throw std::invalid_argument("IndexedSequenceSearch::search_on_device: not an 8-bit layout");
  device_ = std::move(device);
}

void IndexedSequenceSearch::replay_stored(const std::uint8_t* bytes, const float* values) {
  replayed_.push_back(stored_maker_.next(bytes, values));
  if (replayed_.size() > static_cast<std::size_t>(params_.length)) replayed_.pop_front();
  index_.add_frame(replayed_.back());
}

void IndexedSequenceSearch::push_query(const std::uint8_t* bytes, const float* values,
                                       std::size_t n) {
  QueryFrame frame;
  frame.descriptor.resize(descriptor_bytes_);
  std::memcpy(frame.descriptor.data(),
              layout_.bytes ? static_cast<const void*>(bytes) : static_cast<const void*>(values),
              descriptor_bytes_);
  frame.length = n;
  queries_.push_front(std::move(frame));
  if (queries_.size() > static_cast<std::size_t>(params_.length)) queries_.pop_back();
  index_.push_query(last_vector_);
  if (device_) device_->push_query(bytes, n);
}

void IndexedSequenceSearch::replay_query(const std::uint8_t* bytes, const float* values,
                                         std::size_t t) {
  const std::size_t stored = index_.frames_stored();
  if (t >= stored || stored - t > replayed_.size())
    throw std::invalid_argument("IndexedSequenceSearch::replay_query: frame " + std::to_string(t) +
                                " is not among the newest replayed frames");
  last_vector_ = replayed_[replayed_.size() - (stored - t)];
  push_query(bytes, values, t);
}

void IndexedSequenceSearch::store_last_query() { index_.add_frame(last_vector_); }

void IndexedSequenceSearch::begin_traversal() {
  queries_.clear();
  if (device_) device_->clear();
  index_.clear_queries();
}

void IndexedSequenceSearch::start_session() {
  queries_.clear();
  if (device_) device_->clear();
  index_.clear_queries();
  session_maker_.reset();
  in_session_ = true;
}

std::vector<std::pair<std::size_t, std::size_t>> IndexedSequenceSearch::windows(
    std::size_t end_limit, std::size_t* candidates) {
  index_.make_retrievable(end_limit);
  const auto k = static_cast<std::size_t>(params_.index_candidates);
  // Search breadth 2K (at least 64): at breadth K, Nordland's best F1 fell from 0.932 to 0.898
  // (docs/results.md), the graph then missing true neighbours.
  std::vector<std::size_t> found = index_.nearest(k, std::max<std::size_t>(2 * k, 64));
  *candidates = found.size();
  std::sort(found.begin(), found.end());
  const auto w = static_cast<std::size_t>(params_.index_window);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t c : found) {
    const std::size_t a = c > w ? c - w : 0, b = std::min(end_limit, c + w + 1);
    if (a >= b) continue;
    if (!out.empty() && a <= out.back().second)
      out.back().second = std::max(out.back().second, b);
    else
      out.emplace_back(a, b);
  }
  return out;
}

IndexedSequenceSearch::ColumnReach IndexedSequenceSearch::reach(std::size_t a, std::size_t b,
                                                                std::size_t k) const {
  const auto n = static_cast<long long>(queries_[k].length);
  const auto radius = static_cast<long long>(params_.enhancement_radius);
  ColumnReach r;
  r.lo = std::max(0LL, static_cast<long long>(a) - column_max_offset_[k]);
  r.hi = std::min(n - 1, static_cast<long long>(b) - 1 - column_min_offset_[k]);
  r.raw_lo = std::max(0LL, r.lo - radius);
  r.raw_hi = std::min(n - 1, r.hi + radius);
  return r;
}

void IndexedSequenceSearch::fill_distances(
    const std::vector<std::pair<std::size_t, std::size_t>>& windows,
    const StoredDistances& distances) {
  for (std::size_t k = 0; k < queries_.size(); ++k) {
    QueryFrame& q = queries_[k];
    missing_.clear();
    long long scanned = -1;  // the windows ascend, so their reaches do: each entry looked at once
    for (const auto& [a, b] : windows) {
      const ColumnReach r = reach(a, b, k);
      if (r.lo > r.hi) continue;
      for (long long i = std::max(r.raw_lo, scanned + 1); i <= r.raw_hi; ++i) {
        if (q.distance.has(static_cast<std::size_t>(i))) continue;
        const auto at = static_cast<std::size_t>(i);
        if (!missing_.empty() && missing_.back().first + missing_.back().count == at)
          ++missing_.back().count;
        else
          missing_.push_back({at, 1});
      }
      scanned = std::max(scanned, r.raw_hi);
    }
    if (missing_.empty()) continue;
    std::size_t total = 0;
    for (const engine::StoreRange& m : missing_) total += m.count;
    stretch_.resize(total);
    distances(q.descriptor.data(), missing_.data(), missing_.size(), stretch_.data());
    std::size_t e = 0;
    for (const engine::StoreRange& m : missing_)
      for (std::size_t i = 0; i < m.count; ++i) q.distance.set(m.first + i, stretch_[e++]);
  }
}

// long: one window's two steps read in order: each column's enhancement over the window's
// reach (the reference's two-pass double sums, contrast_enhancement in sequence_search.hpp;
// each entry computed once per query frame and kept), then the lines.
void IndexedSequenceSearch::score_window(std::size_t a, std::size_t b,
                                         std::vector<std::pair<std::size_t, float>>& out) {
  const std::size_t length = queries_.size();
  const std::size_t speeds = offsets_.size() / length;
  const auto radius = static_cast<long long>(params_.enhancement_radius);
  for (std::size_t k = 0; k < length; ++k) {
    QueryFrame& q = queries_[k];
    const auto n = static_cast<long long>(q.length);
    const ColumnReach r = reach(a, b, k);
    enhanced_[k].clear();
    enhanced_first_[k] = r.lo;
    if (r.lo > r.hi) continue;
    enhanced_[k].resize(static_cast<std::size_t>(r.hi - r.lo + 1));
    bool copied = false;  // raw_ holds the reach's distances
    for (long long i = r.lo; i <= r.hi;) {
      if (q.enhanced.has(static_cast<std::size_t>(i))) {
        enhanced_[k][static_cast<std::size_t>(i - r.lo)] =
            q.enhanced.get(static_cast<std::size_t>(i));
        ++i;
        continue;
      }
      if (!copied) {
        raw_.resize(static_cast<std::size_t>(r.raw_hi - r.raw_lo + 1));
        for (long long w = r.raw_lo; w <= r.raw_hi; ++w)
          raw_[static_cast<std::size_t>(w - r.raw_lo)] =
              q.distance.get(static_cast<std::size_t>(w));
        copied = true;
      }
      // The run of entries not yet enhanced, enhanced together.
      long long last = i;
      while (last < r.hi && !q.enhanced.has(static_cast<std::size_t>(last + 1))) ++last;
      float* run = enhanced_[k].data() + (i - r.lo);
      enhance_entries(raw_.data(), r.raw_lo, n, radius, i, last, run);
      for (long long e = i; e <= last; ++e) q.enhanced.set(static_cast<std::size_t>(e), run[e - i]);
      i = last + 1;
    }
  }
  // The lines, one speed at a time and over the window's ends together: each end's sum adds the
  // columns in the same order (k = 0, 1, ...) as a line at a time would, so the floats are the
  // same; a line leaving a column's entries is invalid.
  const std::size_t ends = b - a;
  best_.assign(ends, engine::SequenceResult::kNoScore);
  for (std::size_t s = 0; s < speeds; ++s) {
    line_sum_.assign(ends, 0.0f);
    line_valid_.assign(ends, 1);
    for (std::size_t k = 0; k < length; ++k) {
      const long long offset = offsets_[s * length + k];
      const auto n = static_cast<long long>(queries_[k].length);
      // Ends j with entry j - offset in [0, n): j in [offset, n + offset).
      const long long from =
          std::clamp(offset - static_cast<long long>(a), 0LL, static_cast<long long>(ends));
      const long long to =
          std::clamp(n + offset - static_cast<long long>(a), from, static_cast<long long>(ends));
      for (long long e = 0; e < from; ++e) line_valid_[static_cast<std::size_t>(e)] = 0;
      for (long long e = to; e < static_cast<long long>(ends); ++e)
        line_valid_[static_cast<std::size_t>(e)] = 0;
      // End a + e's entry a + e - offset sits at enhanced_[k][base + e] (within [lo, hi]).
      const long long base = static_cast<long long>(a) - offset - enhanced_first_[k];
      const float* column = enhanced_[k].data();
      for (long long e = from; e < to; ++e)
        line_sum_[static_cast<std::size_t>(e)] += column[static_cast<std::size_t>(base + e)];
    }
    for (std::size_t e = 0; e < ends; ++e)
      if (line_valid_[e] && line_sum_[e] < best_[e]) best_[e] = line_sum_[e];
  }
  for (std::size_t e = 0; e < ends; ++e) out.emplace_back(a + e, best_[e]);
}

IndexedSequenceSearch::Outcome IndexedSequenceSearch::search(const FrameDescriptor& query,
                                                             std::size_t n, std::size_t end_limit,
                                                             const StoredDistances& distances,
                                                             std::vector<float>* scores) {
  Outcome outcome;
  windows_.clear();
  const std::uint8_t* bytes = query.bytes.data();
  const float* values = query.values.data();
  // The query's index vector, with its own session's running statistics (while mapping, those
  // of the stored frames: the query is the frame about to be stored).
  last_vector_ =
      in_session_ ? session_maker_.next(bytes, values) : stored_maker_.next(bytes, values);
  if (n == 0) return outcome;  // as the exhaustive search: the first frame has no column
  push_query(bytes, values, n);
  const std::size_t window = 2 * static_cast<std::size_t>(params_.enhancement_radius) + 1;
  end_limit = std::min(end_limit, n);
  if (queries_.size() < static_cast<std::size_t>(params_.length) || n < window || end_limit == 0)
    return outcome;
  outcome.searched = true;

  windows_ = windows(end_limit, &outcome.candidates);
  if (device_) return search_device(n, scores, outcome);
  std::vector<std::pair<std::size_t, float>> scored;
  fill_distances(windows_, distances);
  for (const auto& [a, b] : windows_) score_window(a, b, scored);
  outcome.scored = scored.size();
  if (scores) {
    scores->assign(n, engine::SequenceResult::kNoScore);
    for (const auto& [j, score] : scored) (*scores)[j] = score;
  }
  outcome.result = best_and_second(scored, params_.uniqueness_radius);
  if (outcome.result.end >= 0)
    outcome.distance_at_end =
        queries_.front().distance.get(static_cast<std::size_t>(outcome.result.end));
  return outcome;
}

IndexedSequenceSearch::Outcome IndexedSequenceSearch::search_device(std::size_t n,
                                                                    std::vector<float>* scores,
                                                                    Outcome outcome) {
  device_windows_.clear();
  for (const auto& [a, b] : windows_) device_windows_.push_back({a, b});
  // In the column store's units (mean |difference| per compared pixel), as sad_distance.
  const engine::WindowSearchResult found =
      device_->search(device_windows_.data(), device_windows_.size(), sad_scale(layout_),
                      scores ? &device_scores_ : nullptr);
  for (const auto& [a, b] : windows_) outcome.scored += b - a;
  if (scores) {
    scores->assign(n, engine::SequenceResult::kNoScore);
    std::size_t e = 0;
    for (const auto& [a, b] : windows_)
      for (std::size_t j = a; j < b; ++j) (*scores)[j] = device_scores_[e++];
  }
  outcome.result = found.result;
  if (found.result.end >= 0) outcome.distance_at_end = sad_distance(layout_, found.sad_at_end);
  return outcome;
}

}  // namespace ratslam::sequence_matching
