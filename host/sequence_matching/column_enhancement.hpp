// The reference's contrast enhancement of a stretch of one distance column, as the indexed
// search computes it for the entries its windows read (indexed_sequence_search.hpp).
#pragma once

namespace ratslam::sequence_matching {

//! Entries [from, to] of a column of n distances, enhanced as the reference does
//! (sequence_search.hpp's contrast_enhancement): entry i becomes (d_i - mean) / std over the
//! entries within ±radius of i, truncated at the column's ends, the mean and the squares summed
//! in double in window order (0 when the std is ~0). raw[w - raw_lo] is entry w for every w
//! those windows read; out[i - from] receives entry i. Each value is bit for bit the
//! reference's: entries whose window is whole are computed four at a time, one per lane, each
//! lane adding its window in the same order as one entry at a time would.
void enhance_entries(const float* raw, long long raw_lo, long long n, long long radius,
                     long long from, long long to, float* out);

}  // namespace ratslam::sequence_matching
