// The distance of one descriptor to one other, in DistanceColumnStore's units (the same value
// its column holds for that pair): for 8-bit templates the best SAD over the template shifts
// (sad_match.hpp's geometry, an exact integer) / (255 * compared pixels); for float vectors the
// L2 distance. The indexed search computes only the pairs its windows need.
#pragma once

#include <cstddef>
#include <cstdint>

#include "sequence_matching/frame_descriptor.hpp"

namespace ratslam::sequence_matching {

//! An 8-bit layout's SAD-to-distance factor, 1 / (255 * compared pixels): what a backend that
//! computes the distances itself is given (SequenceSearch::push_sad_column, the windowed search).
double sad_scale(const DescriptorLayout& layout);

//! An 8-bit layout's best SAD (engine::best_sad, SadTemplateStore::min_sads) in the column's
//! units: sad / (255 * compared pixels), rounded to float as the column rounds it.
float sad_distance(const DescriptorLayout& layout, std::uint32_t sad);

//! sad_distance of each of n SADs into out[0, n), the factor computed once.
void sad_distances(const DescriptorLayout& layout, const std::uint32_t* sads, std::size_t n,
                   float* out);

//! layout.bytes: best_sad / (255 * compared pixels); else the L2 distance of two
//! layout.dimension-float vectors (summed in double; the column's float sum may differ in the
//! last digits).
float descriptor_distance(const DescriptorLayout& layout, const void* query, const void* stored);

}  // namespace ratslam::sequence_matching
