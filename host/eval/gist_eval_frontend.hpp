// "gist" for `ratslam eval`: the Gist of every frame is computed once (full image, no crop);
// replay(t) runs fresh GSOM view cells with novelty_threshold = t over the stored descriptors.
// The sweep therefore varies the GSOM novelty threshold (squared L2 between unit Gist vectors),
// not a SAD threshold: use a sweep range of its own (e.g. --thresholds 0.005:0.2:40).
#pragma once

#include <memory>

#include "eval/eval_frontend.hpp"
#include "frontends/gsom_view_cells.hpp"

namespace ratslam::eval {

std::unique_ptr<EvalFrontEnd> make_gist_eval_frontend(const frontends::GsomParams& params = {});

}  // namespace ratslam::eval
