// CPU batch SAD. Each template is stored transposed (column-major: column x is `height`
// contiguous bytes), and in panoramic mode with its columns twice, so the region compared at
// offset o is the single run of compared_pixels() bytes starting at byte o*height. The query is
// transposed the same way once per call. run_sad() on such runs is what GCC vectorises (psadbw
// on SSE2). Templates are spread over oneTBB tasks; each task keeps its own best and the bests
// are reduced with the tie rule (lowest SAD, then index, then offset), so results equal the
// reference exactly.
//
// Exact pruning (prune = true; see prune_bounds below): for offset o,
//   SAD(o) >= |sum(query region) - sum(template region at o)|
// since |sum a - sum b| <= sum |a - b|. A template whose bound over all its offsets is worse
// than the best so far cannot win (a bound equal to the best can still win on a lower index,
// so it is scanned unless its index is higher). Blocks of kBlock consecutive templates keep
// the min and max region sum per offset, which bounds every template in the block at once;
// blocks are visited from the lowest bound up, so a good best is found early, and a block
// whose bound already loses is skipped with one comparison. Offsets whose partial SAD passes
// the best are abandoned every kChunk bytes.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "cpu/cpu_kernels.hpp"
#include "index_list_check.hpp"
#include "ratslam/engine/huge_page_allocator.hpp"
#include "read_range_check.hpp"

namespace ratslam::engine::cpu {
namespace {

constexpr std::size_t kBlock = 64;             // templates per pruning block
constexpr std::size_t kChunk = 128;            // bytes between early-exit checks
constexpr std::size_t kGrain = 256;            // templates per task without pruning
constexpr std::size_t kSimilarityGrain = 128;  // templates per task in similarity()

// Built twice, for AVX2 and for baseline x86-64, and picked at load time (GCC function
// multi-versioning), so the binary stays portable and uses 32-byte psadbw where it can.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RATSLAM_SAD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RATSLAM_SAD_CLONES
#endif

// sum |a[i] - b[i]| over n bytes (vectorised: psadbw).
RATSLAM_SAD_CLONES std::uint32_t run_sad(const std::uint8_t* a, const std::uint8_t* b,
                                         std::size_t n) {
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i < n; ++i)
    sum += static_cast<std::uint32_t>(std::abs(static_cast<int>(a[i]) - static_cast<int>(b[i])));
  return sum;
}

// run_sad, but gives up once the partial sum exceeds bound (then the result is > bound).
RATSLAM_SAD_CLONES std::uint32_t run_sad_bounded(const std::uint8_t* a, const std::uint8_t* b,
                                                 std::size_t n, std::uint32_t bound) {
  std::uint32_t sum = 0;
  std::size_t i = 0;
  for (; i + kChunk <= n; i += kChunk) {
    for (std::size_t j = i; j < i + kChunk; ++j)
      sum += static_cast<std::uint32_t>(std::abs(static_cast<int>(a[j]) - static_cast<int>(b[j])));
    if (sum > bound) return sum;
  }
  return sum + run_sad(a + i, b + i, n - i);
}

// What min_sads needs to know of the offsets: the order to try them in and the region sums that
// bound each one's SAD.
struct OffsetScan {
  int offsets = 0;
  std::size_t offset_bytes = 0;  // template bytes between neighbouring offsets
  const int* order = nullptr;    // the offsets, the likeliest best first
  // Region sums, `sums_per_template` per template (1: every offset compares the same region),
  // and the query's: |query region - template region| <= SAD, so an offset whose bound
  // reaches the best so far cannot lower it.
  const std::uint32_t* regions = nullptr;
  int sums_per_template = 1;
  std::uint32_t query_region = 0;
};

// The lowest SAD over the offsets of `run` query bytes against each of `count` templates `stride`
// bytes apart (the first being template `first` of `regions`), into out[0, count): what
// scan_template(...).sad gives for each. The centre offset is tried first, as the best offset is
// usually near it (a revisit seen from nearly the same heading); then an offset is skipped when
// its region bound reaches the best so far, and abandoned when its partial sum passes it. Neither
// can change the minimum. One call per task: the template loop is inside the AVX2 or baseline
// clone, so the per-template cost is the SAD, not a dispatched call.
RATSLAM_SAD_CLONES void min_sads(const std::uint8_t* query, const std::uint8_t* templates,
                                 std::size_t stride, std::size_t first, std::size_t count,
                                 std::size_t run, const OffsetScan& scan, std::uint32_t* out) {
  for (std::size_t t = 0; t < count; ++t) {
    const std::uint8_t* templ = templates + t * stride;
    const std::uint32_t* regions =
        scan.regions + (first + t) * static_cast<std::size_t>(scan.sums_per_template);
    std::uint32_t best = SadMatch::kNoMatch;
    for (int n = 0; n < scan.offsets; ++n) {
      const int k = scan.order[n];
      const std::uint32_t region = regions[scan.sums_per_template == 1 ? 0 : k];
      const std::uint32_t bound =
          region > scan.query_region ? region - scan.query_region : scan.query_region - region;
      if (bound >= best) continue;
      const std::uint8_t* trun = templ + static_cast<std::size_t>(k) * scan.offset_bytes;
      std::uint32_t sum = 0;
      std::size_t i = 0;
      for (; i + kChunk <= run && sum <= best; i += kChunk)
        for (std::size_t j = i; j < i + kChunk; ++j)
          sum += static_cast<std::uint32_t>(
              std::abs(static_cast<int>(query[j]) - static_cast<int>(trun[j])));
      if (sum <= best)
        for (; i < run; ++i)
          sum += static_cast<std::uint32_t>(
              std::abs(static_cast<int>(query[i]) - static_cast<int>(trun[i])));
      best = std::min(best, sum);
    }
    out[t] = best;
  }
}

std::uint32_t distance(std::uint32_t a, std::uint32_t b) { return a > b ? a - b : b - a; }

// A candidate answer; ordered by (sad, index, offset). An empty one (index -1) loses to all.
struct Candidate {
  std::uint32_t sad = SadMatch::kNoMatch;
  std::int64_t index = -1;
  int offset = 0;
  std::uint64_t read = 0;  // templates read, summed on reduction

