// The subcommands of `ratslam`, one file each; main.cpp registers them.
#pragma once

#include <CLI/CLI.hpp>

namespace ratslam::cli {

//! `ratslam demo`: generate the built-in route and run on it.
void add_demo_command(CLI::App& app);
//! `ratslam run`: run on images, a video or an image list.
void add_run_command(CLI::App& app);
//! `ratslam localise`: match a sequence against a saved map without learning.
void add_localise_command(CLI::App& app);
//! `ratslam eval`: loop-closure precision/recall against ground truth.
void add_eval_command(CLI::App& app);
//! `ratslam match`: batch sequence matching of a query traversal against a reference one.
void add_match_command(CLI::App& app);
//! `ratslam tune`: search a space of settings on a calibration set, choose on one part.
void add_tune_command(CLI::App& app);
//! `ratslam config`: print a preset or config file as INI.
void add_config_command(CLI::App& app);
//! `ratslam report`: a self-contained HTML page of an evaluation.
void add_report_command(CLI::App& app);

}  // namespace ratslam::cli
