// `ratslam report`: one self-contained HTML page (inline SVG plots, no external resources) of an
// evaluation folder written by run_evaluation: the summary table, the precision-recall curves of
// every configuration, template id against frame with true and false loop closures coloured, and
// the experience map of each configuration's full run (or of one given run folder).
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "eval/loop_closure_metrics.hpp"

namespace ratslam::eval {

//! One frame of frames_NAME.csv, as far as the report needs it.
struct ReportFrame {
  std::size_t frame = 0;
  std::size_t segment = 0;
  int template_id = -1;
  bool is_new = false;
  std::string outcome;  //!< "new", "not_loop", "true", "false"
};

//! One row of map_frames_NAME.csv (eval/map_localisation.hpp).
struct ReportMapFrame {
  std::size_t frame = 0;
  std::size_t segment = 0;
  int experience_id = -1;
  long long maker_frame = -1;  //!< the frame that made its experience (-1: none)
  std::string placement;       //!< "localised", "wrong", "new", "-"
};

struct ReportMap {
  std::vector<std::pair<double, double>> nodes;            //!< experience x, y
  std::vector<std::pair<std::size_t, std::size_t>> links;  //!< node indices
  //! The run's ground truth in the map frame (empty when the run had none), drawn with the map.
  std::vector<std::pair<double, double>> ground_truth;
};

//! Reads frames_NAME.csv. Throws std::runtime_error naming the file and line when malformed.
std::vector<ReportFrame> read_report_frames(const std::string& path);
//! Reads map_frames_NAME.csv. Throws std::runtime_error naming the file and line.
std::vector<ReportMapFrame> read_report_map_frames(const std::string& path);
//! Reads a run's experience_map.json. Throws std::runtime_error naming the file when malformed.
ReportMap read_report_map(const std::string& path);
//! A `ratslam run` folder's experience map; when the run had --trajectory-gt (trajectory.csv and
//! summary.json's ate_alignment), also its ground truth, moved into the map frame with the
//! inverse of the alignment. Throws std::runtime_error naming the file when one is malformed.
ReportMap read_report_run(const std::string& run_dir);
//! The run's ATE figures (summary.json) as an HTML table; "" for a run without them.
std::string trajectory_accuracy_html(const std::string& run_dir);

//! SVG of PR curves: one polyline per curve (points with at least one loop closure, by recall).
std::string pr_curves_svg(const std::vector<std::string>& names,
                          const std::vector<std::vector<PrPoint>>& curves);
//! One configuration's Recall@N points (n ascending), as summary.json's "recall_at_n" holds them.
struct ReportRecallCurve {
  std::string name;
  std::vector<std::pair<std::size_t, double>> points;  //!< (N, Recall@N)
};
//! SVG of Recall@N against N: one polyline per configuration, recall from 0 to 1.
std::string recall_at_n_svg(const std::vector<ReportRecallCurve>& curves);

//! SVG of template id against frame, coloured by outcome, traversal boundaries marked.
std::string template_plot_svg(const std::vector<ReportFrame>& frames);
//! Which experience each frame sits on, drawn as the frame that made it against the frame:
//! a revisit on the map follows the first traversal's frames; coloured by placement.
std::string map_placement_svg(const std::vector<ReportMapFrame>& frames);
//! SVG of the experience map (equal aspect): links as lines, experiences as dots.
std::string experience_map_svg(const ReportMap& map);

//! Builds the page from eval_dir (summary.json, pr_*.csv via summary, frames_*.csv, runs/*);
//! run_dir, when not empty, supplies the experience map instead of the per-config runs.
//! Throws std::runtime_error if summary.json is missing or malformed.
std::string render_report_html(const std::string& eval_dir, const std::string& run_dir = "");

//! render_report_html written atomically to out_path.
void write_report(const std::string& eval_dir, const std::string& run_dir,
                  const std::string& out_path);

}  // namespace ratslam::eval
