// VulkanWindowSequenceSearch (window_sequence_search.hpp on vulkan): one submission a search.
// The windows' ends [a, b) are widened to the entries their lines and enhancement read, [a -
// longest offset - R, b - 1 + R] within [0, n_0), and overlapping ones merged into disjoint raw
// segments, laid out one after another (T positions). sad_stretches.comp writes each query
// frame's SADs over the segments (L rows of T: every query frame over every segment, which costs
// a little more than each column's own reach and needs one table); window_enhancement.comp
// enhances each row over its segments, window_lines.comp scores every window end, and
// window_reduce.comp picks the best and second end. Nothing of it comes back but the result
// (20 bytes) and, when asked, the scores.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "vulkan/chunk_naming.hpp"
#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct WindowEnhancePush {  // shaders/window_enhancement.comp `Push`
  std::uint32_t group_base;
  std::uint32_t positions;
  std::uint32_t columns;
  std::uint32_t segments_at;
  std::uint32_t segments;
  std::uint32_t radius;
  float scale;
};

struct WindowLinesPush {  // shaders/window_lines.comp `Push`
  std::uint32_t group_base;
  std::uint32_t ends;
  std::uint32_t positions;
  std::uint32_t windows_at;
  std::uint32_t windows;
  std::uint32_t segments_at;
};

struct WindowReducePush {  // shaders/window_reduce.comp `Push`
  std::uint32_t group_base;
  std::uint32_t ends;
  std::uint32_t windows_at;
  std::uint32_t windows;
  std::uint32_t segments_at;
  std::uint32_t radius;
};

constexpr std::uint32_t kNoWindowEnd = 0xFFFFFFFFu;

const SequenceSearchParams& checked_window_params(const SequenceSearchParams& params) {
  params.validate();
  return params;
}

}  // namespace

VulkanWindowSequenceSearch::VulkanWindowSequenceSearch(std::shared_ptr<Context> context,
                                                       VulkanSadStore& store,
                                                       const SequenceSearchParams& params)
    : WindowSequenceSearch(checked_window_params(params)),
      context_(std::move(context)),
      store_(&store),
      length_(static_cast<std::size_t>(params.length)),
      offsets_(params.line_offsets()),
      commands_(*context_),
      enhance_(*context_, Kernel::kWindowEnhancement, {context_->limits().local_size}, 3,
               sizeof(WindowEnhancePush)),
      lines_(*context_, Kernel::kWindowLines,
             {context_->limits().local_size, static_cast<std::uint32_t>(length_),
              static_cast<std::uint32_t>(params.speeds.size())},
             4, sizeof(WindowLinesPush)),
      reduce_(*context_, Kernel::kWindowReduce, {context_->limits().local_size}, 4,
              sizeof(WindowReducePush)),
      pending_(length_, 0),
      lengths_(length_, 0),
      tables_(*context_, MemoryUse::kDevice, "window_search.tables", false),
      raw_(*context_, MemoryUse::kDevice, "window_search.raw", false),
      enhanced_(*context_, MemoryUse::kDevice, "window_search.enhanced", false),
      scores_(*context_, MemoryUse::kDevice, "window_search.scores", false),
      result_(*context_, 5 * sizeof(std::uint32_t), MemoryUse::kReadback, "window_search.result"),
      scores_readback_(*context_, MemoryUse::kReadback, "window_search.scores_read", false) {
  max_offset_ = *std::max_element(offsets_.begin(), offsets_.end());
  const VkDeviceSize image = VkDeviceSize{store_->stride_words()} * 4u;
  ring_ = Buffer(*context_, image * length_, MemoryUse::kDevice, "window_search.ring");
  ring_staging_ = Buffer(*context_, image * length_, MemoryUse::kUpload, "window_search.ring_up");
  const VkDeviceSize offset_bytes = offsets_.size() * sizeof(std::int32_t);
  offsets_buffer_ = Buffer(*context_, offset_bytes, MemoryUse::kDevice, "window_search.offsets");
  Buffer up(*context_, offset_bytes, MemoryUse::kUpload, "window_search.offsets_up");
  std::memcpy(up.mapped(), offsets_.data(), offset_bytes);
  VkCommandBuffer cmd = commands_.begin();
  copy_buffer(cmd, up, 0, offsets_buffer_, 0, offset_bytes);
  commands_.submit_and_wait();
}

