// ExperienceMap: the topological-metric map of RatSLAM. Experiences (nodes) carry a map pose and
// the view cell they were made with; directed links carry the odometry between them. Dead
// reckoning accumulates between actions; relaxation makes poses agree with links after a loop.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "slam/experience_action.hpp"
#include "slam/experience_map_params.hpp"
#include "slam/pose_graph_solver.hpp"

namespace ratslam {

struct Experience {
  int id = 0;
  double x = 0.0, y = 0.0;  //!< map position, m
  double th = 0.0;          //!< map heading, rad in (-pi, pi]
  int view_id = -1;         //!< view cell (template) it was created with
  double time = 0.0;        //!< s since start, when created
};

//! Directed link from -> to, in from's frame.
struct ExperienceLink {
  int from = 0, to = 0;
  double d = 0.0;            //!< distance, m
  double heading_rad = 0.0;  //!< direction of `to` seen from `from`, relative to from.th
  double facing_rad = 0.0;   //!< heading at `to` relative to from.th
  double dt = 0.0;           //!< time between leaving `from` and reaching `to`, s
};

//! An object seen from an experience (the semantic experience map). Its place is kept relative to
//! the experience, so relaxation moves it with its experience.
struct MapObject {
  int experience_id = -1;    //!< experience it was seen from
  std::string label;         //!< object type, e.g. "person"
  double score = 0.0;        //!< detector confidence in [0, 1]
  std::size_t frame = 0;     //!< frame it was seen in
  double bearing_rad = 0.0;  //!< direction from the experience, relative to its heading (left +)
  bool has_range = false;    //!< true: range_m/extent_m come from depth; false: a bearing only
  double range_m = 0.0;      //!< distance from the experience to the object's centroid, m
  double extent_m = 0.0;     //!< object size across the line of sight, m (0 without depth)
};

//! Where a MapObject lies in the map frame: a point (has_range) or a ray from (x, y) along th.
struct MapObjectPlacement {
  double x = 0.0, y = 0.0;  //!< object centroid (has_range) or the experience's position, m
  double th = 0.0;          //!< map-frame direction of the line of sight, rad
  bool has_range = false;
};

//! Everything an ExperienceMap holds and carries from frame to frame (the map store saves it).
struct ExperienceMapState {
  std::vector<Experience> experiences;  //!< by id
  std::vector<ExperienceLink> links;    //!< in creation order (relaxation visits them so)
  std::vector<MapObject> objects;
  int current = -1;                       //!< current experience (-1 before the first)
  double accum_dx = 0.0, accum_dy = 0.0;  //!< dead reckoning since the current experience, m
  double accum_dt = 0.0;                  //!< time since the current experience, s
  double facing = 0.0;                    //!< rad
  double time = 0.0;                      //!< s since start
};

//! The pose-graph solves a map ran (map_solver ceres), counted since it was made; not saved
//! (a restored map counts its own).
struct MapSolveCounts {
  std::size_t local = 0;          //!< local solves (a loop link with map_local_size > 0)
  std::size_t whole = 0;          //!< whole-graph solves
  std::size_t not_converged = 0;  //!< stopped by map_solver_iterations (the result was kept)
  std::size_t failed = 0;         //!< the solver failed: the map kept its poses
};

class ExperienceMap {
 public:
  explicit ExperienceMap(const ExperienceMapParams& params);

  //! Dead reckoning over one frame: facing += vrot*dt (wrapped), then x/y += vtrans*dt along
  //! the updated facing; time += dt.
  void on_odometry(double vtrans, double vrot, double dt);

  //! Applies a pose-cell action, then runs exp_loops relaxation passes. kCreateNode appends an
  //! experience (id = size()) with view `view_id` at the dead-reckoned pose, linked from the
  //! current one (if any); kCreateEdge links current -> dest (unless a link either way exists,
  //! or dest is current) and switches to dest; kSetNode switches only. A switch resets the dead
  //! reckoning and sets facing = dest.th + relative_rad; a switch to the current experience
  //! changes nothing. Links hold the dead reckoning since the current experience (also on
  //! kCreateEdge, as OpenRatSLAM), not the stored poses. Then the map is corrected: with
  //! map_solver relax and exp_bounded_loops 0, exp_loops relaxation passes (OpenRatSLAM); with
  //! exp_bounded_loops N > 0, N passes but only if the action added a loop link (a kCreateEdge
  //! link); with map_solver ceres, a pose-graph solve only if it added a loop link (of the
  //! whole graph, or with map_local_size > 0 of the region it affects). A solve that does not
  //! converge or fails is logged and counted (solve_counts()). Returns false for kNone (nothing
  //! done).
  //! Throws std::invalid_argument if src_id (when >= 0) is not the current experience, if a
  //! kCreateNode dest_id (when >= 0) is not size(), or a switch's dest_id is unknown.
  bool apply(const ExperienceAction& action, int view_id);

