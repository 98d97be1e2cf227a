// The `ratslam eval` front end of the image-stage front ends ("raw", "hsi", "ft", ...): their
// preprocessor (frontends/preprocessed_view_cells.hpp) in front of OpenRatSLAM's templates.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "config/system_config.hpp"
#include "eval/eval_frontend.hpp"
#include "frontends/preprocessed_view_cells.hpp"

namespace ratslam::eval {

//! A fresh preprocessor of a front end with a configuration's parameters (raw: the identity).
using PreprocessorMaker = std::function<frontends::Preprocessor(const SystemConfig&)>;

//! Front end `name` (what name() says) with the preprocessors `make_preprocessor` makes: one runs
//! in add_frame (once per frame, before the one encode), replay is the raw front end's on the
//! encoded templates, make_view_cells gets a fresh one.
std::unique_ptr<EvalFrontEnd> make_preprocessed_eval_frontend(const std::string& name,
                                                              PreprocessorMaker make_preprocessor,
                                                              const SystemConfig& config);

}  // namespace ratslam::eval
