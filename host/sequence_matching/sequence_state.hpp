// The sequence view cells' part of a saved state (ViewCellsState::front_end): the front end's own
// front_end bytes, the descriptor layout, and (map-store format version 3) every stored frame's
// descriptor and the template active at it. From version 4 the frames travel in
// ViewCellsState::frames (the store's `sequence_frames` rows) and this record holds F = 0, so it
// no longer grows with the run; SequenceViewCells::restore reads either.
//
// Layout, little-endian as the map store's byte order says: u64 length of the front end's
// bytes, those bytes; u8 descriptor kind (1 = 8-bit, 0 = float); u64 descriptor size (bytes or
// floats); u64 frame count F; F descriptors back to back; F int32 template ids. A fused
// descriptor (kind 2): u64 bytes and u64 floats per descriptor, u64 F, F * bytes bytes, F *
// floats floats, F int32 template ids. Either is followed by u64 the first frame of the current
// traversal when that is not 0 (records written before it existed end at the template ids).
#pragma once

#include <cstdint>
#include <vector>

#include "sequence_matching/frame_descriptor.hpp"

namespace ratslam::sequence_matching {

struct SequenceFrames {
  std::vector<std::uint8_t> bytes;  //!< F * layout.byte_size() bytes
  std::vector<float> values;        //!< F * layout.value_size() floats
  std::vector<int> template_of_frame;
  //! The first frame of the current traversal (SequenceViewCells::begin_traversal); 0 when the
  //! record predates it.
  std::uint64_t traversal_start = 0;
};

//! front_end (the front end's own bytes) followed by the frames.
std::vector<std::uint8_t> pack_sequence_state(const std::vector<std::uint8_t>& front_end,
                                              const SequenceFrames& frames,
                                              const DescriptorLayout& layout);
//! Splits packed bytes into the front end's own bytes (returned) and the frames. Throws
//! std::invalid_argument for a truncated record, another descriptor kind or size than `layout`,
//! or a template id < 0.
std::vector<std::uint8_t> unpack_sequence_state(const std::vector<std::uint8_t>& packed,
                                                const DescriptorLayout& layout,
                                                SequenceFrames* frames);

}  // namespace ratslam::sequence_matching
