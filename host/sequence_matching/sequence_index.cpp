// The candidate index of indexed sequence search (sequence_index.hpp) on hnswlib.
#include "sequence_matching/sequence_index.hpp"

// hnswlib's SSE path only adds prefetches here (our distance is our own, Space below): of the
// next neighbour's item and visited mark while the current one is compared, which at a million
// frames hides part of the graph's cache misses. Without it under AddressSanitizer: to find the
// next neighbour it reads one link past the end of a full link list (4 bytes beyond an upper
// layer's allocation, only ever used as a prefetch address), which ASan reports.
#if defined(__SANITIZE_ADDRESS__)
#define NO_MANUAL_VECTORIZATION
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NO_MANUAL_VECTORIZATION
#endif
#endif
#include <hnswlib/hnswlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace ratslam::sequence_matching {
namespace {

constexpr std::uint64_t kQuery = std::numeric_limits<std::uint64_t>::max();
constexpr std::size_t kLinks = 16;            // hnswlib's M: links per node and layer
constexpr std::size_t kBuildCandidates = 64;  // ef_construction
constexpr std::size_t kSeed = 100;            // fixed: the same frames give the same graph
constexpr std::size_t kFirstCapacity = 1024;  // graph slots before the first growth

// The quantised vectors' scale: a unit vector's values times 127, rounded (int8).
constexpr float kScale = 127.0f;

// Built for AVX-512 (x86-64-v4), AVX2 and baseline x86-64, picked at load time (as
// engine/cpu/sad_match.cpp). The graph's distances are ~13 % of a frame's CPU at a million frames;
// the AVX-512 form took 0.17 ms off the sequence part there (docs/performance.md).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RATSLAM_DOT_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define RATSLAM_DOT_CLONES
#endif

// a . b of two quantised vectors, exact in int32 (at most 127^2 * n; n <= 65536 would fit).
RATSLAM_DOT_CLONES std::int32_t dot(const std::int8_t* a, const std::int8_t* b, std::size_t n) {
  std::int32_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += static_cast<std::int32_t>(a[i]) * b[i];
  return sum;
}

std::vector<std::int8_t> quantise(const std::vector<float>& v) {
  std::vector<std::int8_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    out[i] = static_cast<std::int8_t>(std::lround(std::clamp(v[i], -1.0f, 1.0f) * kScale));
  return out;
}

// hnswlib keeps a label -> id map for updates and deletions, neither of which the index does:
// an item's label is its id (ends are inserted once, in frame order; load_graph checks it), and
// searches read labels from the level-0 block. The map (a node and a bucket per item; 22 bytes a
// frame less resident at 300k frames, docs/performance.md) is dropped after every insertion and
// load.
void forget_labels(hnswlib::HierarchicalNSW<float>& graph) {
  std::unordered_map<hnswlib::labeltype, hnswlib::tableint>().swap(graph.label_lookup_);
}

}  // namespace

// hnswlib's space: items are frame numbers (8 bytes), the query is kQuery; the distance of two
// ends is the sum of their F frames' cosine distances, frame by frame backwards.
struct SequenceIndex::Space final : hnswlib::SpaceInterface<float> {
  const SequenceIndex* index = nullptr;
  std::size_t get_data_size() override { return sizeof(std::uint64_t); }
  hnswlib::DISTFUNC<float> get_dist_func() override { return &distance; }
  void* get_dist_func_param() override { return this; }

  const std::int8_t* frame(std::uint64_t end, std::size_t back) const {
    if (end == kQuery) return index->queries_[back].data();
    // An end with fewer than F frames before it repeats frame 0 (every end is retrievable).
    return index->vectors_.data() + (end > back ? end - back : 0) * index->dimension_;
  }
  // An end's F frames as one contiguous run, oldest first; null for an end with fewer than F
  // frames before it (those repeat frame 0).
  const std::int8_t* run(std::uint64_t end) const {
    if (end == kQuery) return index->query_run_.empty() ? nullptr : index->query_run_.data();
    if (end + 1 < index->frames_) return nullptr;
    return index->vectors_.data() + (end + 1 - index->frames_) * index->dimension_;
  }
  // The end an item pointer names. An item of the graph is its end: internal ids are given in
  // insertion order, which is frame order, so its place in hnswlib's level-0 block says which
  // end it is without reading it (a cache miss per distance at a million frames); a pointer
  // from elsewhere (the query, the end being inserted) holds its end.
  std::uint64_t end_at(const void* item) const {
    if (const hnswlib::HierarchicalNSW<float>* graph = index->graph_.get()) {
      const auto at = reinterpret_cast<std::uintptr_t>(item);
      const auto block = reinterpret_cast<std::uintptr_t>(graph->data_level0_memory_);
      const std::size_t size = graph->size_data_per_element_;
      if (at >= block + graph->offsetData_ && at < block + graph->max_elements_ * size)
        return (at - block - graph->offsetData_) / size;
    }
    std::uint64_t end = 0;
    std::memcpy(&end, item, sizeof(end));
    return end;
  }
  static float distance(const void* a, const void* b, const void* param) {
    const auto* self = static_cast<const Space*>(param);
    const std::uint64_t ea = self->end_at(a), eb = self->end_at(b);
    // One dot product over the runs where both are contiguous (the same exact integer sum).
    const std::int8_t* ra = self->run(ea);
    const std::int8_t* rb = self->run(eb);
    std::int32_t sum = 0;
    if (ra && rb)
      sum = dot(ra, rb, self->index->frames_ * self->index->dimension_);
    else
      for (std::size_t f = 0; f < self->index->frames_; ++f)
        sum += dot(self->frame(ea, f), self->frame(eb, f), self->index->dimension_);
    return static_cast<float>(self->index->frames_) - static_cast<float>(sum) / (kScale * kScale);
  }
};

