// The memory the sequence search keeps resident: its ring of the L newest enhanced columns, each
// one float per stored entry (frames online, references in batch), on the backend (host memory
// for reference/cpu, a device buffer for vulkan). L x entries x 4 bytes: at L = 1000 and a million
// stored frames, 4 GB. What cannot fit is refused before it is allocated, with the estimate.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ratslam::sequence_matching {

//! L x entries x sizeof(float), the ring's size in bytes (saturating at UINT64_MAX).
std::uint64_t resident_ring_bytes(int length, std::size_t entries);

//! The largest ring accepted: half of this machine's physical memory (the rest is the frames,
//! their descriptors and everything else a run holds). 0 when the memory cannot be read: then
//! no limit is applied.
std::uint64_t resident_ring_limit_bytes();

//! Throws std::invalid_argument when resident_ring_bytes(length, entries) > limit_bytes (0: no
//! limit), naming sequence.length, the entries, the estimate and the limit.
void check_resident_ring(int length, std::size_t entries,
                         std::uint64_t limit_bytes = resident_ring_limit_bytes());

}  // namespace ratslam::sequence_matching
