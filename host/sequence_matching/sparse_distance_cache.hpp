// SparseDistanceCache: one query frame's distances (or enhanced distances) to the stored frames
// the indexed search has needed so far (indexed_sequence_search.hpp), in chunks of 64
// consecutive frames: the windows read runs of consecutive frames, so a run costs one hash
// lookup per chunk, not one per frame.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>

namespace ratslam::sequence_matching {

class SparseDistanceCache {
 public:
  static constexpr std::size_t kChunk = 64;

  bool has(std::size_t i) { return chunk(i, false) && (last_->have >> (i % kChunk) & 1u); }
  //! The distance of frame i (has(i) must hold).
  float get(std::size_t i) { return chunk(i, false)->value[i % kChunk]; }
  void set(std::size_t i, float d) {
    Chunk* c = chunk(i, true);
    c->value[i % kChunk] = d;
    c->have |= std::uint64_t{1} << (i % kChunk);
  }

 private:
  struct Chunk {
    std::array<float, kChunk> value{};
    std::uint64_t have = 0;  // bit k: value[k] is set
  };
  // The chunk holding frame i (made when `make`; else null when there is none). The last one
  // found is kept (the map's elements do not move).
  Chunk* chunk(std::size_t i, bool make) {
    const std::size_t key = i / kChunk;
    if (last_ && last_key_ == key) return last_;
    if (make) {
      last_ = &chunks_[key];
    } else {
      const auto found = chunks_.find(key);
      if (found == chunks_.end()) return nullptr;
      last_ = &found->second;
    }
    last_key_ = key;
    return last_;
  }

  std::unordered_map<std::size_t, Chunk> chunks_;
  Chunk* last_ = nullptr;
  std::size_t last_key_ = 0;
};

}  // namespace ratslam::sequence_matching
