// FrameDescriptor: what sequence matching compares for one frame. A front end's 8-bit template
// (raw, hsi, ft: compared by SAD over the template shifts) or a float vector (gist: compared by
// L2). Which of the two, and its size, is the DescriptorLayout.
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
  //! Bytes or floats per descriptor.
  std::size_t size() const {
    return bytes ? static_cast<std::size_t>(sad_shape.width) * sad_shape.height : dimension;
  }
};

struct FrameDescriptor {
  std::vector<std::uint8_t> bytes;  //!< layout.bytes: width*height row-major
  std::vector<float> values;        //!< !layout.bytes: dimension floats
};

}  // namespace ratslam::sequence_matching
