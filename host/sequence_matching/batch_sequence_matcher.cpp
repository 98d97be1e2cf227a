// Batch sequence matching: difference-matrix tiles on the backend, then the sequence search of
// every query in order.
#include "sequence_matching/batch_sequence_matcher.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ratslam::sequence_matching {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

BatchSequenceMatcher::BatchSequenceMatcher(const DescriptorLayout& layout,
                                           std::shared_ptr<engine::ComputeBackend> backend,
                                           const engine::SequenceSearchParams& params,
                                           std::size_t tile_queries)
    : store_(layout, backend),
      backend_(std::move(backend)),
      params_((params.validate(), params)),
      tile_queries_(tile_queries) {}

void BatchSequenceMatcher::add_references(const std::vector<FrameDescriptor>& references) {
  for (const FrameDescriptor& d : references) store_.append(d);
}

void BatchSequenceMatcher::check_fits(const engine::SequenceSearchParams& params,
                                      std::size_t references, std::size_t queries,
                                      std::uint64_t ring_limit_bytes) {
  if (references == 0) throw std::invalid_argument("sequence matching: no reference frames");
  if (static_cast<std::size_t>(params.length) > queries)
    throw std::invalid_argument("sequence.length " + std::to_string(params.length) +
                                " is longer than the " + std::to_string(queries) + " query frames");
  // A window wider than the column would be truncated on both sides everywhere: every entry
  // would be normalised by the same whole-column statistics, which is not local enhancement.
  const std::size_t window = 2 * static_cast<std::size_t>(params.enhancement_radius) + 1;
  if (window > references)
    throw std::invalid_argument(
        "sequence.enhancement_radius " + std::to_string(params.enhancement_radius) +
        ": the window 2R+1 = " + std::to_string(window) + " is wider than the " +
        std::to_string(references) + " reference frames");
  check_resident_ring(params.length, references, ring_limit_bytes);
}

void BatchSequenceMatcher::set_start_length(int frames) {
  if (frames < 0 || frames == 1)
    throw std::invalid_argument("sequence.start_length must be 0 (off) or at least 2 frames, got " +
                                std::to_string(frames));
  start_length_ = frames;
}

std::size_t BatchSequenceMatcher::tile_queries_for(std::size_t references) {
  constexpr std::size_t kMaxValues = std::size_t{1} << 24;
  constexpr std::size_t kMaxRows = 512;
  return std::clamp<std::size_t>(kMaxValues / std::max<std::size_t>(references, 1), 1, kMaxRows);
}

// long: one loop over tiles of queries: pack, distances, rows to the sink, then each query's
// search, timed per stage.
std::vector<SequenceMatch> BatchSequenceMatcher::match(
    const std::vector<FrameDescriptor>& queries, const DifferenceRowsSink& rows,
    const std::function<void(std::size_t)>& progress, const EndScoresSink& scores) {
  const std::size_t n = store_.size();
  check_fits(params_, n, queries.size());
  timings_ = {};
  const DescriptorLayout& layout = store_.layout();
  const std::size_t tile = tile_queries_ ? tile_queries_ : tile_queries_for(n);
  std::unique_ptr<engine::SequenceSearch> search = backend_->create_sequence_search(params_);

  std::vector<SequenceMatch> out(queries.size());
  const auto length = static_cast<std::size_t>(params_.length);
  const bool starts = start_length_ > 0 && static_cast<std::size_t>(start_length_) < length;
  std::vector<std::vector<float>> start_columns;  // starts: the first L - 1 queries' raw columns
  std::vector<float> distances, end_scores;
  std::vector<std::uint8_t> packed_bytes;
  std::vector<float> packed_values;
  for (std::size_t first = 0; first < queries.size(); first += tile) {
    const std::size_t count = std::min(tile, queries.size() - first);
    // The tile's descriptors back to back, as the store's batch kernel takes them.
    const auto tile_start = Clock::now();
    const std::size_t byte_size = layout.byte_size();
    const std::size_t value_size = layout.value_size();
    packed_bytes.resize(count * byte_size);
    packed_values.resize(count * value_size);
    for (std::size_t q = 0; q < count; ++q) {
      const FrameDescriptor& d = queries[first + q];
      if (d.bytes.size() != byte_size || d.values.size() != value_size)
        throw std::invalid_argument(
            "sequence matching: query " + std::to_string(first + q) + " has " +
            std::to_string(layout.bytes && !layout.fused() ? d.bytes.size() : d.values.size()) +
            " values, expected " +
            std::to_string(layout.fused() ? byte_size + value_size : layout.size()));
      std::copy(d.bytes.begin(), d.bytes.end(),
                packed_bytes.begin() + static_cast<std::ptrdiff_t>(q * byte_size));
      std::copy(d.values.begin(), d.values.end(),
                packed_values.begin() + static_cast<std::ptrdiff_t>(q * value_size));
    }
    distances.resize(count * n);
    store_.columns(packed_bytes.data(), packed_values.data(), count, distances.data());
    timings_.difference_matrix_s += seconds_since(tile_start);
    if (rows) rows(first, distances.data(), count);

    const auto search_start = Clock::now();
    for (std::size_t q = 0; q < count; ++q) {
      const float* column = distances.data() + q * n;
      search->push_column(column, n);
      const std::size_t columns = search->columns();
      engine::SequenceResult r;
      if (columns == length) {
        r = search->search(0, n, scores ? &end_scores : nullptr);
      } else if (starts) {
        // The traversal's first queries: a search of the c columns there are, made for this
        // query (as SequenceViewCells does online).
        start_columns.emplace_back(column, column + n);
        if (columns < static_cast<std::size_t>(start_length_)) continue;
        engine::SequenceSearchParams p = params_;
        p.length = static_cast<int>(columns);
        const std::unique_ptr<engine::SequenceSearch> start = backend_->create_sequence_search(p);
        for (const std::vector<float>& c : start_columns) start->push_column(c.data(), n);
        r = start->search(0, n, scores ? &end_scores : nullptr);
      } else {
        continue;
      }
      if (scores) scores(first + q, end_scores);
      SequenceMatch& m = out[first + q];
      if (r.end < 0) continue;  // no valid line anywhere: no decision
      m.reference = r.end;
      m.second_end = r.second_end;
      m.score = r.score;
      m.second_score = r.second_score;
      m.uniqueness = sequence_uniqueness(r, static_cast<int>(columns)).value;
    }
    timings_.sequence_search_s += seconds_since(search_start);
    if (progress) progress(first + count);
  }
  return out;
}

}  // namespace ratslam::sequence_matching
