// RatSlamSystem: the whole per-frame flow, in a fixed order (OpenRatSLAM runs it as ROS nodes
// with no fixed order): view cells -> pose-cell view input -> pose-cell odometry step ->
// experience decision -> experience map dead reckoning, action and relaxation.
#pragma once

#include <cstddef>
#include <memory>
#include <opencv2/core.hpp>
#include <ostream>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "slam/experience_action.hpp"
#include "slam/experience_action_selector.hpp"
#include "slam/experience_map.hpp"
#include "slam/motion.hpp"
#include "slam/pose_cell_network.hpp"
#include "slam/slam_config.hpp"
#include "slam/view_cells.hpp"
#include "slam/view_match.hpp"

namespace ratslam {

//! Everything one frame produced; one row of frames.csv.
struct FrameResult {
  std::size_t frame = 0;
  double time = 0.0;  //!< s
  ViewMatch view;
  ExperienceAction action;
  int experience_id = -1;  //!< current experience after the frame
  PoseCellPose pose_cells;
  double map_x = 0.0, map_y = 0.0, map_th = 0.0;  //!< robot pose in the map frame
};

//! What one frame of `ratslam localise` found, matching against a map without learning.
struct LocalisationResult {
  std::size_t frame = 0;
  double time = 0.0;       //!< s
  ViewMatch view;          //!< id -1: no stored view cell close enough
  int experience_id = -1;  //!< the view's experience nearest the pose-cell packet; -1: none
  double pose_cell_distance = 0.0;  //!< pose-cell distance to it, cells (infinity: none)
  PoseCellPose pose_cells;
  double map_x = 0.0, map_y = 0.0, map_th = 0.0;  //!< that experience's map pose
};

//! The whole RatSLAM state between two frames (the map store saves and restores it).
struct SystemState {
  std::size_t frames = 0;  //!< frames stepped so far
  double time = 0.0;       //!< s
  ViewCellsState view_cells;
  PoseCellState pose_cells;
  ExperienceSelectorState selector;
  ExperienceMapState map;
  //! The experience current after each frame, by frame (-1: none yet): where a sequence match
  //! of that frame puts the robot under exp_anchor. The map store keeps it in its frames table,
  //! so saving ignores it and loading fills it; shorter than `frames` (e.g. empty), the frames
  //! beyond it name no experience.
  std::vector<int> frame_experiences;
};

class RatSlamSystem {
 public:
  //! Uses TemplateViewCells (the raw SAD front end). config is validated (throws ParameterError).
  //! backend: runs the template scan and the pose-cell step (null: the cpu backend).
  explicit RatSlamSystem(const SlamConfig& config,
                         std::shared_ptr<engine::ComputeBackend> backend = nullptr);
  //! With another front end's view cells.
  RatSlamSystem(const SlamConfig& config, std::unique_ptr<ViewCells> view_cells,
                std::shared_ptr<engine::ComputeBackend> backend = nullptr);

  //! Processes one frame with its motion (motion.dt = time since the previous frame; 0 on the
  //! first frame, which then runs no odometry step, as OpenRatSLAM skips its first message).
  FrameResult step(const cv::Mat& image, ChannelOrder order, const Motion& motion);

  //! Localisation against the map without learning: the view cells only recognise (no new cell,
  //! no adaptation), a recognised view injects into the pose cells, the pose cells integrate the
  //! motion, and the recognised view's experience nearest the packet is reported. The map, the
  //! view cells and the experience decisions are not changed; `frame` numbers the result.
  LocalisationResult localise(const cv::Mat& image, ChannelOrder order, const Motion& motion,
                              std::size_t frame);

  //! The frames from now on are a new session (`ratslam run --extend`), which starts at no
  //! known place: the experience selector and the experience map detach from the current
  //! experience (the map's dead reckoning starts afresh at the origin), so the session joins the
  //! map where it recognises a stored place, never by a link from where the last one ended. The
  //! view cells and the pose cells keep their state; a recognised view moves the pose-cell
  //! packet as in any frame. Frame numbers and time go on. A session is a new traversal too.
  void begin_session();
  //! The frames from now on are another traversal (the next folder of a multi-folder run, a
  //! new session): not continuous with the frames before, so no sequence of the view cells
  //! spans the boundary (ViewCells::begin_traversal). The map and the pose cells go on.
  void begin_traversal();

  SystemState state() const;
  //! Continues from a saved state. Throws std::invalid_argument when a component rejects its
  //! part or the parts disagree (view cell counts, experience counts, view ids); the system
  //! must then not be used further.
  void restore(const SystemState& state);

  //! The end of a run (ExperienceMap::finish_run: the closing whole-graph solve).
  void finish_run() { map_.finish_run(); }
  const ExperienceMap& experience_map() const { return map_; }
  const PoseCellNetwork& pose_cells() const { return pose_cells_; }
  const ViewCells& view_cells() const { return *view_cells_; }
  const ExperienceActionSelector& selector() const { return selector_; }
  std::size_t frames() const { return frames_; }  //!< frames stepped so far
  double time() const { return time_; }           //!< s
  const SlamConfig& config() const { return config_; }
  const engine::ComputeBackend& backend() const { return *backend_; }

 private:
  //! exp_anchor: the experience a match naming earlier frame `view.frame` puts the robot on, the
  //! one made nearest that frame (-1: none, the template's view cell decides as OpenRatSLAM's).
  //! `current`: the experience the robot is on (the map's; localising by the mapping rule, the
  //! last frame's placement), for a weak match's continuation.
  int anchored_experience(const ViewMatch& view, int current) const;
  //! The view's input to the pose cells: the template's injection, or the anchored place's.
  void inject_view(const ViewMatch& view, int anchor);

  SlamConfig config_;
  std::shared_ptr<engine::ComputeBackend> backend_;
  std::unique_ptr<ViewCells> view_cells_;
  PoseCellNetwork pose_cells_;
  ExperienceActionSelector selector_;
  ExperienceMap map_;
  ExperienceAnchorKind anchor_kind_ = ExperienceAnchorKind::kTemplate;
  //! latest_made_ gains frame frame_experiences_.size()'s entry (frame_experiences_ has it).
  void remember_latest_made();
  std::vector<int> frame_experiences_;  // SystemState::frame_experiences
  std::vector<int> latest_made_;        // per frame: the experience made last up to it
  std::vector<std::size_t> made_at_;    // per experience: the frame it was first current after
  std::size_t frames_ = 0;
  // Localising by the mapping rule (exp_localise = mapping): the last frame's placement and view.
  int localised_experience_ = -1;
  int localised_view_ = -1;
  double time_ = 0.0;
};

}  // namespace ratslam
