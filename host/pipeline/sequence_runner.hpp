// run_sequence: drives RatSlamSystem over a whole input (frame source + odometry) and writes
// every output into one folder. Shared by `ratslam run` and `ratslam demo`.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "eval/trajectory_error.hpp"
#include "io/frame_source.hpp"
#include "io/odometry_csv.hpp"
#include "pipeline/frame_sink.hpp"
#include "pipeline/motion_source.hpp"
#include "pipeline/trajectory_recorder.hpp"
#include "ratslam/engine/backend.hpp"
#include "slam/system.hpp"

namespace ratslam {

//! Exactly one of image_folders / video / image_list / frame_source / bag is set.
struct SequenceInput {
  std::vector<std::string> image_folders;  //!< one stream, folder by folder
  std::string video;                       //!< a video file
  std::string image_list;                  //!< a text file of image paths
  std::string odometry_csv;                //!< time,vtrans,vrot per frame; empty: visual odometry
  //! A caller-made frame source (e.g. `ratslam eval`: folders in natural order, perturbed
  //! frames); called once per run.
  std::function<std::unique_ptr<FrameSource>()> frame_source;
  //! A ROS 1 bag (io/rosbag_source.hpp) or a ROS 2 bag, its .db3 or its folder
  //! (io/rosbag2_source.hpp): frames and odometry from <bag_topic_root>/camera/... and
  //! <bag_topic_root>/odom; odometry_csv must then be empty.
  std::string bag;
  std::string bag_topic_root;
  //! Camera-only bags (St Lucia): ignore the odometry topic and run visual odometry.
  bool bag_visual_odometry = false;
  //! Odometry already read (map-only data: pipeline/tuc_input.hpp), one sample per frame of
  //! frame_source; used instead of odometry_csv when not empty. Named odometry_samples_source.
  std::vector<OdometrySample> odometry_samples;
  std::string odometry_samples_source;
  //! What frame_source reads, its motion included, for the map store's session record (e.g.
  //! "ROS 2 topics under '/robot' (domain 0); odometry topic"); empty: "frames from the caller".
  std::string frame_source_name;
};

struct RunOptions {
  std::string out_dir;   //!< created if missing; removed again if the run fails
  bool progress = true;  //!< progress line on stderr (only drawn on a terminal)
  //! No info lines of the run itself (the backend's name): for callers that run many small
  //! runs and report them together (tune --objective map). Warnings still show.
  bool quiet = false;
  bool plots = true;          //!< write map.png and templates.png
  bool keep_results = false;  //!< fill RunSummary::results (one FrameResult per frame)
  //! Also write OpenRatSLAM's vt_id.dat, em_id.dat, pose.dat and map.dat (io/openratslam_export)
  bool openratslam_export = false;
  double openratslam_map_period_s = 30.0;  //!< map.dat snapshot period; <= 0: final map only
  //! Where the template scan and the pose-cell step run (--backend, --device).
  engine::BackendKind backend = engine::BackendKind::kCpu;
  engine::BackendOptions backend_options;
  //! The front end's view cells; empty: TemplateViewCells (the raw SAD front end).
  std::function<std::unique_ptr<ViewCells>(const SystemConfig&)> make_view_cells;
  //! The front end's name (raw, hsi, ft, gist, semantic): recorded in the map store, checked on
  //! resume.
  std::string front_end = "raw";
  //! The front end's own parameters as "key = value" lines (semantic: semantic_store_settings),
  //! recorded in the map store and checked on resume; empty for the others.
  std::string front_end_settings;
  //! Map store (docs/map-store.md) saved every map_save_interval frames and after the last one;
  //! empty: none. A new store must not exist yet (MapStoreError otherwise).
  std::string map_store;
  std::size_t map_save_interval = 100;  //!< frames per save transaction, >= 1
  //! Continue the run saved in map_store: same input, configuration and front end; its frames
  //! are skipped and the outputs cover the whole sequence. A missing store starts a new one.
  bool resume = false;
  //! Add this input to the map saved in map_store as a new session (docs/map-store.md,
  //! "Sessions"): the store must exist and have this run's configuration, front end, front-end
  //! settings and image size (MapStoreError naming the difference, the store unchanged); its
  //! system is restored, begins a session (RatSlamSystem::begin_session) and keeps learning.
  //! frames.csv holds this session's frames (numbered on from the store's), the map outputs the
  //! whole map. Not with resume (a resume of an interrupted extension continues its session).
  bool extend = false;
  //! out_dir may hold an earlier run's outputs: they are removed first (else that is an error;
  //! io/output_folder.hpp). A resumed run overwrites its own.
  bool overwrite = false;
  //! Metric ground truth (`time,x,y[,th]` CSV or TUC point2 lines): the run's summary then
  //! carries the ATE of the final map, the online pose and dead reckoning
  //! (pipeline/trajectory_recorder.hpp). Empty: none. Not with resume.
  std::string trajectory_gt;
  eval::TrajectoryErrorParams trajectory_error;
  //! The live view (`--view`: live_view/live_view_sink.hpp), made once the input and the output
  //! folder are checked and given every frame; it writes no file. Empty: none, and nothing of it
  //! runs. (A factory, so that this layer needs no window library.)
  std::function<std::unique_ptr<FrameSink>()> make_live_view;
  //! The ROS 2 topics (`--ros2`: ros2/ros2_topic_sink.hpp), made like make_live_view and given
  //! every frame; writes no file. Empty: none.
  std::function<std::unique_ptr<FrameSink>()> make_topic_publisher;
};

struct RunSummary {
  std::size_t frames = 0;
  std::size_t templates = 0;
  std::size_t experiences = 0;
  std::size_t links = 0;
  std::size_t loop_closures = 0;      //!< links that closed a loop (not made with a new experience)
  std::size_t recognised_frames = 0;  //!< frames that matched a stored template
  //! Fraction of the stored templates the scans read (1 without pruning; exact either way).
  double templates_read_fraction = 1.0;
  double seconds = 0.0;  //!< wall time of the SLAM loop (excluding output writing)
  double frames_per_second = 0.0;
  std::vector<FrameResult> results;            //!< per frame, when RunOptions::keep_results
  std::optional<TrajectoryAccuracy> accuracy;  //!< with RunOptions::trajectory_gt
  //! The map's pose-graph solves (map_solver ceres only): how many, and how many stopped early.
  std::optional<MapSolveCounts> map_solves;
  //! A live input's counts (FrameSource::live_counts: received, dropped, refused messages).
  std::map<std::string, std::size_t> live_input;
};

//! The frame source of `input`; throws InputError unless exactly one input is given.
std::unique_ptr<FrameSource> open_frame_source(const SequenceInput& input);
//! The motion of each frame of `source` (opened by open_frame_source(input)): the bag's
//! odometry, the odometry CSV, or visual odometry.
MotionSource open_motion_source(const SystemConfig& config, const SequenceInput& input,
                                const FrameSource& source);

//! Runs the system and writes into out_dir: frames.csv, experience_map.json, experiences.csv,
//! links.csv, map.png, templates.png and summary.json (and, with openratslam_export, vt_id.dat,
//! em_id.dat, pose.dat and map.dat). Every file is written under a temporary
//! name and renamed only when complete, so a failed run leaves no complete-looking output.
//! Throws InputError / ConfigError / std::runtime_error with a message naming the problem
//! (missing input, unreadable image, odometry rows != frames, image size change, ...).
RunSummary run_sequence(const SystemConfig& config, const SequenceInput& input,
                        const RunOptions& options);

}  // namespace ratslam
