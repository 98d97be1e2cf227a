// A TUC dataset (io/tuc_dataset.hpp) as the input of run_sequence: map-only, no images. Each odom2
// message is one frame (the rate OpenRatSLAM runs its pose cells at: one step per odometry
// message, with that message's speeds over the time since the previous one); the frames carry an
// empty image, and LoopCandidateViewCells turns the loop candidates into view matches.
#pragma once

#include <string>

#include "frontends/loop_candidate_view_cells.hpp"
#include "io/tuc_dataset.hpp"
#include "pipeline/sequence_runner.hpp"

namespace ratslam {

//! Sets `input` (frame source and odometry samples) and `options` (view cells, front-end name
//! "tuc_loops") to run `data`, read from `source_name`. The forward speed is vx; vy (a few mm/s
//! of wheel slip on the TUC runs) has no place in RatSLAM's motion model and is dropped. Throws
//! InputError naming the source when it holds fewer than two odom2 lines, ParameterError for a
//! bad threshold.
void use_tuc_dataset(const TucDataset& data, const std::string& source_name,
                     const frontends::LoopCandidateParams& loops, SequenceInput& input,
                     RunOptions& options);

}  // namespace ratslam
