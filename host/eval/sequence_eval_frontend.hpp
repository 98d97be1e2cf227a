// The `ratslam eval --sequence L` front end: sequence view cells (sequence_view_cells.hpp) over
// another front end, evaluated over a sweep of the uniqueness threshold.
//
// The sequence search of a frame does not depend on any decision (every frame's descriptor is
// stored), so add_frame runs it once per frame. replay(u) then declares the frames whose
// uniqueness reaches u recognised, and replays the inner front end at its own configured
// threshold on the others only (the frames a sequence decided never reach its view cells), which
// is what SequenceViewCells with uniqueness_threshold = u decides online.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "eval/eval_frontend.hpp"
#include "ratslam/engine/backend.hpp"
#include "sequence_matching/distance_column_store.hpp"
#include "sequence_matching/frame_descriptor_encoder.hpp"
#include "sequence_matching/sequence_view_cells.hpp"

namespace ratslam::eval {

//! The default sweep of the uniqueness threshold (sequence_params.hpp's units).
inline constexpr const char* kDefaultSequenceThresholds = "0:3:61";

//! The descriptor encoder of the front end with a configuration's parameters.
using EncoderMaker =
    std::function<std::unique_ptr<sequence_matching::FrameDescriptorEncoder>(const SystemConfig&)>;

//! Sequence view cells over `inner` (front end `frontend`'s, with `config`) matching the
//! descriptors `make_encoder` encodes; the search runs on a cpu backend. config.sequence must be
//! enabled. make_encoder's exceptions (a front end without a sequence descriptor) pass through.
//! (By front-end name: eval::make_sequence_eval_frontend in registry/frontend_registry.hpp.)
std::unique_ptr<EvalFrontEnd> make_sequence_eval_frontend(const std::string& frontend,
                                                          std::unique_ptr<EvalFrontEnd> inner,
                                                          EncoderMaker make_encoder,
                                                          const SystemConfig& config);

}  // namespace ratslam::eval
