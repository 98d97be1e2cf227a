// `ratslam eval --frontend semantic`: the semantic-pixel view cells (Deng et al. 2023) with the
// offline detectors (HOG people + OpenCV cascades, detection/detector_factory.hpp) unless other
// detector options are given. Detection and encoding run once per frame in add_frame; replay
// makes the decisions of fresh SemanticViewCells on the stored templates and boxes.
#pragma once

#include <memory>

#include "detection/detector_factory.hpp"
#include "eval/eval_frontend.hpp"
#include "frontends/semantic_view_cells.hpp"

namespace ratslam::eval {

std::unique_ptr<EvalFrontEnd> make_semantic_eval_frontend(
    const SystemConfig& config, const detection::DetectorOptions& detector = {},
    const frontends::SemanticParams& params = {});

}  // namespace ratslam::eval