SequenceIndex::SequenceIndex(std::size_t dimension, int frames)
    : dimension_(dimension),
      frames_(static_cast<std::size_t>(frames)),
      space_(std::make_unique<Space>()) {
  if (dimension < 1 || frames < 1)
    throw std::invalid_argument("SequenceIndex: dimension and frames must be >= 1");
  space_->index = this;
}

SequenceIndex::~SequenceIndex() = default;

void SequenceIndex::add_frame(const std::vector<float>& vector) {
  if (vector.size() != dimension_)
    throw std::invalid_argument("SequenceIndex: a frame vector of the wrong size");
  const std::vector<std::int8_t> q = quantise(vector);
  vectors_.insert(vectors_.end(), q.begin(), q.end());
}

void SequenceIndex::make_retrievable(std::size_t n) {
  n = std::min(n, frames_stored());
  for (; inserted_ < n; ++inserted_) {
    if (!graph_) {
      capacity_ = kFirstCapacity;
      graph_ = std::make_unique<hnswlib::HierarchicalNSW<float>>(space_.get(), capacity_, kLinks,
                                                                 kBuildCandidates, kSeed);
    }
    if (graph_->cur_element_count == capacity_) {
      capacity_ *= 2;
      graph_->resizeIndex(capacity_);
      // Read at random by every query: its pages touched from now on are huge ones (the ones
      // already there are left to the kernel's background collapse, not copied in a frame).
      engine::advise_huge_pages(graph_->data_level0_memory_,
                                capacity_ * graph_->size_data_per_element_, false);
    }
    const std::uint64_t end = inserted_;
    graph_->addPoint(&end, end);
    forget_labels(*graph_);
  }
}

void SequenceIndex::push_query(const std::vector<float>& vector) {
  if (vector.size() != dimension_)
    throw std::invalid_argument("SequenceIndex: a query vector of the wrong size");
  queries_.push_front(quantise(vector));
  if (queries_.size() > frames_) queries_.pop_back();
  query_run_.clear();
  if (queries_.size() == frames_)
    for (std::size_t f = frames_; f-- > 0;)
      query_run_.insert(query_run_.end(), queries_[f].begin(), queries_[f].end());
}

void SequenceIndex::clear_queries() {
  queries_.clear();
  query_run_.clear();
}

std::vector<std::size_t> SequenceIndex::nearest(std::size_t k, std::size_t ef) {
  std::vector<std::size_t> out;
  if (!graph_ || graph_->cur_element_count == 0 || queries_.size() < frames_ || k == 0) return out;
  graph_->setEf(std::max(ef, k));
  auto found = graph_->searchKnn(&kQuery, k);
  out.resize(found.size());
  // The queue gives the farthest first.
  for (std::size_t i = found.size(); !found.empty(); found.pop())
    out[--i] = static_cast<std::size_t>(found.top().second);
  return out;
}

std::size_t SequenceIndex::bytes() const {
  std::size_t graph = 0;
  if (graph_) {
    // Level 0 (links, item, label), the per-node lock and level, the upper layers' pointers.
    graph = capacity_ *
            (graph_->size_data_per_element_ + sizeof(std::mutex) + sizeof(int) + sizeof(void*));
  }
  return vectors_.capacity() + graph;
}

SequenceIndex::GraphState SequenceIndex::save_graph(const std::string& path) const {
  if (!graph_ || inserted_ == 0)
    throw std::logic_error("SequenceIndex::save_graph: no end is retrievable yet");
  graph_->saveIndex(path);
  GraphState state;
  state.retrievable = inserted_;
  state.capacity = capacity_;
  std::ostringstream generator;
  generator << graph_->level_generator_;
  state.level_generator = generator.str();
  return state;
}

void SequenceIndex::load_graph(const std::string& path, const GraphState& state) {
  if (inserted_ != 0)
    throw std::invalid_argument("SequenceIndex::load_graph: ends are retrievable already");
  if (state.retrievable == 0 || state.retrievable > frames_stored() ||
      state.capacity < state.retrievable)
    throw std::invalid_argument("SequenceIndex::load_graph: a graph of " +
                                std::to_string(state.retrievable) + " ends (" +
                                std::to_string(state.capacity) + " slots) for " +
                                std::to_string(frames_stored()) + " stored frames");
  std::default_random_engine generator;
  std::istringstream text(state.level_generator);
  text >> generator;
  if (!text) throw std::invalid_argument("SequenceIndex::load_graph: a bad level-generator state");
  auto graph =
      std::make_unique<hnswlib::HierarchicalNSW<float>>(space_.get(), path, false, state.capacity);
  if (graph->M_ != kLinks || graph->ef_construction_ != kBuildCandidates)
    throw std::runtime_error("SequenceIndex::load_graph: " + path +
                             " was built with other graph parameters");
  if (graph->cur_element_count != state.retrievable || graph->max_elements_ != state.capacity)
    throw std::runtime_error("SequenceIndex::load_graph: " + path + " holds " +
                             std::to_string(graph->cur_element_count) + " ends, not " +
                             std::to_string(state.retrievable));
  for (std::size_t i = 0; i < state.retrievable; ++i)
    if (graph->getExternalLabel(static_cast<hnswlib::tableint>(i)) != i)
      throw std::runtime_error("SequenceIndex::load_graph: " + path +
                               " does not hold the ends in frame order");
  graph->level_generator_ = generator;
  forget_labels(*graph);
  engine::advise_huge_pages(graph->data_level0_memory_,
                            state.capacity * graph->size_data_per_element_, true);
  graph_ = std::move(graph);
  inserted_ = state.retrievable;
  capacity_ = state.capacity;
}

}  // namespace ratslam::sequence_matching
