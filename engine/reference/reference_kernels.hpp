// Internal: the reference backend's kernels, one per file with the kernel's stem
// (sad_match.cpp, gist_distance.cpp, posecell_step.cpp). Plain scalar double-precision loops,
// written to be obviously correct: the other backends are tested against them.
#pragma once

#include <cstddef>
#include <memory>

#include "ratslam/engine/gist_distance.hpp"
#include "ratslam/engine/posecell_step.hpp"
#include "ratslam/engine/sad_match.hpp"

namespace ratslam::engine::reference {

//! Row-major copy of every template; OpenRatSLAM's loop. Throws std::invalid_argument on a bad
//! shape.
std::unique_ptr<SadTemplateStore> make_sad_store(const SadShape& shape);
//! Squared L2 accumulated in double. Throws std::invalid_argument if dimension is 0.
std::unique_ptr<GistStore> make_gist_store(std::size_t dimension);
//! Dense gather over the wrapped grid. Throws std::invalid_argument on bad params.
void posecell_step(double* grid, const PoseCellStepParams& params);

}  // namespace ratslam::engine::reference