  bool beats(const Candidate& o) const {
    if (sad != o.sad) return sad < o.sad;
    const auto a = static_cast<std::uint64_t>(index), b = static_cast<std::uint64_t>(o.index);
    if (a != b) return a < b;
    return offset < o.offset;
  }
  void take_best(const Candidate& o) {
    const std::uint64_t total = read + o.read;
    if (o.beats(*this)) *this = o;
    read = total;
  }
  SadMatch result() const { return SadMatch{index, offset, sad, read}; }
};

// (sad, index) packed so that a smaller key is a better candidate; shared between tasks.
std::uint64_t pack(std::uint32_t sad, std::uint64_t index) {
  return (static_cast<std::uint64_t>(sad) << 32) | index;
}

class SadStore final : public SadTemplateStore {
 public:
  SadStore(const SadShape& shape, bool prune) : SadTemplateStore(shape), prune_(prune) {
    shape.validate();
    height_ = static_cast<std::size_t>(shape.height);
    pixels_ = static_cast<std::size_t>(shape.width) * height_;
    stride_ = shape.panoramic ? 2 * pixels_ : pixels_;
    run_ = static_cast<std::size_t>(shape.compared_pixels());
    query_start_ = shape.panoramic ? 0 : static_cast<std::size_t>(shape.shift) * height_;
    offsets_ = shape.offset_count();
    // Panoramic: every offset compares the whole template, so one region sum serves them all.
    sums_per_template_ = shape.panoramic ? 1 : offsets_;
    // No shift is offset S / step in normal mode (the middle one), offset 0 in panoramic mode
    // (then the offsets wrap); from there outwards, the lower first.
    const int centre = shape.panoramic ? 0 : shape.shift / shape.step;
    for (int d = 0; static_cast<int>(centre_first_.size()) < offsets_; ++d)
      for (int k : {centre - d, centre + d}) {
        const int wrapped = shape.panoramic ? ((k % offsets_) + offsets_) % offsets_ : k;
        if (wrapped >= 0 && wrapped < offsets_ &&
            std::find(centre_first_.begin(), centre_first_.end(), wrapped) == centre_first_.end())
          centre_first_.push_back(wrapped);
      }
  }

