// The front ends, one entry each: the one place that maps a front end's name (--frontend, the
// map store's front_end, `ratslam eval --frontend`, the Python module's frontend=) to what it is
// and what makes its parts. `ratslam run`, `localise`, `eval`, `match`, the pipeline's
// make_view_cells, the Python module and the map store read it; adding a front end is its own
// files plus one entry in frontend_registry.cpp (docs/architecture.md, "Adding a front end").
//
// It sits above the layers whose parts it makes (frontends, sequence matching, eval) and below the
// store and the pipeline, which read it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "eval/eval_frontend.hpp"
#include "frontends/semantic_run_settings.hpp"
#include "ratslam/engine/backend.hpp"
#include "sequence_matching/frame_descriptor_encoder.hpp"
#include "slam/view_cells.hpp"

namespace ratslam {

//! The options of the front ends that have command-line options of their own (one member per
//! such front end; the others need the configuration alone).
struct FrontEndOptions {
  frontends::SemanticRunOptions semantic;  //!< `run --frontend semantic`: --detector, --depth, ...
  //! `localise` in a semantic map: the detector and its inputs (kind empty: the map's).
  detection::DetectorOptions semantic_localise_detector;
};

//! What a view-cell factory is given.
struct ViewCellsRequest {
  const SystemConfig& config;
  //! Makes the backend the view cells keep their templates in (called once, when needed).
  frontends::BackendMaker backend;
  const FrontEndOptions& options;
};

struct FrontEndEntry {
  std::string name;  //!< --frontend NAME; the map store's front_end
  std::string help;  //!< one line of --frontend's help
  //! The map store's view_cell_kind: which view-cell state its tables hold.
  std::string view_cell_kind;
  //! Its view cells come from the configuration alone (no options of its own): the pipeline's
  //! make_view_cells and the Python module offer it.
  bool config_only = true;
  //! Its view cells are RatSlamSystem's own (TemplateViewCells): a run without sequences makes
  //! none (the system does).
  bool system_view_cells = false;
  //! The front end's own view cells for a run; empty: not offered by run (eval only).
  std::function<std::unique_ptr<ViewCells>(const ViewCellsRequest&)> make_view_cells;
  //! `ratslam localise`: view cells from the map store's front_end_settings; empty: as a run's.
  std::function<std::unique_ptr<ViewCells>(const ViewCellsRequest&,
                                           const std::string& stored_settings)>
      make_localise_view_cells;
  //! The descriptor sequence matching runs over (--sequence); empty: no sequence matching.
  std::function<std::unique_ptr<sequence_matching::FrameDescriptorEncoder>(const SystemConfig&)>
      make_frame_descriptor_encoder;
  //! `ratslam eval`'s front end; empty: not evaluated.
  std::function<std::unique_ptr<eval::EvalFrontEnd>(const SystemConfig&)> make_eval_frontend;
  //! What the map store keeps of the options (front_end_settings, "key = value" lines); empty:
  //! nothing ("").
  std::function<std::string(const FrontEndOptions&)> store_settings;
  //! A fused front end ("raw+gist"): its parts' names, in order; empty: not fused. A fused entry
  //! matches sequences on the fused descriptor (make_fused_descriptor_encoder) and is otherwise
  //! its first part (view cells, evaluation front end, store settings); it needs sequences on.
  std::vector<std::string> fused_parts;
};

//! Every front end, in the order the help and the error messages list them.
const std::vector<FrontEndEntry>& front_end_registry();
//! The entry named `name`, or null. A `+`-joined set of two or more distinct front ends with a
//! sequence descriptor ("raw+gist") names a fused entry (FrontEndEntry::fused_parts), made on
//! first use and kept for the program's life.
const FrontEndEntry* find_front_end(const std::string& name);
//! `name` split at '+' (one element when there is none).
std::vector<std::string> split_front_end_name(const std::string& name);
//! The names of the entries `has` holds for, in registry order.
std::vector<std::string> front_end_names(const std::function<bool(const FrontEndEntry&)>& has);
//! "a, b, c" (`last` "or": "a, b or c").
std::string join_front_end_names(const std::vector<std::string>& names,
                                 const std::string& last = ", ");

//! --frontend's help: "image front end: " and each run front end's "name: help".
std::string front_end_option_help();
//! Whether a run with `entry` and `config` needs view cells of its own (else RatSlamSystem's).
bool needs_own_view_cells(const FrontEndEntry& entry, const SystemConfig& config);
//! The view cells of a run (or a localisation, `stored_settings` not null): the front end's,
//! inside sequence view cells in the same backend when config.sequence is enabled. Throws
//! std::invalid_argument when the front end has no sequence descriptor but sequences are on.
std::unique_ptr<ViewCells> make_front_end_view_cells(const FrontEndEntry& entry,
                                                     const ViewCellsRequest& request,
                                                     const std::string* stored_settings = nullptr);

}  // namespace ratslam

// By-name lookups through the registry, in the namespaces of what they make.
namespace ratslam::eval {

//! The front ends `ratslam eval` offers (registry order).
std::vector<std::string> eval_frontend_names();
//! `name`'s evaluation front end; throws std::invalid_argument naming the valid ones.
std::unique_ptr<EvalFrontEnd> make_eval_frontend(const std::string& name,
                                                 const SystemConfig& config);
//! Sequence view cells over `name`'s evaluation front end (eval/sequence_eval_frontend.hpp).
std::unique_ptr<EvalFrontEnd> make_sequence_eval_frontend(const std::string& name,
                                                          const SystemConfig& config);
}  // namespace ratslam::eval

namespace ratslam::sequence_matching {
//! The front ends with a sequence descriptor (registry order).
std::vector<std::string> sequence_frontend_names();
//! `frontend`'s descriptor encoder with `config`'s parameters. Throws std::invalid_argument
//! naming the front ends that have one for any other name.
std::unique_ptr<FrameDescriptorEncoder> make_frame_descriptor_encoder(const std::string& frontend,
                                                                      const SystemConfig& config);
}  // namespace ratslam::sequence_matching
