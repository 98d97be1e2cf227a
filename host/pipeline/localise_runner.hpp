// localise_sequence: matches a new sequence against a saved map (host/store) without learning:
// no view cell, experience or link is made and the store is only read. `ratslam localise`.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/frame_sink.hpp"
#include "pipeline/sequence_runner.hpp"
#include "slam/system.hpp"

namespace ratslam {

struct LocaliseOptions {
  std::string map_store;   //!< the saved map (required)
  std::string out_dir;     //!< created if missing; removed again if localisation fails
  bool overwrite = false;  //!< replace an earlier localisation's outputs in out_dir
  bool progress = true;
  bool keep_results = false;  //!< fill LocaliseSummary::results
  //! When set, must equal the store's configuration (MapStoreError naming the key otherwise);
  //! unset: the store's configuration is used.
  std::optional<SystemConfig> config;
  engine::BackendKind backend = engine::BackendKind::kCpu;
  engine::BackendOptions backend_options;
  //! The view cells of a named front end (the store's: raw, hsi, ft, gist, semantic), given the
  //! store's configuration and front-end settings (MapStore::front_end_settings); empty: raw only.
  std::function<std::unique_ptr<ViewCells>(const std::string& front_end, const SystemConfig&,
                                           const std::string& front_end_settings)>
      make_view_cells;
  //! The live view (`--view`), as RunOptions::make_live_view. Empty: none.
  std::function<std::unique_ptr<FrameSink>()> make_live_view;
  //! With ground truth (`--ground-truth`, any form eval reads), the map-level scores of the
  //! localised frames (eval/map_localisation.hpp) go into localisation_summary.json: the map's
  //! frames are those of map_image_folders (the folders the map was made from, in order, which
  //! must list exactly the store's frames), the localised ones those of the input's folders,
  //! a later traversal. Empty: no scores.
  std::string ground_truth;
  std::vector<std::string> map_image_folders;
  long long tolerance = -1;  //!< < 0: 3 for traversals, 0 for a single sequence
  std::size_t min_gap = 10;  //!< single sequence: see eval
  //! The ROS 2 topics (`--ros2`), as RunOptions::make_topic_publisher. Empty: none.
  std::function<std::unique_ptr<FrameSink>()> make_topic_publisher;
};

struct LocaliseSummary {
  std::size_t frames = 0;
  std::size_t recognised_frames = 0;  //!< frames that matched a stored view cell
  std::size_t localised_frames = 0;   //!< ... whose view cell has an experience
  std::size_t map_view_cells = 0, map_experiences = 0;
  double seconds = 0.0;
  std::vector<LocalisationResult> results;  //!< per frame, when keep_results
  //! With LocaliseOptions::ground_truth: the localised frames on the map (their true place's
  //! experience, a wrong one, or none: map_new) among those with a true place.
  std::size_t map_scored = 0, map_localised = 0, map_wrong = 0;
  //! A live input's counts (FrameSource::live_counts: received, dropped, refused messages).
  std::map<std::string, std::size_t> live_input;
};

//! Loads the map, runs RatSlamSystem::localise on every frame and writes into out_dir
//! localisation.csv (frame,time,template_id,match_error,experience_id,pose_cell_distance,
//! pc_x,pc_y,pc_th,map_x,map_y,map_th; -1 / inf where nothing was recognised) and
//! localisation_summary.json, each under a temporary name and renamed when complete. Throws
//! MapStoreError (store), InputError (input) or std::invalid_argument (odometry).
LocaliseSummary localise_sequence(const SequenceInput& input, const LocaliseOptions& options);

}  // namespace ratslam
