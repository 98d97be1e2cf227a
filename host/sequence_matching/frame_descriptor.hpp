// FrameDescriptor: what sequence matching compares for one frame. A front end's 8-bit template
// (raw, hsi, ft: compared by SAD over the template shifts) or a float vector (gist: compared by
// L2). Which of the two, and its size, is the DescriptorLayout. A fused descriptor (--frontend
// raw+gist) is several front ends' at once: its layout lists the parts, and the FrameDescriptor
// holds every 8-bit part's bytes back to back in `bytes` and every float part's values back to
// back in `values`, in the order of the parts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ratslam/engine/sad_match.hpp"

namespace ratslam::sequence_matching {

struct DescriptorLayout {
  bool bytes = true;  //!< true: 8-bit template (sad_shape); false: float vector (dimension)
  engine::SadShape sad_shape;  //!< bytes: the SAD geometry (width*height bytes per descriptor)
  std::size_t dimension = 0;   //!< floats per descriptor
  //! A fused descriptor's parts (none of them fused); empty: not fused (bytes, sad_shape and
  //! dimension then say what it is, else they are unused).
  std::vector<DescriptorLayout> parts;
  //! A fused descriptor's weight of each part in its distance ([sequence] fusion_weights;
  //! DistanceColumnStore says how they combine): empty (every part 1) or one per part.
  std::vector<double> part_weights;

  bool fused() const { return !parts.empty(); }
  //! Bytes or floats per descriptor (not fused).
  std::size_t size() const {
    return bytes ? static_cast<std::size_t>(sad_shape.width) * sad_shape.height : dimension;
  }
  //! Bytes of FrameDescriptor::bytes per descriptor (fused: every 8-bit part's).
  std::size_t byte_size() const {
    if (!fused()) return bytes ? size() : 0;
    std::size_t n = 0;
    for (const DescriptorLayout& p : parts) n += p.byte_size();
    return n;
  }
  //! Floats of FrameDescriptor::values per descriptor (fused: every float part's).
  std::size_t value_size() const {
    if (!fused()) return bytes ? 0 : size();
    std::size_t n = 0;
    for (const DescriptorLayout& p : parts) n += p.value_size();
    return n;
  }
};

struct FrameDescriptor {
  std::vector<std::uint8_t> bytes;  //!< layout.bytes: width*height row-major
  std::vector<float> values;        //!< !layout.bytes: dimension floats
};

}  // namespace ratslam::sequence_matching