void VulkanWindowSequenceSearch::push_query(const std::uint8_t* query, std::size_t n) {
  if (n == 0 || n > store_->size())
    throw std::invalid_argument("WindowSequenceSearch::push_query: compared with " +
                                std::to_string(n) + " templates of " +
                                std::to_string(store_->size()));
  newest_ = queries_ == 0 ? 0 : (newest_ + 1) % length_;
  const std::size_t words = store_->stride_words();
  store_->pack_query(query, static_cast<std::uint32_t*>(ring_staging_.mapped()) + newest_ * words);
  pending_[newest_] = 1;
  lengths_[newest_] = n;
  queries_ = std::min(queries_ + 1, length_);
}

WindowSearchResult VulkanWindowSequenceSearch::search(const SequenceWindow* windows,
                                                      std::size_t count, double scale,
                                                      std::vector<float>* scores) {
  if (queries_ < length_)
    throw std::logic_error("WindowSequenceSearch::search: " + std::to_string(queries_) + " of " +
                           std::to_string(length_) + " queries pushed");
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw std::invalid_argument("WindowSequenceSearch::search: scale " + std::to_string(scale));
  const std::size_t n0 = lengths_[newest_];
  for (std::size_t w = 0; w < count; ++w)
    if (windows[w].begin >= windows[w].end || windows[w].end > n0 ||
        (w > 0 && windows[w].begin < windows[w - 1].end))
      throw std::invalid_argument("WindowSequenceSearch::search: window " + std::to_string(w) +
                                  " [" + std::to_string(windows[w].begin) + ", " +
                                  std::to_string(windows[w].end) +
                                  ") is empty, out of order or beyond the newest query's " +
                                  std::to_string(n0) + " templates");
  WindowSearchResult out;
  if (scores) scores->clear();
  if (count == 0) return out;

  // Tables: the columns' lengths (k = 0 the newest), the raw segments, the windows.
  const auto radius = static_cast<std::size_t>(params_.enhancement_radius);
  const auto reach_back = static_cast<std::size_t>(max_offset_) + radius;
  std::vector<std::uint32_t> table(length_);
  for (std::size_t k = 0; k < length_; ++k)
    table[k] = static_cast<std::uint32_t>(lengths_[(newest_ + length_ - k) % length_]);
  std::vector<StoreRange> segments;
  std::vector<std::uint32_t> window_segment(count);
  std::size_t ends = 0;
  for (std::size_t w = 0; w < count; ++w) {
    const std::size_t lo = windows[w].begin > reach_back ? windows[w].begin - reach_back : 0;
    const std::size_t hi = std::min(n0 - 1, windows[w].end - 1 + radius);
    if (!segments.empty() && lo <= segments.back().first + segments.back().count)
      segments.back().count = std::max(segments.back().count, hi + 1 - segments.back().first);
    else
      segments.push_back({lo, hi + 1 - lo});
    window_segment[w] = static_cast<std::uint32_t>(segments.size() - 1);
    ends += windows[w].end - windows[w].begin;
  }
  const std::size_t segments_at = table.size();
  std::size_t positions = 0;
  for (const StoreRange& s : segments) {
    table.push_back(static_cast<std::uint32_t>(s.first));
    table.push_back(static_cast<std::uint32_t>(positions));
    table.push_back(static_cast<std::uint32_t>(s.count));
    positions += s.count;
  }
  const std::size_t windows_at = table.size();
  for (std::size_t w = 0, e = 0; w < count; ++w) {
    table.push_back(static_cast<std::uint32_t>(windows[w].begin));
    table.push_back(static_cast<std::uint32_t>(e));
    table.push_back(window_segment[w]);
    e += windows[w].end - windows[w].begin;
  }
  const VkDeviceSize max_bytes = context_->limits().max_buffer_bytes;
  if (positions > store_->max_stretch_entries() ||
      VkDeviceSize{positions} * length_ * 4 > max_bytes)
    throw std::invalid_argument("WindowSequenceSearch::search: windows reaching " +
                                std::to_string(positions) + " entries, beyond one dispatch's");

  // Buffers first (a growth replaces a buffer; none is referenced by a recording yet).
  const VkDeviceSize table_bytes = table.size() * sizeof(std::uint32_t);
  if (!tables_staging_ || tables_staging_.size() < table_bytes)
    tables_staging_ = Buffer(*context_, std::max<VkDeviceSize>(table_bytes, 4096),
                             MemoryUse::kUpload, "window_search.tables_up");
  std::memcpy(tables_staging_.mapped(), table.data(), table_bytes);
  tables_.reserve(table_bytes, max_bytes, commands_);
  raw_.reserve(VkDeviceSize{positions} * length_ * 4, max_bytes, commands_);
  enhanced_.reserve(VkDeviceSize{positions} * length_ * 4, max_bytes, commands_);
  scores_.reserve(VkDeviceSize{ends} * 4, max_bytes, commands_);
  if (scores) scores_readback_.reserve(VkDeviceSize{ends} * 4, max_bytes, commands_);

  enhance_.reset_sets();
  lines_.reset_sets();
  reduce_.reset_sets();
  VkCommandBuffer cmd = commands_.begin();
  const VkDeviceSize image = VkDeviceSize{store_->stride_words()} * 4u;
  for (std::size_t slot = 0; slot < length_; ++slot)
    if (pending_[slot]) {
      copy_buffer(cmd, ring_staging_, slot * image, ring_, slot * image, image);
      pending_[slot] = 0;
    }
  copy_buffer(cmd, tables_staging_, 0, tables_.buffer(), 0, table_bytes);
  // The copies above -> the shaders (record_stretches' own barrier follows its table copy).
  store_->record_stretches(cmd, ring_, static_cast<std::uint32_t>(length_),
                           static_cast<std::uint32_t>(newest_), static_cast<std::uint32_t>(length_),
                           segments.data(), segments.size(), raw_.buffer(), positions);
  const std::uint32_t local = context_->limits().local_size;
  // Each kernel's writes -> the next one's reads.
  auto compute_to_compute = [&] {
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  };
  compute_to_compute();
  const WindowEnhancePush enhance{0,
                                  static_cast<std::uint32_t>(positions),
                                  static_cast<std::uint32_t>(length_),
                                  static_cast<std::uint32_t>(segments_at),
                                  static_cast<std::uint32_t>(segments.size()),
                                  static_cast<std::uint32_t>(radius),
                                  static_cast<float>(scale)};
  enhance_.bind(cmd, enhance_.make_set({&raw_.buffer(), &tables_.buffer(), &enhanced_.buffer()}),
                &enhance, sizeof(enhance));
  dispatch_sliced(cmd, enhance_, ceil_div(positions * length_, local));
  compute_to_compute();
  const WindowLinesPush lines{0,
                              static_cast<std::uint32_t>(ends),
                              static_cast<std::uint32_t>(positions),
                              static_cast<std::uint32_t>(windows_at),
                              static_cast<std::uint32_t>(count),
                              static_cast<std::uint32_t>(segments_at)};
  lines_.bind(cmd,
              lines_.make_set(
                  {&enhanced_.buffer(), &tables_.buffer(), &offsets_buffer_, &scores_.buffer()}),
              &lines, sizeof(lines));
  dispatch_sliced(cmd, lines_, ceil_div(ends, local));
  compute_to_compute();
  const WindowReducePush reduce{0,
                                static_cast<std::uint32_t>(ends),
                                static_cast<std::uint32_t>(windows_at),
                                static_cast<std::uint32_t>(count),
                                static_cast<std::uint32_t>(segments_at),
                                static_cast<std::uint32_t>(params_.uniqueness_radius)};
  reduce_.bind(cmd,
               reduce_.make_set({&scores_.buffer(), &tables_.buffer(), &raw_.buffer(), &result_}),
               &reduce, sizeof(reduce));
  dispatch_sliced(cmd, reduce_, 1);
  context_->count_shader_readback(result_.size());
  if (scores) {
    // The scores' writes -> their copy for the host.
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    copy_buffer(cmd, scores_.buffer(), 0, scores_readback_.buffer(), 0, VkDeviceSize{ends} * 4);
  }
  // The result's (and the scores' copy's) writes -> the host's reads after the fence.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                 VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  commands_.submit_and_wait();

  const auto* r = static_cast<const std::uint32_t*>(result_.mapped());
  if (r[0] != kNoWindowEnd) {
    out.result.end = r[0];
    std::memcpy(&out.result.score, &r[1], sizeof(float));
    out.sad_at_end = r[4];
    if (r[2] != kNoWindowEnd) {
      out.result.second_end = r[2];
      std::memcpy(&out.result.second_score, &r[3], sizeof(float));
    }
  }
  if (scores) {
    const auto* s = static_cast<const float*>(scores_readback_.buffer().mapped());
    scores->assign(s, s + ends);
  }
  return out;
}

}  // namespace ratslam::engine::vulkan
