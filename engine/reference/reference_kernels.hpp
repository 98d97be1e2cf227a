// Internal: the reference backend's kernels, one per file with the kernel's stem
// (sad_match.cpp, gist_distance.cpp, posecell_step.cpp, contrast_enhancement.cpp,
// sequence_search.cpp). Plain scalar double-precision loops,
// written to be obviously correct: the other backends are tested against them.
#pragma once

#include <cstddef>
#include <memory>

#include "ratslam/engine/gist_distance.hpp"
#include "ratslam/engine/posecell_step.hpp"
#include "ratslam/engine/sad_match.hpp"
#include "ratslam/engine/sequence_search.hpp"

namespace ratslam::engine::reference {

//! Row-major copy of every template; OpenRatSLAM's loop. Throws std::invalid_argument on a bad
//! shape.
std::unique_ptr<SadTemplateStore> make_sad_store(const SadShape& shape);
//! Squared L2 accumulated in double. Throws std::invalid_argument if dimension is 0.
std::unique_ptr<GistStore> make_gist_store(std::size_t dimension);
//! Dense gather over the wrapped grid. Throws std::invalid_argument on bad params.
void posecell_step(double* grid, const PoseCellStepParams& params);

//! The enhancement of sequence_search.hpp: n distances -> n enhanced values (window ±radius).
void contrast_enhancement(const float* distances, std::size_t n, int radius, float* enhanced);
//! Resident columns as host vectors; the search walks every line. Throws std::invalid_argument
//! on bad params.
std::unique_ptr<SequenceSearch> make_sequence_search(const SequenceSearchParams& params);

// Shared with the cpu backend (the same definition, sequence_search.hpp; the column check is
// column_check.hpp).
//! The best end in [begin, end) (lowest score, then lowest j) and the second score outside
//! ±uniqueness_radius of it.
SequenceResult best_and_second(const float* scores, std::size_t begin, std::size_t end,
                               int uniqueness_radius);

}  // namespace ratslam::engine::reference
