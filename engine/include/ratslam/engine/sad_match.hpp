// Batch view-template SAD: one query (or M queries) against every stored template, at every
// column offset, on 8-bit pixels. The store is owned by a backend and stays resident there
// (host arrays for reference/cpu, device buffers for vulkan); the host appends templates and
// asks one question per frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <ostream>
#include <vector>

namespace ratslam::engine {

//! Geometry of the templates and of the offsets searched.
//!
//! Normal mode: offsets o = 0, step, ... <= 2*shift; the query's columns [shift, width-shift)
//! are compared with the template's columns [o, o + width - 2*shift), all rows.
//! Panoramic mode: offsets o = 0, step, ... < width; query column c is compared with template
//! column (c + o) mod width, all rows. Requires width >= 1, height >= 1, step >= 1, and in
//! normal mode width > 2*shift.
struct SadShape {
  int width = 0;           //!< template columns X
  int height = 0;          //!< template rows Y
  int shift = 0;           //!< S, columns (normal mode)
  int step = 1;            //!< offset step, columns
  bool panoramic = false;  //!< circular offsets

  int offset_count() const;     //!< number of offsets searched
  int compared_pixels() const;  //!< pixels per comparison: (X-2S)*Y, or X*Y panoramic
  void validate() const;        //!< throws std::invalid_argument naming the field
};

//! Per-query options.
struct SadQuery {
  //! Mean prefilter on integer pixel sums: template t is skipped when
  //! |sum(query) - sum(template t)| > max_sum_difference (sum over all X*Y pixels). The
  //! default never skips. OpenRatSLAM's rule |mean - mean_t| > thr + 0.005 becomes
  //! floor((thr + 0.005) * 255 * X * Y).
  std::uint64_t max_sum_difference = std::numeric_limits<std::uint64_t>::max();
};

//! Best over all templates. Ties go to the lowest template index, then the lowest offset.
struct SadMatch {
  static constexpr std::uint32_t kNoMatch = std::numeric_limits<std::uint32_t>::max();
  std::int64_t template_index = -1;  //!< -1 if the store is empty or every template was skipped
  int offset = 0;                    //!< best offset o (normal mode: relative shift o - shift)
  std::uint32_t sad = kNoMatch;      //!< sum of |query - template| over the compared pixels
  std::uint64_t templates_read = 0;  //!< templates whose pixels were read (pruning statistic)
};

inline void PrintTo(const SadMatch& m, std::ostream* os) {
  *os << "SadMatch{index=" << m.template_index << ", offset=" << m.offset << ", sad=" << m.sad
      << ", read=" << m.templates_read << "}";
}

//! Per-template results of one query: sad[t] = best SAD of template t over all offsets
//! (kNoMatch if prefiltered), offset[t] = its lowest best offset.
struct SadPerTemplate {
  std::vector<std::uint32_t> sad;
  std::vector<std::int32_t> offset;
};

//! Stored entries first, ..., first + count - 1.
struct StoreRange {
  std::size_t first = 0;
  std::size_t count = 0;
};

class SadTemplateStore {
 public:
  virtual ~SadTemplateStore() = default;
  const SadShape& shape() const { return shape_; }

  //! Appends `count` templates, each width*height bytes row-major (x + y*width), contiguous.
  //! Indices continue from size(). The pixels are copied; existing templates are not re-sent.
  virtual void append(const std::uint8_t* pixels, std::size_t count) = 0;
  virtual std::size_t size() const = 0;

  //! Best template for one query (width*height bytes). Exact: identical result on every
  //! backend. per_template, if not null, receives every template's best (resized to size()).
  virtual SadMatch match(const std::uint8_t* query, const SadQuery& options,
                         SadPerTemplate* per_template = nullptr) = 0;

  //! As match(), over the listed templates only: `indices` holds `count` template indices,
  //! strictly ascending, each < size() (std::invalid_argument otherwise). The result is what
  //! match()'s per-template results restricted to them give (the same prefilter, the lowest SAD,
  //! ties to the lowest index, then offset); templates_read counts the listed templates whose
  //! pixels were read: those that passed the prefilter (reference, vulkan), fewer where the cpu
  //! backend's pruning bound shows that a template cannot win. Exact: identical on every backend.
  //! An index has already chosen the candidates (sequence view cells, `search = indexed`), so a
  //! frame costs O(count), not O(size()). Vulkan compares the listed templates on the device and
  //! returns one (SAD, offset) pair each (vulkan/sad_listed.cpp).
  virtual SadMatch match_among(const std::uint8_t* query, const SadQuery& options,
                               const std::uint32_t* indices, std::size_t count) = 0;

  //! Dense similarity matrix: out[i * size() + t] = best SAD of query i against template t
  //! over all offsets (no prefilter). queries: count * width*height bytes.
  virtual void similarity(const std::uint8_t* queries, std::size_t count, std::uint32_t* out) = 0;

  //! similarity()'s row for one query over stretches of templates: for each of the `count`
  //! ranges in turn, the best SAD of `query` against each of its templates over all offsets (no
  //! prefilter), written one after another into out (sum of the ranges' counts). Throws
  //! std::out_of_range for a range beyond size(). The indexed sequence search asks for the
  //! stretches its windows read, so a frame costs O(what they hold), not O(size()). Vulkan
  //! compares them on the device and returns only the SADs (vulkan/sad_stretches.cpp).
  virtual void min_sads(const std::uint8_t* query, const StoreRange* ranges, std::size_t count,
                        std::uint32_t* out) = 0;

  //! Copies templates first, ..., first + count - 1 into `out` as append() took them (count *
  //! width*height bytes), so a caller that saves them needs no copy of its own. Throws
  //! std::out_of_range beyond size(). Vulkan reads them back from the device.
  virtual void read(std::size_t first, std::size_t count, std::uint8_t* out) = 0;

 protected:
  explicit SadTemplateStore(const SadShape& shape) : shape_(shape) {}
  SadShape shape_;
};

//! The best SAD of one pair of templates (each width*height bytes, row-major) over every offset
//! of `shape`: what similarity() gives for that pair. The host fallbacks' comparison.
std::uint32_t best_sad(const SadShape& shape, const std::uint8_t* query,
                       const std::uint8_t* stored);

}  // namespace ratslam::engine
