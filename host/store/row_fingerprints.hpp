// RowFingerprints: a 64-bit fingerprint of each row a store last wrote of a table whose rows
// change in place (experiences: relaxation moves them; pose-cell views: their decay), so that a
// save rewrites only the rows whose values changed since the last save, and costs 8 bytes a row
// and a few multiplications per row to find them (docs/map-store.md, "Saving").
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <utility>
#include <vector>

namespace ratslam::store {

class RowFingerprints {
 public:
  //! The fingerprint of a row's numbers (their bits, in order). Two rows that differ in any
  //! bit get different fingerprints but for a chance of about 2^-64.
  static std::uint64_t of(std::initializer_list<double> values) {
    std::uint64_t h = 0x243F6A8885A308D3ULL;
    for (double v : values) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &v, sizeof bits);
      h = (h ^ bits) * 0x9E3779B97F4A7C15ULL;
      h ^= h >> 29;
    }
    return h;
  }

  //! True when row `id` is not saved yet or was saved with another fingerprint; the new one is
  //! kept as pending until commit().
  bool changed(std::size_t id, std::uint64_t fingerprint) {
    if (id < saved_.size() && saved_[id] == fingerprint) return false;
    pending_.emplace_back(id, fingerprint);
    return true;
  }
  //! The pending fingerprints become the saved ones (the save's transaction committed).
  void commit() {
    for (const auto& [id, fingerprint] : pending_) {
      if (id >= saved_.size()) saved_.resize(id + 1, 0);
      saved_[id] = fingerprint;
    }
    pending_.clear();
  }
  //! Forgets the pending ones (the save failed: the store holds the rows as before it).
  void discard() { pending_.clear(); }
  std::size_t pending() const { return pending_.size(); }

 private:
  std::vector<std::uint64_t> saved_;
  std::vector<std::pair<std::size_t, std::uint64_t>> pending_;
};

}  // namespace ratslam::store
