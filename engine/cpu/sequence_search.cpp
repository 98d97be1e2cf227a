// CPU sequence search (sequence_search.hpp). Resident columns live in a ring of L host buffers
// that are reused push after push and grow geometrically, so an online store that grows by one
// entry per frame does not reallocate per push. The search runs over blocks of kBlock candidate
// ends in oneTBB tasks; per block and speed, the ends whose line is valid form one interval
// (known from the speed's offsets and the columns' lengths), over which the L columns are summed
// as contiguous runs, a register tile of ends at a time, in the reference's order (k = 0 first,
// in float): scores equal the reference's for equal enhanced values. Each block keeps its
// minimum, so the best and the second score need a scan of the scores only in the blocks that
// overlap the uniqueness window of the best.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#elif defined(__ARM_NEON)
#include <arm_neon.h>
#endif

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "column_check.hpp"
#include "cpu/cpu_kernels.hpp"

namespace ratslam::engine::cpu {
namespace {

constexpr std::size_t kBlock = 2048;  // candidate ends per task (and per block minimum)
// A tile of ends summed together in registers: kTileVectors vectors of kLanes floats. The four
// operations below are SSE2 or NEON intrinsics where the target has them (every x86-64 and
// AArch64 compiler), plain floats elsewhere; each lane computes exactly what the scalar tail
// does (float additions in the same order, then the lower of the two values), so the scores are
// the same whichever path is compiled.
constexpr std::size_t kLanes = 4;
constexpr std::size_t kTileVectors = 4;
constexpr std::size_t kTile = kLanes * kTileVectors;

#if defined(__SSE2__) || defined(_M_X64)
using Lanes = __m128;
Lanes zero_lanes() { return _mm_setzero_ps(); }
Lanes load(const float* p) { return _mm_loadu_ps(p); }  // unaligned
Lanes add(Lanes a, Lanes b) { return _mm_add_ps(a, b); }
Lanes lower(Lanes a, Lanes b) { return _mm_min_ps(a, b); }  // a < b ? a : b, lane by lane
void store(float* p, Lanes v) { _mm_storeu_ps(p, v); }
#elif defined(__ARM_NEON)
using Lanes = float32x4_t;
Lanes zero_lanes() { return vdupq_n_f32(0.0f); }
Lanes load(const float* p) { return vld1q_f32(p); }
Lanes add(Lanes a, Lanes b) { return vaddq_f32(a, b); }
Lanes lower(Lanes a, Lanes b) { return vminq_f32(a, b); }  // the values are never NaN
void store(float* p, Lanes v) { vst1q_f32(p, v); }
#else
struct Lanes {
  float v[kLanes];
};
Lanes zero_lanes() { return {}; }
Lanes load(const float* p) {
  Lanes l;
  std::memcpy(l.v, p, sizeof(l.v));
  return l;
}
Lanes add(Lanes a, Lanes b) {
  for (std::size_t i = 0; i < kLanes; ++i) a.v[i] += b.v[i];
  return a;
}
Lanes lower(Lanes a, Lanes b) {
  for (std::size_t i = 0; i < kLanes; ++i) a.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
  return a;
}
void store(float* p, Lanes v) { std::memcpy(p, v.v, sizeof(v.v)); }
#endif

struct BlockMin {
  float score = SequenceResult::kNoScore;
  std::int64_t end = -1;
};

class RingSearch final : public SequenceSearch {
 public:
  explicit RingSearch(const SequenceSearchParams& params)
      : SequenceSearch(params),
        length_(static_cast<std::size_t>(params.length)),
        offsets_(params.line_offsets()),
        ring_(length_),
        lengths_(length_, 0) {}

  void push_column(const float* distances, std::size_t n) override {
    check_column(distances, n);
    const std::size_t slot = columns_ == 0 ? 0 : (newest_ + 1) % length_;
    std::vector<float>& column = ring_[slot];
    if (column.capacity() < n) column.reserve(std::max(n, 2 * column.capacity()));
    column.resize(n);
    contrast_enhancement(distances, n, params_.enhancement_radius, column.data());
    lengths_[slot] = n;
    newest_ = slot;
    columns_ = std::min(columns_ + 1, length_);
    distances_.assign(distances, distances + n);  // reuses its capacity
  }

  void newest_distances(const std::size_t* entries, std::size_t count, float* out) const override {
    check_distance_entries(entries, count, columns_, distances_.size());
    for (std::size_t k = 0; k < count; ++k) out[k] = distances_[entries[k]];
  }

  std::size_t columns() const override { return columns_; }

  SequenceResult search(std::size_t end_begin, std::size_t end_end,
                        std::vector<float>* scores) override;

  std::vector<float> enhanced_column() const override {
    return columns_ == 0 ? std::vector<float>{} : ring_[newest_];
  }
  void clear() override { columns_ = 0; }

 private:
  // Column k (0 = newest) of the ring.
  std::size_t slot(std::size_t k) const { return (newest_ + length_ - k) % length_; }
  // Scores of the ends [begin, end) into out[begin, end); returns their minimum.
  BlockMin score_block(std::size_t begin, std::size_t end, float* out) const;