  void append(const std::uint8_t* pixels, std::size_t count) override;
  std::size_t size() const override { return totals_.size(); }
  SadMatch match(const std::uint8_t* query, const SadQuery& options,
                 SadPerTemplate* per_template) override;
  SadMatch match_among(const std::uint8_t* query, const SadQuery& options,
                       const std::uint32_t* indices, std::size_t count) override;
  void similarity(const std::uint8_t* queries, std::size_t count, std::uint32_t* out) override;
  void min_sads(const std::uint8_t* query, const StoreRange* ranges, std::size_t count,
                std::uint32_t* out) override;
  void read(std::size_t first, std::size_t count, std::uint8_t* out) override;

 private:
  // What one call needs to know about its query.
  struct Query {
    std::vector<std::uint8_t> columns;  // transposed, like a template (without the repeat)
    std::uint64_t total = 0;            // for the prefilter
    std::uint32_t region = 0;           // sum of the compared region (pruning bound)
    std::uint64_t max_sum_difference = 0;
  };

  Query prepare(const std::uint8_t* query, std::uint64_t max_sum_difference) const;
  const std::uint8_t* templ(std::size_t t) const { return columns_.data() + t * stride_; }
  const std::uint8_t* query_run(const Query& q) const { return q.columns.data() + query_start_; }
  bool prefiltered(const Query& q, std::size_t t) const {
    const std::uint64_t sum = totals_[t];
    return (q.total > sum ? q.total - sum : sum - q.total) > q.max_sum_difference;
  }
  std::uint32_t offset_bound(const Query& q, std::size_t t, int k) const {
    return distance(q.region, region_[t * sums_per_template_ + (shape_.panoramic ? 0 : k)]);
  }
  // Best offset of one template on its own (lowest SAD, then offset).
  Candidate scan_template(const Query& q, std::size_t t, bool early_exit) const;
  void scan_block(const Query& q, std::size_t block, std::atomic<std::uint64_t>& shared,
                  Candidate& best, std::mutex& best_mutex) const;
  SadMatch match_pruned(const Query& q) const;
  OffsetScan offset_scan(const Query& q) const;