  //! Starts dead reckoning afresh, at no experience (a new session, whose start has no known
  //! relation to where the last one ended): the next kCreateNode makes an unlinked experience
  //! at the origin plus the motion since, and the first switch to a stored experience (a
  //! recognised place) joins the session onto the map. The experiences and links stay.
  void detach();
  //! Odometry driven since experience `id` was made, m: the lengths of every link made after
  //! the one that created it, plus the dead reckoning since the current experience. Throws
  //! std::out_of_range for an unknown id.
  double travelled_since(int id) const;
  //! The loop-link gate: true when the robot's map position lies within exp_loop_gate_m +
  //! exp_loop_gate_fraction * travelled_since(dest) of experience `dest` (exp_loop_gate_m > 0)
  //! and its map heading within exp_loop_gate_rad + exp_loop_gate_rad_per_m *
  //! travelled_since(dest) of the experience's (exp_loop_gate_rad > 0); each part off at 0.
  //! Throws std::out_of_range for an unknown id.
  bool loop_link_consistent(int dest) const;

  //! One relaxation pass over all links (Gauss-Seidel, exp_correction).
  void relax_once();
  //! map_solver ceres: solves the whole graph now (logged and counted as a loop's solve is).
  //! relax: nothing (its passes already visit every link).
  void solve_whole();
  //! The end of a run: with map_solver ceres, map_local_size > 0 and map_final_solve 1, one
  //! whole-graph solve (so a finished run's map is the least-squares one, as without local
  //! solves); otherwise nothing.
  void finish_run();
  const MapSolveCounts& solve_counts() const { return solve_counts_; }

  //! Attaches an object to an experience. Throws std::invalid_argument for an unknown
  //! experience id or a non-finite bearing/range, or a negative range or extent.
  void add_object(const MapObject& object);
  const std::vector<MapObject>& objects() const { return objects_; }
  //! The object's place in the map frame, from its experience's current (relaxed) pose.
  MapObjectPlacement place(const MapObject& object) const;

  int current_id() const { return current_; }
  const std::vector<Experience>& experiences() const { return experiences_; }
  const std::vector<ExperienceLink>& links() const { return links_; }

  ExperienceMapState state() const;
  //! state() without its experiences, links and objects (a store saves those as rows).
  ExperienceMapState dead_reckoning() const {
    return {{}, {}, {}, current_, accum_dx_, accum_dy_, accum_dt_, facing_, time_};
  }
  //! Continues from a saved state: afterwards the map behaves exactly as the one that wrote it.
  //! Throws std::invalid_argument (leaving the map unchanged) for experience ids out of order,
  //! a link or object naming an unknown experience, a current experience it lacks, or a
  //! non-finite value.
  void restore(const ExperienceMapState& state);

  //! Current robot pose in the map frame: current experience + accumulated dead reckoning.
  double robot_x() const;
  double robot_y() const;
  double robot_th() const;

 private:
  bool link_exists(int a, int b) const;
  void add_link(int from, int to, double rel_rad);
  void switch_to(int dest, double rel_rad);

  ExperienceMapParams params_;
  std::vector<Experience> experiences_;
  std::vector<ExperienceLink> links_;
  std::vector<MapObject> objects_;
  std::vector<std::vector<int>> links_from_;  // per experience: indices into links_
  // For travelled_since, derived from links_ (restore rebuilds them; nothing more is saved):
  std::vector<double> travelled_at_;  // per experience: sum of link lengths up to its creation
  double travelled_ = 0.0;            // sum of every link's length
  int current_ = -1;
  double accum_dx_ = 0.0, accum_dy_ = 0.0;  // dead reckoning since the current experience
  double accum_dt_ = 0.0;                   // time since the current experience
  double facing_ = 0.0;                     // rad
  double time_ = 0.0;
  PoseGraphSolverHandle solver_;  // map_solver ceres; empty for relax
  MapSolveCounts solve_counts_;
  void count(const PoseGraphSolveReport& report);
};

//! Wraps an angle to (-pi, pi].
double wrap_pi(double angle);
//! Signed shortest angle from a to b: wrap_pi(b - a).
double angle_difference(double from, double to);

}  // namespace ratslam
