// The candidate index of indexed sequence search (sequence_index.hpp) on hnswlib.
#include "sequence_matching/sequence_index.hpp"

#include <hnswlib/hnswlib.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace ratslam::sequence_matching {
namespace {

constexpr std::uint64_t kQuery = std::numeric_limits<std::uint64_t>::max();
constexpr std::size_t kLinks = 16;            // hnswlib's M: links per node and layer
constexpr std::size_t kBuildCandidates = 64;  // ef_construction
constexpr std::size_t kSeed = 100;            // fixed: the same frames give the same graph
constexpr std::size_t kFirstCapacity = 1024;  // graph slots before the first growth

// a . b with eight independent partial sums (so the compiler may vectorise without reordering).
float dot(const float* a, const float* b, std::size_t n) {
  float lanes[8] = {};
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (std::size_t l = 0; l < 8; ++l) lanes[l] += a[i + l] * b[i + l];
  float sum = 0.0f;
  for (; i < n; ++i) sum += a[i] * b[i];
  for (float l : lanes) sum += l;
  return sum;
}

}  // namespace

// hnswlib's space: items are frame numbers (8 bytes), the query is kQuery; the distance of two
// ends is the sum of their F frames' cosine distances, frame by frame backwards.
struct SequenceIndex::Space final : hnswlib::SpaceInterface<float> {
  const SequenceIndex* index = nullptr;
  std::size_t get_data_size() override { return sizeof(std::uint64_t); }
  hnswlib::DISTFUNC<float> get_dist_func() override { return &distance; }
  void* get_dist_func_param() override { return this; }

  const float* frame(std::uint64_t end, std::size_t back) const {
    if (end == kQuery) return index->queries_[back].data();
    // An end with fewer than F frames before it repeats frame 0 (every end is retrievable).
    return index->vectors_.data() + (end > back ? end - back : 0) * index->dimension_;
  }
  static float distance(const void* a, const void* b, const void* param) {
    const auto* self = static_cast<const Space*>(param);
    std::uint64_t ea, eb;
    std::memcpy(&ea, a, sizeof(ea));
    std::memcpy(&eb, b, sizeof(eb));
    float sum = 0.0f;
    for (std::size_t f = 0; f < self->index->frames_; ++f)
      sum += 1.0f - dot(self->frame(ea, f), self->frame(eb, f), self->index->dimension_);
    return sum;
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
  vectors_.insert(vectors_.end(), vector.begin(), vector.end());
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
    }
    const std::uint64_t end = inserted_;
    graph_->addPoint(&end, end);
  }
}

void SequenceIndex::push_query(const std::vector<float>& vector) {
  if (vector.size() != dimension_)
    throw std::invalid_argument("SequenceIndex: a query vector of the wrong size");
  queries_.push_front(vector);
  if (queries_.size() > frames_) queries_.pop_back();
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
  return vectors_.capacity() * sizeof(float) + graph;
}

}  // namespace ratslam::sequence_matching