  bool prune_;
  std::size_t height_ = 0, pixels_ = 0, stride_ = 0, run_ = 0, query_start_ = 0;
  int offsets_ = 0, sums_per_template_ = 0;
  std::vector<int> centre_first_;  // the offsets by distance from no shift (min_sads)
  // Read at random by the index's windows at a million frames: on huge pages.
  std::vector<std::uint8_t, HugePageAllocator<std::uint8_t>> columns_;   // stride_ bytes a template
  std::vector<std::uint64_t, HugePageAllocator<std::uint64_t>> totals_;  // pixel sums (prefilter)
  std::vector<std::uint32_t, HugePageAllocator<std::uint32_t>> region_;  // per offset (pruning)
  std::vector<std::uint32_t> block_lo_;  // per block and offset: min and max region sum
  std::vector<std::uint32_t> block_hi_;
};

void SadStore::append(const std::uint8_t* pixels, std::size_t count) {
  if (size() + count >= (std::uint64_t{1} << 32))
    throw std::length_error("SadTemplateStore: at most 2^32 - 1 templates");
  const std::size_t width = static_cast<std::size_t>(shape_.width);
  std::vector<std::uint32_t> column_sum(2 * width + 1);  // prefix sums over (repeated) columns
  for (std::size_t n = 0; n < count; ++n) {
    const std::uint8_t* src = pixels + n * pixels_;
    const std::size_t t = size();
    columns_.resize(columns_.size() + stride_);
    std::uint8_t* dst = columns_.data() + t * stride_;
    for (std::size_t i = 0; i < stride_; ++i) {
      const std::size_t x = (i / height_) % width, y = i % height_;
      dst[i] = src[y * width + x];
    }
    for (std::size_t c = 0; c < stride_ / height_; ++c) {
      std::uint32_t s = 0;
      for (std::size_t y = 0; y < height_; ++y) s += dst[c * height_ + y];
      column_sum[c + 1] = column_sum[c] + s;
    }
    totals_.push_back(column_sum[width]);
    const std::size_t run_columns = run_ / height_;
    if (t % kBlock == 0) {
      block_lo_.resize(block_lo_.size() + sums_per_template_, SadMatch::kNoMatch);
      block_hi_.resize(block_hi_.size() + sums_per_template_, 0);
    }
    const std::size_t block = t / kBlock;
    for (int k = 0; k < sums_per_template_; ++k) {
      const std::size_t o = static_cast<std::size_t>(k) * shape_.step;
      const std::uint32_t r = column_sum[o + run_columns] - column_sum[o];
      region_.push_back(r);
      std::uint32_t& lo = block_lo_[block * sums_per_template_ + k];
      std::uint32_t& hi = block_hi_[block * sums_per_template_ + k];
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
  }
}

void SadStore::read(std::size_t first, std::size_t count, std::uint8_t* out) {
  check_read_range("SadTemplateStore", first, count, size());
  // The templates are kept transposed (append): back to row-major, the repeat left out.
  const std::size_t width = static_cast<std::size_t>(shape_.width);
  for (std::size_t n = 0; n < count; ++n) {
    const std::uint8_t* src = templ(first + n);
    std::uint8_t* dst = out + n * pixels_;
    for (std::size_t x = 0; x < width; ++x)  // column x is src[x * height_ ...]
      for (std::size_t y = 0; y < height_; ++y) dst[y * width + x] = src[x * height_ + y];
  }
}

SadStore::Query SadStore::prepare(const std::uint8_t* query,
                                  std::uint64_t max_sum_difference) const {
  Query q;
  q.max_sum_difference = max_sum_difference;
  q.columns.resize(pixels_);
  const std::size_t width = static_cast<std::size_t>(shape_.width);
  for (std::size_t i = 0; i < pixels_; ++i) {
    q.columns[i] = query[(i % height_) * width + i / height_];
    q.total += q.columns[i];
  }
  for (std::size_t i = 0; i < run_; ++i) q.region += q.columns[query_start_ + i];
  return q;
}

Candidate SadStore::scan_template(const Query& q, std::size_t t, bool early_exit) const {
  Candidate best;
  best.index = static_cast<std::int64_t>(t);
  const std::uint8_t* qrun = query_run(q);
  for (int k = 0; k < offsets_; ++k) {
    const std::size_t o = static_cast<std::size_t>(k) * shape_.step;
    const std::uint8_t* trun = templ(t) + o * height_;
    const std::uint32_t sad =
        early_exit ? run_sad_bounded(qrun, trun, run_, best.sad) : run_sad(qrun, trun, run_);
    if (sad < best.sad) {
      best.sad = sad;
      best.offset = static_cast<int>(o);
    }
  }
  return best;
}

SadMatch SadStore::match(const std::uint8_t* query, const SadQuery& options,
                         SadPerTemplate* per_template) {
  const Query q = prepare(query, options.max_sum_difference);
  if (per_template) {
    per_template->sad.assign(size(), SadMatch::kNoMatch);
    per_template->offset.assign(size(), 0);
  }
  if (prune_ && !per_template) return match_pruned(q);
  const Candidate best = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, size(), kGrain), Candidate{},
      [&](const tbb::blocked_range<std::size_t>& range, Candidate best) {
        for (std::size_t t = range.begin(); t != range.end(); ++t) {
          if (prefiltered(q, t)) continue;
          Candidate c = scan_template(q, t, prune_);
          if (per_template) {
            per_template->sad[t] = c.sad;
            per_template->offset[t] = c.offset;
          }
          c.read = 1;
          best.take_best(c);
        }
        return best;
      },
      [](Candidate a, const Candidate& b) {
        a.take_best(b);
        return a;
      });
  return best.result();
}