  std::size_t length_;
  std::vector<std::int32_t> offsets_;  // speed-major, line_offsets()
  std::vector<std::vector<float>> ring_;
  std::vector<std::size_t> lengths_;  // entries of each ring slot's column
  std::vector<float> distances_;      // the newest column as pushed
  std::size_t newest_ = 0;            // ring slot of column k = 0
  std::size_t columns_ = 0;
  // Per search (kept to avoid reallocating): valid end interval per speed, block minima, and
  // the scores when the caller does not want them.
  std::vector<std::size_t> valid_begin_, valid_end_;
  std::vector<BlockMin> block_min_;
  std::vector<float> scratch_;
};

BlockMin RingSearch::score_block(std::size_t begin, std::size_t end, float* out) const {
  std::fill(out + begin, out + end, SequenceResult::kNoScore);
  std::vector<const float*> runs(length_);  // per column, where the speed's line starts
  for (std::size_t s = 0; s < params_.speeds.size(); ++s) {
    const std::size_t lo = std::max(begin, valid_begin_[s]);
    const std::size_t hi = std::min(end, valid_end_[s]);
    if (lo >= hi) continue;
    for (std::size_t k = 0; k < length_; ++k)
      runs[k] = ring_[slot(k)].data() + (lo - offsets_[s * length_ + k]);
    float* best = out + lo;
    const std::size_t count = hi - lo;
    // kTile ends at a time, their sums held in registers across the L columns (one load per
    // addition instead of a load and a store of a partial sum too). GCC does not vectorise this
    // nest by itself with the sums in registers, hence the explicit lanes.
    std::size_t t = 0;
    for (; t + kTile <= count; t += kTile) {
      Lanes sums[kTileVectors];
      for (Lanes& s : sums) s = zero_lanes();
      for (std::size_t k = 0; k < length_; ++k)
        for (std::size_t v = 0; v < kTileVectors; ++v)
          sums[v] = add(sums[v], load(runs[k] + t + v * kLanes));
      for (std::size_t v = 0; v < kTileVectors; ++v)
        store(best + t + v * kLanes, lower(sums[v], load(best + t + v * kLanes)));
    }
    for (; t < count; ++t) {
      float sum = 0.0f;
      for (std::size_t k = 0; k < length_; ++k) sum += runs[k][t];
      best[t] = std::min(best[t], sum);
    }
  }
  BlockMin block;
  for (std::size_t j = begin; j < end; ++j)
    if (out[j] < block.score) block = {out[j], static_cast<std::int64_t>(j)};
  return block;
}

// long: one search read top to bottom: valid ends per speed, block minima, then the best and
// the exact second best outside the window, all over the same blocks.
SequenceResult RingSearch::search(std::size_t end_begin, std::size_t end_end,
                                  std::vector<float>* scores) {
  check_search_ready(columns_, length_);
  const std::size_t n = lengths_[newest_];
  end_end = std::min(end_end, n);
  float* out;
  if (scores) {
    scores->assign(n, SequenceResult::kNoScore);
    out = scores->data();
  } else {
    if (scratch_.size() < n) scratch_.resize(std::max(n, 2 * scratch_.size()));
    out = scratch_.data();
  }
  if (end_begin >= end_end) return {};

  // A line of speed s through end j is valid iff offset <= j < length + offset in every column.
  const std::size_t speeds = params_.speeds.size();
  valid_begin_.assign(speeds, 0);
  valid_end_.assign(speeds, n);
  for (std::size_t s = 0; s < speeds; ++s)
    for (std::size_t k = 0; k < length_; ++k) {
      const auto offset = static_cast<std::size_t>(offsets_[s * length_ + k]);
      valid_begin_[s] = std::max(valid_begin_[s], offset);
      valid_end_[s] = std::min(valid_end_[s], lengths_[slot(k)] + offset);
    }

  const std::size_t blocks = (end_end - end_begin + kBlock - 1) / kBlock;
  auto block_range = [&](std::size_t b) {
    const std::size_t begin = end_begin + b * kBlock;
    return std::make_pair(begin, std::min(end_end, begin + kBlock));
  };
  block_min_.resize(blocks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t b = range.begin(); b != range.end(); ++b) {
                        const auto [begin, end] = block_range(b);
                        block_min_[b] = score_block(begin, end, out);
                      }
                    });

  // Blocks in order, strict comparisons: ties go to the lowest end.
  SequenceResult result;
  for (const BlockMin& block : block_min_)
    if (block.score < result.score) {
      result.score = block.score;
      result.end = block.end;
    }
  if (result.end < 0) return result;
  const long long radius = params_.uniqueness_radius;
  const long long window_lo = result.end - radius, window_hi = result.end + radius;
  for (std::size_t b = 0; b < blocks; ++b) {
    const auto [begin, end] = block_range(b);
    const bool overlaps =
        static_cast<long long>(begin) <= window_hi && static_cast<long long>(end) - 1 >= window_lo;
    if (!overlaps) {
      if (block_min_[b].score < result.second_score) {
        result.second_score = block_min_[b].score;
        result.second_end = block_min_[b].end;
      }
      continue;
    }
    for (std::size_t j = begin; j < end; ++j) {
      const auto jj = static_cast<long long>(j);
      if ((jj < window_lo || jj > window_hi) && out[j] < result.second_score) {
        result.second_score = out[j];
        result.second_end = jj;
      }
    }
  }
  return result;
}

}  // namespace

std::unique_ptr<SequenceSearch> make_sequence_search(const SequenceSearchParams& params) {
  params.validate();
  return std::make_unique<RingSearch>(params);
}

}  // namespace ratslam::engine::cpu