// The listed templates in tasks of kGrain; within a task they come in ascending order, so a
// template reaching only the task's best SAD (its bound or its partial sum) loses on its higher
// index and its offsets can be skipped as soon as they pass that SAD: exact, as scan_block.
SadMatch SadStore::match_among(const std::uint8_t* query, const SadQuery& options,
                               const std::uint32_t* indices, std::size_t count) {
  check_index_list("SadTemplateStore", indices, count, size());
  const Query q = prepare(query, options.max_sum_difference);
  const std::uint8_t* qrun = query_run(q);
  const Candidate best = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, count, kGrain), Candidate{},
      [&](const tbb::blocked_range<std::size_t>& range, Candidate best) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          const std::size_t t = indices[i];
          if (prefiltered(q, t)) continue;
          if (prune_) {  // no offset's bound below the best: its pixels need not be read
            std::uint32_t lowest = SadMatch::kNoMatch;
            for (int k = 0; k < sums_per_template_; ++k)
              lowest = std::min(lowest, offset_bound(q, t, k));
            if (lowest >= best.sad) continue;
          }
          ++best.read;
          for (int k = 0; k < offsets_; ++k) {
            if (prune_ && offset_bound(q, t, k) >= best.sad) continue;
            const std::size_t o = static_cast<std::size_t>(k) * shape_.step;
            const std::uint8_t* trun = templ(t) + o * height_;
            const std::uint32_t sad =
                prune_ ? run_sad_bounded(qrun, trun, run_, best.sad) : run_sad(qrun, trun, run_);
            if (sad < best.sad) {
              best.sad = sad;
              best.index = static_cast<std::int64_t>(t);
              best.offset = static_cast<int>(o);
            }
          }
        }
        return best;
      },
      [](Candidate a, const Candidate& b) {
        a.take_best(b);
        return a;
      });
  return best.result();
}

// Scans one block against the shared best; see the file comment for why each skip is exact.
void SadStore::scan_block(const Query& q, std::size_t block, std::atomic<std::uint64_t>& shared,
                          Candidate& global, std::mutex& global_mutex) const {
  Candidate best;
  const std::size_t end = std::min(size(), (block + 1) * kBlock);
  const std::uint8_t* qrun = query_run(q);
  for (std::size_t t = block * kBlock; t < end; ++t) {
    if (prefiltered(q, t)) continue;
    const std::uint64_t key = shared.load(std::memory_order_relaxed);
    std::uint32_t bound = std::min(best.sad, static_cast<std::uint32_t>(key >> 32));
    std::uint32_t lowest = SadMatch::kNoMatch;
    for (int k = 0; k < sums_per_template_; ++k) lowest = std::min(lowest, offset_bound(q, t, k));
    if (pack(lowest, t) > key) continue;  // loses to the shared best even if it reaches its bound
    ++best.read;
    for (int k = 0; k < offsets_; ++k) {
      if (offset_bound(q, t, k) > bound) continue;
      const std::size_t o = static_cast<std::size_t>(k) * shape_.step;
      const std::uint32_t sad = run_sad_bounded(qrun, templ(t) + o * height_, run_, bound);
      if (sad <= bound && sad < best.sad) {  // complete and the best in this block so far
        best.sad = bound = sad;
        best.index = static_cast<std::int64_t>(t);
        best.offset = static_cast<int>(o);
      }
    }
    if (best.index == static_cast<std::int64_t>(t)) {  // lower the shared key to (sad, t)
      const std::uint64_t mine = pack(best.sad, t);
      std::uint64_t seen = shared.load(std::memory_order_relaxed);
      while (mine < seen && !shared.compare_exchange_weak(seen, mine, std::memory_order_relaxed)) {
      }
    }
  }
  const std::lock_guard<std::mutex> lock(global_mutex);
  global.take_best(best);
}

SadMatch SadStore::match_pruned(const Query& q) const {
  const std::size_t blocks = (size() + kBlock - 1) / kBlock;
  std::vector<std::uint32_t> block_bound(blocks, SadMatch::kNoMatch);
  for (std::size_t b = 0; b < blocks; ++b)
    for (int k = 0; k < sums_per_template_; ++k) {
      const std::uint32_t lo = block_lo_[b * sums_per_template_ + k];
      const std::uint32_t hi = block_hi_[b * sums_per_template_ + k];
      const std::uint32_t d = q.region < lo ? lo - q.region : q.region > hi ? q.region - hi : 0;
      block_bound[b] = std::min(block_bound[b], d);
    }
  std::vector<std::uint32_t> order(blocks);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return block_bound[a] != block_bound[b] ? block_bound[a] < block_bound[b] : a < b;
  });

  std::atomic<std::uint64_t> shared{~std::uint64_t{0}};
  Candidate best;
  std::mutex best_mutex;
  auto visit = [&](std::size_t i) {
    const std::size_t b = order[i];
    // Every template in the block has a bound >= block_bound and an index >= b * kBlock.
    if (pack(block_bound[b], b * kBlock) > shared.load(std::memory_order_relaxed)) return;
    scan_block(q, b, shared, best, best_mutex);
  };
  if (blocks > 0) visit(0);  // the most promising block alone first: a good best for the rest
  tbb::parallel_for(tbb::blocked_range<std::size_t>(1, std::max<std::size_t>(blocks, 1), 1),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) visit(i);
                    });
  return best.result();
}

OffsetScan SadStore::offset_scan(const Query& q) const {
  OffsetScan scan;
  scan.offsets = offsets_;
  scan.offset_bytes = static_cast<std::size_t>(shape_.step) * height_;
  scan.order = centre_first_.data();
  scan.regions = region_.data();
  scan.sums_per_template = sums_per_template_;
  scan.query_region = q.region;
  return scan;
}

void SadStore::similarity(const std::uint8_t* queries, std::size_t count, std::uint32_t* out) {
  std::vector<Query> prepared;
  prepared.reserve(count);
  for (std::size_t i = 0; i < count; ++i) prepared.push_back(prepare(queries + i * pixels_, 0));
  // Blocks of templates outside, queries inside: a block's bytes stay in cache for every query.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, size(), kSimilarityGrain),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = 0; i < count; ++i)
                        cpu::min_sads(query_run(prepared[i]), templ(range.begin()), stride_,
                                      range.begin(), range.size(), run_, offset_scan(prepared[i]),
                                      out + i * size() + range.begin());
                    });
}

// One thread: the stretches asked for are a few dozen templates, less than a task's overhead.
void SadStore::min_sads(const std::uint8_t* query, const StoreRange* ranges, std::size_t count,
                        std::uint32_t* out) {
  for (std::size_t r = 0; r < count; ++r)
    check_read_range("SadTemplateStore", ranges[r].first, ranges[r].count, size(), "min_sads");
  if (count == 0) return;
  const Query prepared = prepare(query, 0);
  const OffsetScan scan = offset_scan(prepared);
  for (std::size_t r = 0; r < count; ++r) {
    if (ranges[r].count > 0)
      cpu::min_sads(query_run(prepared), templ(ranges[r].first), stride_, ranges[r].first,
                    ranges[r].count, run_, scan, out);
    out += ranges[r].count;
  }
}

}  // namespace

std::unique_ptr<SadTemplateStore> make_sad_store(const SadShape& shape, bool prune) {
  return std::make_unique<SadStore>(shape, prune);
}

}  // namespace ratslam::engine::cpu
